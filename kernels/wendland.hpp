// Wendland C2, C4 and C6 smoothing kernels.
//
// Wendland (1995), Adv. Comput. Math. 4, 389; Dehnen & Aly (2012), MNRAS 425, 1068, Table 1.
// Dehnen & Aly write W = C / H^d * psi(r/H) with support H. Here the support is kappa*h = 2h (H = 2h),
// q = r/h in [0, 2], t = q/2 = r/H, u = 1 - t:
//
//   W(r, h) = sigma_d / h^d * f(q),   f(q) = psi(q/2),   sigma_d = C_d / 2^d.
//
// In 2-D and 3-D the polynomials are psi_{3,k}, in 1-D psi_{2,k} (psi_{3,k} is positive definite on R^d for
// d <= 3, psi_{2,k} only for d = 1):
//
//   kernel  d = 1: psi_{2,k}(t)               C_1    sigma_1 | d = 2, 3: psi_{3,k}(t)           C_2     C_3
//   C2      u^3 (1 + 3t)                      5/4    5/8     | u^4 (1 + 4t)                   7/pi    21/(2 pi)
//   C4      u^5 (1 + 5t + 8t^2)               3/2    3/4     | u^6 (1 + 6t + 35/3 t^2)        9/pi    495/(32 pi)
//   C6      u^7 (1 + 7t + 19t^2 + 21t^3)      55/32  55/64   | u^8 (1 + 8t + 25t^2 + 32t^3)   78/(7 pi) 1365/(64 pi)
//
// so sigma_2 = 7/(4 pi), 9/(4 pi), 39/(14 pi) and sigma_3 = 21/(16 pi), 495/(256 pi), 1365/(512 pi).
// The C_d were re-derived from integral_0^1 psi(t) S_d t^(d-1) dt = 1/C_d (S_1 = 2, S_2 = 2 pi, S_3 = 4 pi)
// with exact rational arithmetic and agree with DA12 Table 1. The derivatives, df/dq = psi'(t)/2, are
//
//   C2: d = 1: -6 t u^2                        d = 2, 3: -10 t u^3
//   C4: d = 1: -7 t u^4 (1 + 4t)               d = 2, 3: -28/3 t u^5 (1 + 5t)
//   C6: d = 1: -3 t u^6 (3 + 18t + 35t^2)      d = 2, 3: -11 t u^7 (1 + 7t + 16t^2)
#pragma once

#include "kernels/radial_kernel.hpp"

#include <algorithm>
#include <numbers>
#include <string_view>

namespace sph {

/// @brief Wendland C2 kernel (psi_{2,1} in 1-D, psi_{3,1} in 2-D/3-D), support 2h.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct WendlandC2 : RadialKernel<WendlandC2<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "WendlandC2: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 2.0;
    static constexpr std::string_view name = "wendland_c2";

    /// @brief Normalisation sigma_d in W = sigma_d / h^d * f(r/h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        if constexpr (Dim == 1)
            return static_cast<Real>(5.0 / 8.0);
        else if constexpr (Dim == 2)
            return static_cast<Real>(7.0 / 4.0 * std::numbers::inv_pi);
        else
            return static_cast<Real>(21.0 / 16.0 * std::numbers::inv_pi);
    }

    /// @brief Dimensionless shape f(q) and df/dq for q in [0, kappa] (both exactly 0 at q = kappa).
    template <class Real>
    [[gnu::always_inline]] static constexpr void shape(Real q, Real& f, Real& dfdq) {
        const Real t = Real(0.5) * q;
        const Real u = Real(1) - t; // >= 0 for q <= kappa
        if constexpr (Dim == 1) {
            const Real u2 = u * u;
            f = u2 * u * (Real(1) + Real(3) * t);
            dfdq = Real(-6) * t * u2;
        } else {
            const Real u3 = u * u * u;
            f = u3 * u * (Real(1) + Real(4) * t);
            dfdq = Real(-10) * t * u3;
        }
    }
};

/// @brief Wendland C4 kernel (psi_{2,2} in 1-D, psi_{3,2} in 2-D/3-D), support 2h.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct WendlandC4 : RadialKernel<WendlandC4<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "WendlandC4: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 2.0;
    static constexpr std::string_view name = "wendland_c4";

    /// @brief Normalisation sigma_d in W = sigma_d / h^d * f(r/h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        if constexpr (Dim == 1)
            return static_cast<Real>(3.0 / 4.0);
        else if constexpr (Dim == 2)
            return static_cast<Real>(9.0 / 4.0 * std::numbers::inv_pi);
        else
            return static_cast<Real>(495.0 / 256.0 * std::numbers::inv_pi);
    }

    /// @brief Dimensionless shape f(q) and df/dq for q in [0, kappa] (both exactly 0 at q = kappa).
    template <class Real>
    [[gnu::always_inline]] static constexpr void shape(Real q, Real& f, Real& dfdq) {
        const Real t = Real(0.5) * q;
        const Real u = Real(1) - t; // >= 0 for q <= kappa
        const Real u2 = u * u;
        if constexpr (Dim == 1) {
            const Real u4 = u2 * u2;
            f = u4 * u * (Real(1) + t * (Real(5) + Real(8) * t));
            dfdq = Real(-7) * t * u4 * (Real(1) + Real(4) * t);
        } else {
            const Real u5 = u2 * u2 * u;
            f = u5 * u * (Real(1) + t * (Real(6) + Real(35.0 / 3.0) * t));
            dfdq = Real(-28.0 / 3.0) * t * u5 * (Real(1) + Real(5) * t);
        }
    }
};

/// @brief Wendland C6 kernel (psi_{2,3} in 1-D, psi_{3,3} in 2-D/3-D), support 2h.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct WendlandC6 : RadialKernel<WendlandC6<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "WendlandC6: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 2.0;
    static constexpr std::string_view name = "wendland_c6";

    /// @brief Normalisation sigma_d in W = sigma_d / h^d * f(r/h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        if constexpr (Dim == 1)
            return static_cast<Real>(55.0 / 64.0);
        else if constexpr (Dim == 2)
            return static_cast<Real>(39.0 / 14.0 * std::numbers::inv_pi);
        else
            return static_cast<Real>(1365.0 / 512.0 * std::numbers::inv_pi);
    }

    /// @brief Dimensionless shape f(q) and df/dq for q in [0, kappa] (both exactly 0 at q = kappa).
    template <class Real>
    [[gnu::always_inline]] static constexpr void shape(Real q, Real& f, Real& dfdq) {
        const Real t = Real(0.5) * q;
        const Real u = Real(1) - t; // >= 0 for q <= kappa
        const Real u2 = u * u;
        if constexpr (Dim == 1) {
            const Real u6 = u2 * u2 * u2;
            f = u6 * u * (Real(1) + t * (Real(7) + t * (Real(19) + Real(21) * t)));
            dfdq = Real(-3) * t * u6 * (Real(3) + t * (Real(18) + Real(35) * t));
        } else {
            const Real u4 = u2 * u2;
            const Real u7 = u4 * u2 * u;
            f = u7 * u * (Real(1) + t * (Real(8) + t * (Real(25) + Real(32) * t)));
            dfdq = Real(-11) * t * u7 * (Real(1) + t * (Real(7) + Real(16) * t));
        }
    }
};

} // namespace sph
