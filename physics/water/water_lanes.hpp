#pragma once
/// @file
/// @brief The water passes' walks on SIMD lanes over particles, as physics/common/pair_lanes.hpp does for the momentum
/// pass: transport_velocity's two (the background-pressure acceleration and the extra stress A), the row sums of
/// edac, particle_shifting and eulerian, and those of the dummy walls' wall_pressure. Each lane walks its own row in
/// the row's order with the scalar bodies' expressions, so the same bits, on the AVX-512 and the portable build
/// (water_lanes.inc, compiled twice by water_lanes.cpp). The passes with row sums get them back, in the order of their
/// scalar accumulators, and finish each particle with their scalar code.
#include <array>
#include <cstdint>
#include <cstring>
#include <type_traits>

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

/// The row sums of edac (edac.cpp): sums[l][0] = sum_j V_j (v_i - v_j) . grad W, sums[l][1] = sum_j 2 V_j (p_i - p_j)
/// x . grad W / (r^2 + 0.01 h^2), for lane l of the block.
template <int Dim, class Real>
struct EdacLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *m = nullptr, *rho = nullptr, *p = nullptr;
    std::array<const Real*, Dim> v{};
};
inline constexpr int kEdacSums = 2;

/// The row sums of particle_shifting (particle_shifting.cpp): du[Dim], gradV[Dim][Dim], gradC[Dim], divR, in that
/// order, for lane l of the block; dp the lattice spacing of the kernel ratio W(r) / W(dp).
template <int Dim, class Real>
struct ShiftingLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *m = nullptr, *rho = nullptr;
    std::array<const Real*, Dim> v{};
    Real dp = 0;
};
template <int Dim>
inline constexpr int kShiftingSums = Dim + Dim* Dim + Dim + 1;

template <int Dim, class Real>
using EdacBlock = void (*)(const EdacLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&, Real (*sums)[kEdacSums]);
template <int Dim, class Real>
using ShiftingBlock = void (*)(const ShiftingLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&,
                               Real (*sums)[kShiftingSums<Dim>]);
template <int Dim, class Real>
EdacBlock<Dim, Real> edacBlock(KernelType k);
template <int Dim, class Real>
ShiftingBlock<Dim, Real> shiftingBlock(KernelType k);

/// The row sums of eulerian (eulerian.cpp): gv[Dim][Dim] = sum_j V_j (v^c_j - v^c_i) grad^b W_ij at [c][b], then
/// gs[s][Dim] = sum_j V_j (f_s,j - f_s,i) grad W_ij for the advected scalars f[0 .. scalars) (the rest 0).
inline constexpr int kEulerianScalars = 3;
template <int Dim, class Real>
struct EulerianLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *m = nullptr, *rho = nullptr;
    std::array<const Real*, Dim> v{};
    std::array<const Real*, kEulerianScalars> f{};
    int scalars = 0;
};
template <int Dim>
inline constexpr int kEulerianSums = Dim* Dim + kEulerianScalars* Dim;

/// The row sums of wall_pressure (physics/walls/wall_pressure.cpp) over a wall particle's fluid neighbours
/// (j < fluid): sum W, sum p W, min(0, p_j), sum v W [Dim], sum rho x_wj W [Dim], in that order.
template <int Dim, class Real>
struct WallPressureLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real *rho = nullptr, *p = nullptr;
    std::array<const Real*, Dim> v{};
    std::size_t fluid = 0;
};
template <int Dim>
inline constexpr int kWallPressureSums = 3 + 2 * Dim;

template <int Dim, class Real>
using EulerianBlock = void (*)(const EulerianLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&,
                               Real (*sums)[kEulerianSums<Dim>]);
template <int Dim, class Real>
using WallPressureBlock = void (*)(const WallPressureLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&,
                                   Real (*sums)[kWallPressureSums<Dim>]);
template <int Dim, class Real>
EulerianBlock<Dim, Real> eulerianBlock(KernelType k);
template <int Dim, class Real>
WallPressureBlock<Dim, Real> wallPressureBlock(KernelType k);

/// Runs a block function that returns its rows' sums over the rows [in.first, in.rows), then finish(i, sums of row
/// i) for each row, blocks handed out dynamically.
template <int Sums, class Args, class Block, class Finish>
void runLaneSums(const Args& args, Block block, Finish&& finish) {
    using Real = std::remove_cvref_t<decltype(*args.in.h)>;
    parallelForDynamicWith(
        0, (args.in.rows - args.in.first + kPairLanes - 1) / kPairLanes, [] { return PairLaneScratch{}; },
        [&](std::int64_t b, PairLaneScratch& scratch) {
            Real sums[kPairLanes][Sums];
            const std::int64_t first = args.in.first + b * kPairLanes;
            block(args, first, scratch, sums);
            for (std::int64_t l = 0; l < kPairLanes && first + l < args.in.rows; ++l)
                finish(static_cast<std::size_t>(first + l), sums[l]);
        },
        true, 256 / kPairLanes);
}

/// runLaneSums for a pass whose scalar body keeps its row's sums in an Acc of Reals in the block's order: each row's
/// sums copied into an Acc and handed to body.end(i, acc), the scalar loop's own finish.
template <class Acc, int Sums, class Args, class Block, class Body>
void runLaneSumsInto(const Args& args, Block block, const Body& body) {
    using Real = std::remove_cvref_t<decltype(*args.in.h)>;
    static_assert(sizeof(Acc) == Sums * sizeof(Real), "the row sums fill the body's accumulator exactly");
    runLaneSums<Sums>(args, block, [&](std::size_t i, const Real* sums) {
        Acc a;
        std::memcpy(&a, sums, sizeof a);
        body.end(i, a);
    });
}

template <int Dim, class Real>
using BackgroundPressureBlock = void (*)(const BackgroundPressureLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&);
template <int Dim, class Real>
using ExtraStressBlock = void (*)(const ExtraStressLaneArgs<Dim, Real>&, std::int64_t, PairLaneScratch&);

template <int Dim, class Real>
BackgroundPressureBlock<Dim, Real> backgroundPressureBlock(KernelType k);
template <int Dim, class Real>
ExtraStressBlock<Dim, Real> extraStressBlock(KernelType k);

} // namespace sph
