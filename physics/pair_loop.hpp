#pragma once
/// @file
/// @brief The one generic, OpenMP-parallel loop every pair pass runs through, and the pair geometry it supplies.
///
/// A pass is split in two (SWIFT's triad): `begin(i)` returns a fresh accumulator, `pair(i, j, geometry, acc)`
/// adds one neighbour's contribution, `end(i, acc)` writes the result. The driver owns the OpenMP loop over
/// particles and the walk over each particle's contiguous CSR slice; the pass bodies are inlined into it.
/// Full neighbour lists give every particle its own accumulator: no atomics, and the same result for any number
/// of threads (the summation order of a row never depends on the thread count).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/parallel.hpp"
#include "search/neighbour_list.hpp"

namespace sph {

/// @brief How a pair with different smoothing lengths is given one kernel (Liu & Liu 2003, sec. 4.4.4). None is the
/// unsymmetrised gather form, row i using W(r, h_i): then W_ij != W_ji, the pair forces are no longer equal and
/// opposite and total momentum is not conserved (tests/verification/stability_test.cpp shows it); it exists to show why
/// the others do.
enum class HSymmetrisation { ArithmeticMean, HarmonicMean, Min, Max, AveragedKernel, None };
/// The scene names of HSymmetrisation, in its order ([kernel].h_symmetrisation).
inline constexpr std::string_view kHSymmetrisationNames[] = {"arithmetic_mean", "harmonic_mean", "min", "max",
                                                             "averaged_kernel", "none"};
constexpr std::string_view hsymName(HSymmetrisation h) {
    return kHSymmetrisationNames[static_cast<int>(h)];
}

/// @brief Everything a pass may need about pair (i, j): dx = x_i - x_j (minimum image), r = |dx|, the symmetrised
/// kernel W_ij, dW_ij/dr, the gradient grad_i W_ij = dW/dr dx / r, and h_ij.
template <int Dim, class Real>
struct PairGeometry {
    Real dx[Dim];
    Real r;
    Real r2;
    Real w;
    Real dwdr;
    Real gradW[Dim];
    Real h;
};

/// @brief The read-only inputs of the driver.
template <int Dim, class Real>
struct PairLoopInput {
    std::size_t n;
    std::array<const Real*, Dim> x;
    const Real* h;
    const NeighbourList* list;
    const Box<Dim, Real>* box;
    /// Only the rows [0, rows) run (the moving particles, for a pass whose results at fixed wall particles nobody
    /// reads); every neighbour of a row still counts. n when all.
    std::size_t rows = static_cast<std::size_t>(-1);
};

template <class Real>
[[gnu::always_inline]] inline Real symmetricH(HSymmetrisation s, Real hi, Real hj) {
    switch (s) {
    case HSymmetrisation::HarmonicMean:
        return 2 * hi * hj / (hi + hj);
    case HSymmetrisation::Min:
        return hi < hj ? hi : hj;
    case HSymmetrisation::Max:
        return hi > hj ? hi : hj;
    case HSymmetrisation::None:
        return hi; // gather: particle i's own h
    default:
        return Real(0.5) * (hi + hj); // arithmetic mean; also the h_ij the averaged kernel reports
    }
}

/// @brief Runs a pair pass with kernel K over every particle and its neighbours. Averaged selects the averaged
/// kernel (W(h_i) + W(h_j))/2; otherwise W(h_ij) with h_ij from the run-time rule s (a loop-invariant branch).
template <class K, bool Averaged, int Dim, class Real, class Pass>
void runPairLoopImpl(HSymmetrisation s, const PairLoopInput<Dim, Real>& in, Pass& pass) {
    if (in.list->kind != ListKind::Full)
        throw InvalidArgument("pair passes need a full neighbour list (each particle owns its accumulator)");
    if (in.list->particleCount() != in.n)
        throw InvalidState("pair pass: the neighbour list has " + std::to_string(in.list->particleCount()) +
                           " rows for " + std::to_string(in.n) + " particles; rebuild it after resizing");
    const std::size_t* __restrict offsets = in.list->offsets.data();
    const std::uint32_t* __restrict indices = in.list->indices.data();
    const Real* __restrict h = in.h;
    const Box<Dim, Real> box = *in.box;
    const auto x = in.x;
    const std::int64_t n = static_cast<std::int64_t>(std::min(in.n, in.rows));
    parallelForDynamic(0, n, [&](std::int64_t ii) {
        const auto i = static_cast<std::size_t>(ii);
        auto acc = pass.begin(i);
        const Real hi = h[i];
        Real xi[Dim];
        for (int d = 0; d < Dim; ++d)
            xi[d] = x[d][i];
        for (std::size_t k = offsets[i]; k < offsets[i + 1]; ++k) {
            const std::size_t j = indices[k];
            PairGeometry<Dim, Real> g;
            g.r2 = 0;
            for (int d = 0; d < Dim; ++d) {
                g.dx[d] = box.minimumImage(xi[d] - x[d][j], d);
                g.r2 += g.dx[d] * g.dx[d];
            }
            g.r = std::sqrt(g.r2);
            const Real hj = h[j];
            if constexpr (Averaged) {
                Real wi, dwi, wj, dwj;
                K::evaluate(g.r, hi, wi, dwi);
                K::evaluate(g.r, hj, wj, dwj);
                g.w = Real(0.5) * (wi + wj);
                g.dwdr = Real(0.5) * (dwi + dwj);
                g.h = Real(0.5) * (hi + hj);
            } else {
                g.h = symmetricH(s, hi, hj);
                K::evaluate(g.r, g.h, g.w, g.dwdr);
            }
            const Real f = g.r > 0 ? g.dwdr / g.r : Real(0);
            for (int d = 0; d < Dim; ++d)
                g.gradW[d] = f * g.dx[d];
            pass.pair(i, j, g, acc);
        }
        pass.end(i, acc);
    });
}

/// @brief Runs a pair pass with kernel K and the h-symmetrisation s.
template <class K, int Dim, class Real, class Pass>
void runPairLoop(HSymmetrisation s, const PairLoopInput<Dim, Real>& in, Pass& pass) {
    if (s == HSymmetrisation::AveragedKernel)
        runPairLoopImpl<K, true>(s, in, pass);
    else
        runPairLoopImpl<K, false>(s, in, pass);
}

} // namespace sph
