#pragma once
/// @file
/// @brief (1 - u)^a - 1 without a transcendental in the pair loop: the hydrostatic term of Fourtakas's density
/// diffusion (density_diffusion.hpp) needs, per pair, rho^H_j / rho_i - 1 = (1 - u)^(1/gamma) - 1 with
/// u = rho0 g.(x_i - x_j) / (B (rho_i / rho0)^gamma), and |u| is the hydrostatic pressure change across one kernel
/// support over B: a few 1e-3 in water at Mach 0.1.
///
/// For |u| <= kMaxU the binomial series sum_{k=1..kTerms} binom(a, k) (-u)^k is used (Horner form, multiplications and
/// additions only, so it vectorises). Its remainder is below |binom(a, kTerms + 1)| |u|^(kTerms+1) / (1 - |u|); with
/// 0 < a <= 1, |binom(a, k)| <= a / k, and that is at most (|u|^kTerms / (kTerms + 1)) |a u| / (1 - |u|) =
/// 2e-17 |a u| at |u| = kMaxU: below half an ulp of the result (~a u). Beyond kMaxU the exact pow form is evaluated.
/// Against the old rho0 pow(base, a) - rho_i the series is also more accurate: that difference cancels all but
/// ~|a u| of rho_i's digits (a relative error of eps / |a u|, 1e-13 at u = 1e-3); the series has none.
#include <array>
#include <cmath>

namespace sph {

struct HydrostaticOffset {
    static constexpr int kTerms = 12;
    static constexpr double kMaxU = 0.05;
    double a = 1.0 / 7;                 ///< the exponent 1/gamma
    std::array<double, kTerms> coeff{}; ///< coeff[k-1] = binom(a, k) (-1)^k

    explicit HydrostaticOffset(double exponent = 1.0 / 7) : a(exponent) {
        double c = 1; // binom(a, k) (-1)^k by its recurrence
        for (int k = 1; k <= kTerms; ++k) {
            c *= -(a - (k - 1)) / k;
            coeff[static_cast<std::size_t>(k - 1)] = c;
        }
    }

    /// (1 - u)^a - 1; -1 for u >= 1 (no fluid can be held at that depth: rho^H = 0, as the exact form's clamp).
    template <class Real>
    Real operator()(Real u) const {
        if (std::abs(u) <= Real(kMaxU)) return series(u);
        return exact(u);
    }

    /// The series alone (valid for |u| <= kMaxU): u (c_1 + u (c_2 + ... + u c_kTerms)).
    template <class T>
    T series(T u) const {
        T s = T(coeff[kTerms - 1]);
        for (int k = kTerms - 2; k >= 0; --k)
            s = T(coeff[static_cast<std::size_t>(k)]) + u * s;
        return u * s;
    }

    template <class Real>
    Real exact(Real u) const {
        const Real base = Real(1) - u;
        return base > 0 ? std::pow(base, Real(a)) - Real(1) : Real(-1);
    }
};

} // namespace sph
