#pragma once
/// @file
/// @brief Per-particle factors of the pressure term shared by the momentum and energy passes, so their pair loops
/// need no division: P_ij = q_i + q_j with q = p / rho^2 and w = 1 / rho^2 (symmetric form), or
/// P_ij = (q_i + q_j) w_i w_j with q = p and w = 1 / rho (average form, (p_i + p_j) / (rho_i rho_j)).
#include <cstdint>

#include "core/aligned_allocator.hpp"
#include "core/fields.hpp"
#include "core/parallel.hpp"
#include "core/particles.hpp"
#include "physics/common/momentum.hpp"

namespace sph {

template <class Real>
struct PressureFactors {
    AlignedVector<Real> q, w;

    template <int Dim>
    PressureFactors(const Particles<Dim, Real>& p, PressureForm form) : q(p.size()), w(p.size()) {
        const Real* rho = p.data(field::density);
        const Real* pr = p.data(field::pressure);
        const bool sym = form == PressureForm::Symmetric;
        const auto n = static_cast<std::int64_t>(p.size());
        parallelFor(0, n, [&](std::int64_t i) {
            const Real inv = Real(1) / rho[i];
            q[i] = sym ? pr[i] * inv * inv : pr[i];
            w[i] = sym ? inv * inv : inv;
        });
    }
};

} // namespace sph
