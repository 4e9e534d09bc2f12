#pragma once
/// @file
/// @brief Summation density, the textbook momentum + energy walk (momentum_energy.cpp) and the momentum pass on SIMD
/// lanes over particles: blocks of 8 consecutive particles (the doubles of one 512-bit register), each lane walking its
/// own row in the row's order (pair_lanes.inc, compiled for AVX-512 and for any x86-64 by pair_lanes.cpp, chosen at run
/// time by core/simd_isa.hpp). A lane computes exactly what runPairLoop
/// (pair_loop.hpp) computes for its row, the pair geometry and the body's expressions in their order, so the same bits,
/// for every kernel and every h rule but the averaged kernel (which keeps the scalar loop). Rows shorter than the
/// block's longest are padded with the particle itself, masked out.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "kernels/kernel.hpp"
#include "physics/pair_loop.hpp"
#include "physics/pass_context.hpp"
#include "search/neighbour_list.hpp"

namespace sph {

/// Particles per block.
inline constexpr int kPairLanes = 8;

/// Per-thread buffer of a block's neighbour indices, laid out [k][lane].
struct PairLaneScratch {
    std::vector<std::uint32_t> j;
};

/// What the walks read: the list, the geometry and the h rule; the rows [first, rows) are computed.
template <int Dim, class Real>
struct PairLaneInput {
    const NeighbourList* list = nullptr;
    Box<Dim, Real> box;
    std::array<const Real*, Dim> x{};
    const Real* h = nullptr;
    HSymmetrisation hsym = HSymmetrisation::ArithmeticMean;
    std::int64_t rows = 0;
    std::int64_t first = 0;
};

/// The input of a pass context's walk over `rows`, with runPairLoop's checks of the list.
template <int Dim, class Real>
PairLaneInput<Dim, Real> laneInput(const PassContext<Dim, Real>& ctx, Rows rows) {
    const NeighbourList& list = ctx.neighbours;
    if (list.kind != ListKind::Full)
        throw InvalidArgument("pair passes need a full neighbour list (each particle owns its accumulator)");
    if (list.particleCount() != ctx.particles.size())
        throw InvalidState("pair pass: the neighbour list has " + std::to_string(list.particleCount()) + " rows for " +
                           std::to_string(ctx.particles.size()) + " particles; rebuild it after resizing");
    PairLaneInput<Dim, Real> in;
    in.list = &list;
    in.box = ctx.box;
    in.x = std::as_const(ctx.particles).positions();
    in.h = ctx.particles.data(field::smoothing_length);
    in.hsym = ctx.hsym;
    in.rows = static_cast<std::int64_t>(rows == Rows::Moving ? ctx.movingCount() : ctx.particles.size());
    return in;
}

/// rho_i = sum_j m_j W_ij + m_i W(0, h_i) (SummationDensity).
template <int Dim, class Real>
struct SummationLaneArgs {
    PairLaneInput<Dim, Real> in;
    const Real* m = nullptr;
    Real* rho = nullptr;
};

template <int Dim, class Real>
using SummationBlock = void (*)(const SummationLaneArgs<Dim, Real>&, std::int64_t first, PairLaneScratch&);

template <int Dim, class Real>
SummationBlock<Dim, Real> summationBlock(KernelType k);

/// The textbook momentum + energy (momentum_energy.cpp's TextbookBody): q, w the pressure factors
/// (pressure_factors.hpp), Monaghan's Pi_ij with (alpha, beta, eta), the body force g.
template <int Dim, class Real>
struct TextbookLaneArgs {
    PairLaneInput<Dim, Real> in;
    std::array<const Real*, Dim> v{};
    const Real *m = nullptr, *rho = nullptr, *q = nullptr, *w = nullptr, *c = nullptr;
    std::array<Real*, Dim> acc{};
    Real* de = nullptr;
    std::array<Real, Dim> g{};
    double alpha = 0, beta = 0, eta = 0;
};

template <int Dim, class Real>
using TextbookBlock = void (*)(const TextbookLaneArgs<Dim, Real>&, std::int64_t first, PairLaneScratch&);

/// symmetric: P_ij = q_i + q_j (else (q_i + q_j) w_i w_j).
template <int Dim, class Real>
TextbookBlock<Dim, Real> textbookBlock(KernelType k, bool symmetric);

/// The momentum pass alone (momentum.cpp's MomentumBody, force_bodies.hpp) without the corrected gradient or the
/// strain-rate viscosity: the pressure term (symmetric: P_ij = q_i + q_j, else (q_i + q_j) w_i w_j), Monaghan's Pi_ij
/// with (alpha, beta, eta) when av, and Morris's viscous term with mu, eta2 and the neighbours' velocity vv when
/// morris; the body force g.
template <int Dim, class Real>
struct MomentumLaneArgs {
    PairLaneInput<Dim, Real> in;
    std::array<const Real*, Dim> v{}, vv{};
    const Real *m = nullptr, *rho = nullptr, *q = nullptr, *w = nullptr, *c = nullptr;
    std::array<Real*, Dim> acc{};
    std::array<Real, Dim> g{};
    bool symmetric = true, av = false, morris = false;
    double alpha = 0, beta = 0, eta = 0;
    Real mu = 0, eta2 = 0;
};

template <int Dim, class Real>
using MomentumBlock = void (*)(const MomentumLaneArgs<Dim, Real>&, std::int64_t first, PairLaneScratch&);

template <int Dim, class Real>
MomentumBlock<Dim, Real> momentumBlock(KernelType k);

/// Runs a block function over the rows [in.first, in.rows) of its arguments, blocks handed out dynamically.
template <class Args, class Block>
void runLaneBlocks(const Args& args, Block block) {
    parallelForDynamicWith(
        0, (args.in.rows - args.in.first + kPairLanes - 1) / kPairLanes, [] { return PairLaneScratch{}; },
        [&](std::int64_t b, PairLaneScratch& scratch) { block(args, args.in.first + b * kPairLanes, scratch); }, true,
        256 / kPairLanes);
}

} // namespace sph
