// Quintic spline (M6 B-spline) smoothing kernel.
//
// Morris (1996), PhD thesis, Monash University; Morris, Fox & Zhu (1997), J. Comput. Phys. 136, 214;
// Liu & Liu (2003), "Smoothed Particle Hydrodynamics: a meshfree particle method", eq. (3.9).
// Support radius kappa*h = 3h, q = r/h:
//
//   W(r, h) = sigma_d / h^d * f(q),   f(q) = (3 - q)^5_+ - 6 (2 - q)^5_+ + 15 (1 - q)^5_+,
//   (= 66 - 60 q^2 + 30 q^4 - 10 q^5 for q < 1),
//   sigma_1 = 1/120,  sigma_2 = 7/(478 pi),  sigma_3 = 1/(120 pi).
//
// The constants follow from integral f dV = 1 with exact rational arithmetic (integral_0^3 f q^2 dq = 30) and
// agree with Price (2012), J. Comput. Phys. 231, 759 (M6 kernel). The 3-D value 3/(359 pi) quoted in Liu & Liu
// (2003) is ~0.3% off and is NOT used (the normalisation test would catch it).
#pragma once

#include "kernels/radial_kernel.hpp"

#include <algorithm>
#include <numbers>
#include <string_view>

namespace sph {

/// @brief Quintic spline (M6 B-spline) kernel of Morris (1996), support 3h, C4.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct QuinticSpline : RadialKernel<QuinticSpline<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "QuinticSpline: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 3.0;
    static constexpr std::string_view name = "quintic_spline";

    /// @brief Normalisation sigma_d in W = sigma_d / h^d * f(r/h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        if constexpr (Dim == 1)
            return static_cast<Real>(1.0 / 120.0);
        else if constexpr (Dim == 2)
            return static_cast<Real>(7.0 / 478.0 * std::numbers::inv_pi);
        else
            return static_cast<Real>(1.0 / 120.0 * std::numbers::inv_pi);
    }

    /// @brief Dimensionless shape f(q) and df/dq for q in [0, kappa] (both exactly 0 at q = kappa).
    template <class Real>
    [[gnu::always_inline]] static constexpr void shape(Real q, Real& f, Real& dfdq) {
        // Both forms are evaluated and one is selected (no branch, so the pair loop vectorises). On [0, 1) the
        // expanded polynomial avoids the cancellation 243 - 192 + 15 = 66 of the (3-q)^5 form near q = 0
        // (a factor ~7 in round-off, which matters in float).
        const Real q2 = q * q;
        const Real fInner = Real(66) + q2 * (Real(-60) + q2 * (Real(30) - Real(10) * q));
        const Real dInner = q * (Real(-120) + q2 * (Real(120) - Real(50) * q));
        const Real a = Real(3) - q; // >= 0 for q <= kappa
        const Real b = maxOf(Real(2) - q, Real(0));
        const Real a4 = (a * a) * (a * a);
        const Real b4 = (b * b) * (b * b);
        const Real fOuter = a4 * a - Real(6) * b4 * b;
        const Real dOuter = Real(-5) * (a4 - Real(6) * b4);
        f = ifElse(q < Real(1), fInner, fOuter);
        dfdq = ifElse(q < Real(1), dInner, dOuter);
    }
};

} // namespace sph
