// Truncated Gaussian smoothing kernel, renormalised on its support.
//
// Gingold & Monaghan (1977), MNRAS 181, 375; Liu & Liu (2003), "Smoothed Particle Hydrodynamics: a meshfree
// particle method" (Gaussian kernel), truncated at q = r/h = 3 (support kappa*h = 3h):
//
//   W(r, h) = sigma_d / h^d * exp(-q^2)   (q < 3),   0   (q >= 3).
//
// The truncated exp(-q^2) is renormalised (not shifted by its value at q = 3), so W jumps by
// sigma_d exp(-9) / h^d ~ 1e-4 W(0) at the support edge. With S_d(3) = integral_{q<3} exp(-q^2) dV:
//   S_1 = sqrt(pi) erf(3),
//   S_2 = 2 pi integral_0^3 exp(-q^2) q dq   = pi (1 - exp(-9)),
//   S_3 = 4 pi integral_0^3 exp(-q^2) q^2 dq = pi^(3/2) erf(3) - 6 pi exp(-9),
// using integral_0^a q^2 exp(-q^2) dq = sqrt(pi)/4 erf(a) - a/2 exp(-a^2). sigma_d = 1 / S_d.
#pragma once

#include "kernels/radial_kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string_view>

namespace sph {

/// @brief Gaussian kernel truncated at 3h and renormalised so that the truncated kernel integrates to 1.
/// @tparam Dim number of spatial dimensions (1, 2 or 3)
template <int Dim>
struct Gaussian : RadialKernel<Gaussian<Dim>> {
    static_assert(Dim >= 1 && Dim <= 3, "Gaussian: Dim must be 1, 2 or 3");

    static constexpr int dim = Dim;
    /// @brief Support radius in units of h: W = 0 for r >= kappa * h.
    static constexpr double kappa = 3.0;
    static constexpr std::string_view name = "gaussian";

    /// @brief erf(3) and exp(-9) to double precision (the tests compare them with std::erf / std::exp).
    static constexpr double erf3 = 0.99997790950300141456;
    static constexpr double expMinus9 = 1.2340980408667954950e-4;

    /// @brief Normalisation sigma_d = 1 / S_d in W = sigma_d / h^d * exp(-(r/h)^2), see the file header.
    template <class Real>
    [[gnu::always_inline]] static constexpr Real sigma() {
        constexpr double sqrtPi = 1.0 / std::numbers::inv_sqrtpi;
        if constexpr (Dim == 1)
            return static_cast<Real>(std::numbers::inv_sqrtpi / erf3);
        else if constexpr (Dim == 2)
            return static_cast<Real>(std::numbers::inv_pi / (1.0 - expMinus9));
        else
            return static_cast<Real>(std::numbers::inv_pi / (sqrtPi * erf3 - 6.0 * expMinus9));
    }

    /// @brief Dimensionless shape f(q) = exp(-q^2) for q < kappa, 0 at q = kappa, and df/dq.
    template <class Real>
    [[gnu::always_inline]] static void shape(Real q, Real& f, Real& dfdq) {
        f = ifElse(q < static_cast<Real>(kappa), expOf(-q * q), Real(0));
        dfdq = Real(-2) * q * f;
    }
};

} // namespace sph
