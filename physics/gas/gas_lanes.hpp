#pragma once
/// @file
/// @brief The gas passes' pair loops on SIMD lanes over particles: one block of W = 8 particles (doubles of one
/// 512-bit register) at a time, each lane walking its own particle's row (gas_lanes.inc, compiled for AVX-512 and for
/// any x86-64 by gas_lanes.cpp, chosen at run time by core/simd_isa.hpp).
///
/// Lanes over particles rather than over a row's neighbours: the 1-D tubes' rows hold 5 to 12 neighbours, less than
/// a register's worth, and each lane then sums its own row in the row's order, so a lane computes exactly the scalar
/// expressions of the pass in the scalar order: the same bits as the one-particle-at-a-time loop, on both builds and
/// for any thread count. A row shorter than the block's longest is padded with entries that add exact zeros (grad-h:
/// m = 0 beyond the support; the force: the particle itself, which the r > 0 test drops), and the last block with
/// copies of the last particle whose results are not written.
#include <array>
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "kernels/kernel.hpp"
#include "search/neighbour_list.hpp"

namespace sph {

/// Particles per block.
inline constexpr int kGasLanes = 8;

/// Per-thread buffers of a block's rows, laid out [k][lane] (k: the position in the row).
template <class Real>
struct GasLaneScratch {
    std::vector<Real> r, m, dw;
    std::vector<std::uint32_t> j;
};

/// What the grad-h density rows read and write (gradh_density.hpp has the equations).
template <int Dim, class Real>
struct GradhLaneArgs {
    const NeighbourList* list = nullptr;
    Box<Dim, Real> box;
    std::array<const Real*, Dim> x{}, v{};
    const Real* m = nullptr;
    Real *h = nullptr, *rho = nullptr, *omega = nullptr, *divv = nullptr, *curl = nullptr;
    Real etaD = 0, tol = 0, grow = 0;
    int maxIterations = 0;
    std::int64_t n = 0;
};

/// Solves h and rho for the particles [first, min(first + kGasLanes, n)) and writes them with Omega, div v and curl v;
/// returns the smallest of them whose Newton-Raphson did not converge (its results unwritten), or -1.
template <int Dim, class Real>
using GradhBlock = std::int64_t (*)(const GradhLaneArgs<Dim, Real>&, std::int64_t first, GasLaneScratch<Real>&);

template <int Dim, class Real>
GradhBlock<Dim, Real> gradhBlock(KernelType k);

/// What the gas force rows read and write (gas_force.hpp has the equations).
template <int Dim, class Real>
struct GasForceLaneArgs {
    const NeighbourList* list = nullptr;
    Box<Dim, Real> box;
    std::array<const Real*, Dim> x{}, v{};
    const Real *m = nullptr, *h = nullptr, *hInv = nullptr, *rho = nullptr, *pr = nullptr, *c = nullptr, *u = nullptr,
               *alpha = nullptr, *q = nullptr, *gu = nullptr;
    std::array<Real*, Dim> acc{};
    Real* du = nullptr;
    Real beta = 0, conductivity = 0;
    bool bySpeed = false; // the conduction signal: |v_ij . rhat| (else sqrt(|P_i - P_j| / rhobar))
    std::int64_t n = 0;
};

/// The acceleration and du/dt of the particles [first, min(first + kGasLanes, n)).
template <int Dim, class Real>
using GasForceBlock = void (*)(const GasForceLaneArgs<Dim, Real>&, std::int64_t first, GasLaneScratch<Real>&);

template <int Dim, class Real>
GasForceBlock<Dim, Real> gasForceBlock(KernelType k, bool pressureEnergy, bool conduction);

} // namespace sph
