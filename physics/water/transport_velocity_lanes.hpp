#pragma once
/// @file
/// @brief The transport-velocity pass's two walks (transport_velocity.cpp: the background-pressure acceleration and
/// the extra stress A) on SIMD lanes over particles, as physics/common/pair_lanes.hpp does for the momentum pass:
/// each lane walks its own row in the row's order with the scalar bodies' expressions, so the same bits, on the
/// AVX-512 and the portable build (transport_velocity_lanes.inc, compiled twice by transport_velocity_lanes.cpp).
#include <array>
#include <cstdint>

#include "physics/common/pair_lanes.hpp"

namespace sph {

/// a_b,i = -p_b / m_i sum_j (V_i^2 + V_j^2) grad W_ij, V = m / rho, into ab.
template <int Dim, class Real>
struct BackgroundPressureLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *m = nullptr, *rho = nullptr;
    std::array<Real*, Dim> ab{};
    Real pb = 0;
};

/// a_i += 1/m_i sum_j (V_i^2 + V_j^2)/2 (A_i + A_j) . grad W_ij with A_k = rho_k v_k (dt/2 a_b,k)^T for the moving
/// particles (k < moving) and 0 for the fixed walls.
template <int Dim, class Real>
struct ExtraStressLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *m = nullptr, *rho = nullptr;
    std::array<const Real*, Dim> v{}, ab{};
    std::array<Real*, Dim> acc{};
    Real halfDt = 0;
    std::size_t moving = 0;
};

template <int Dim, class Real>
using BackgroundPressureBlock = void (*)(const BackgroundPressureLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&);
template <int Dim, class Real>
using ExtraStressBlock = void (*)(const ExtraStressLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&);

template <int Dim, class Real>
BackgroundPressureBlock<Dim, Real> backgroundPressureBlock(KernelType k);
template <int Dim, class Real>
ExtraStressBlock<Dim, Real> extraStressBlock(KernelType k);

} // namespace sph
