#pragma once
/// @file
/// @brief What every smoothing kernel shares, written once: the support radius kappa h, and W, dW/dr from the
/// kernel's dimensionless shape f(q), df/dq and normalisation sigma_d (W = sigma_d / h^d f(r/h)). A kernel K
/// derives from RadialKernel<K> (CRTP) and provides kappa, sigma<Real>() and shape(q, f, dfdq). Real is a number or a
/// register of lanes (core/simd_lanes.inc): the shapes choose and clamp by ifElse, minOf and maxOf (lane_ops.hpp).
/// The functions are always inlined: the AVX-512 lane builds call them, and a 64-byte vector passed to a call compiled
/// without AVX-512 would cross a different ABI.
#include "kernels/lane_ops.hpp"

namespace sph {

template <class K>
struct RadialKernel {
    /// @brief Support radius kappa * h; the kernel vanishes for r >= supportRadius(h).
    template <class Real>
    [[gnu::always_inline]] static constexpr Real supportRadius(Real h) {
        return static_cast<Real>(K::kappa) * h;
    }

    /// @brief Kernel value W and radial derivative dW/dr in one pass.
    /// @param r pair distance (>= 0)
    /// @param h smoothing length (> 0)
    /// @param w receives W(r, h)
    /// @param dwdr receives dW/dr (<= 0)
    template <class Real>
    [[gnu::always_inline]] static constexpr void evaluate(Real r, Real h, Real& w, Real& dwdr) {
        evaluate(r, h, Real(1) / h, w, dwdr);
    }

    /// @brief As evaluate(r, h, w, dwdr) with hInv = 1 / h given (a division hoisted out of a pair loop): the same
    /// bits.
    template <class Real>
    [[gnu::always_inline]] static constexpr void evaluate(Real r, Real h, Real hInv, Real& w, Real& dwdr) {
        const Real kappa = static_cast<Real>(K::kappa);
        // Clamp q to kappa outside the support (r >= kappa*h), so both outputs are exactly 0 there.
        const Real q = ifElse(r < supportRadius(h), minOf(r * hInv, kappa), kappa);
        Real f, dfdq;
        K::shape(q, f, dfdq);
        Real norm = K::template sigma<Real>();
        for (int k = 0; k < K::dim; ++k)
            norm *= hInv;
        w = norm * f;
        dwdr = norm * hInv * dfdq;
    }

    /// @brief Kernel value W(r, h).
    template <class Real>
    static constexpr Real W(Real r, Real h) {
        Real w, dwdr;
        evaluate(r, h, w, dwdr);
        return w;
    }

    /// @brief Radial derivative dW/dr(r, h) (<= 0).
    template <class Real>
    static constexpr Real dWdr(Real r, Real h) {
        Real w, dwdr;
        evaluate(r, h, w, dwdr);
        return dwdr;
    }
};

} // namespace sph
