// Cubic spline (M4 B-spline) smoothing kernel.
//
// Monaghan & Lattanzio (1985), A&A 149, 135, eq. (21); Liu & Liu (2003), "Smoothed Particle Hydrodynamics:
// a meshfree particle method", eq. (3.6). Support radius kappa*h = 2h, q = r/h:
//
//   W(r, h) = sigma_d / h^d * f(q),
//   f(q) = 1 - 3/2 q^2 + 3/4 q^3   (0 <= q < 1),   (2 - q)^3 / 4   (1 <= q < 2),   0   (q >= 2),
//   sigma_1 = 2/3,  sigma_2 = 10/(7 pi),  sigma_3 = 1/pi   (from integral f dV = 1, checked in the tests).
#pragma once

#include "kernels/radial_kernel.hpp"

#include <algorithm>
#include <numbers>
#include <string_view>

namespace sph {

/// @brief Cubic spline (M4 B-spline) kernel of Monaghan & Lattanzio (1985), support 2h, C2.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct CubicSpline : RadialKernel<CubicSpline<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "CubicSpline: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 2.0;
    static constexpr std::string_view name = "cubic_spline";

    /// @brief Normalisation sigma_d in W = sigma_d / h^d * f(r/h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        if constexpr (Dim == 1)
            return static_cast<Real>(2.0 / 3.0);
        else if constexpr (Dim == 2)
            return static_cast<Real>(10.0 / 7.0 * std::numbers::inv_pi);
        else
            return static_cast<Real>(std::numbers::inv_pi);
    }

    /// @brief Dimensionless shape f(q) and df/dq for q in [0, kappa] (both exactly 0 at q = kappa).
    template <class Real>
    [[gnu::always_inline]] static constexpr void shape(Real q, Real& f, Real& dfdq) {
        // Both pieces are evaluated and one is selected (no branch, so the pair loop vectorises). The inner piece
        // is expanded in q so that df/dq -> 0 at q -> 0 without cancellation (matters in float).
        const Real a = Real(2) - q; // >= 0 for q <= kappa
        const Real fInner = Real(1) + q * q * (Real(-1.5) + Real(0.75) * q);
        const Real dInner = q * (Real(-3) + Real(2.25) * q);
        const Real fOuter = Real(0.25) * a * a * a;
        const Real dOuter = Real(-0.75) * a * a;
        f = ifElse(q < Real(1), fInner, fOuter);
        dfdq = ifElse(q < Real(1), dInner, dOuter);
    }
};

} // namespace sph
