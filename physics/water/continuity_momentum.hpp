#pragma once
/// @file
/// @brief Continuity density and momentum in one walk over the pairs (the weakly compressible pipeline
/// continuity_density, equation_of_state, momentum): geometry and kernel once per pair, and for the common case a
/// vectorised row kernel.
///
/// Two paths:
/// - the generic one: the bodies of the two passes (force_bodies.hpp) in one runPairPass, bit-identical to running
///   the passes in turn (every combination of forms, viscosity, corrected gradient, kernel and h rule);
/// - the fast one (fastContinuityMomentum() says when): every kernel but the Gaussian and the quartic spline (cubic and
/// quintic splines,
///   Wendland C2/C4/C6), h_ij = (h_i + h_j)/2, pressure, artificial viscosity and Morris's viscous term (not the
///   strain-rate form, not the corrected gradient), and optionally the delta-SPH density diffusion (molteni or
///   fourtakas) in the same walk. Each row is cut into chunks of one
///   512-bit register (8 doubles or 16 floats), the neighbours' fields gathered, and each lane sums its own share of
///   the row; the lanes are added in lane order at the end of the row. Per pair it saves what the generic path
///   spends on divisions: (1/r) dW/dr in closed form (no dW/dr / r), 1/h and sigma/h^d once per row when all h are
///   equal (for the splines one division by q in the outer piece), the pressure factor p/rho^2 in one array (1/rho only
///   for the average form). The sums run in another order and a few products are rounded differently, so the two paths
///   agree to round-off (tests/physics/water/continuity_momentum_test.cpp). The same source is compiled for AVX-512 and
///   for any x86-64 (chosen at run time); without FMA contraction both give the same bits, and the rows do not depend
///   on the thread count. In double on AVX-512 the neighbours' x, v, rho and c come from one packed array of 64 bytes
///   per particle (filled before the walk): eight aligned loads and an 8 x 8 transpose instead of eight gathers (the
///   same values, so the same bits); the remaining per-neighbour values (p/rho^2, and h or m where they vary) by scalar
///   loads.
/// Both compute only the moving particles' rows (PassContext::movingCount, Rows::Moving): the density rate and the
/// acceleration of a fixed wall particle are never integrated (its row is left as it was; the walls stay neighbours).
#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "core/simd_isa.hpp" // forcePairIsa
#include "physics/common/density.hpp"
#include "physics/common/momentum.hpp"
#include "physics/common/real_power.hpp"
#include "physics/pass.hpp"
#include "physics/pass_context.hpp"
#include "physics/walk.hpp"
#include "physics/water/density_diffusion.hpp"
#include "physics/water/hydrostatic_offset.hpp"
#include "search/sorted_cells.hpp"

namespace sph {

/// @brief What the fast row kernel reads and writes (plain pointers, so no vector type crosses an ABI boundary).
template <int Dim, class Real>
struct ContinuityMomentumArgs {
    std::array<const Real*, Dim> x, v;
    const Real *h, *m, *rho, *c; // c is read only with artificial viscosity
    const Real* q;               // pressure factor: p / rho^2 (symmetric form) or p (average form)
    // The neighbours' x, v, rho, c packed per particle (8 Reals, 64 bytes in double, 32 in float: x[0..Dim),
    // v[0..Dim), rho, c), for the AVX-512 kernels: aligned loads and a transpose replace 2 Dim + 2 gathers (nullptr:
    // the gathers). The engine fills it in double (fastArgs); the float benchmark walk fills its own.
    const Real* packed = nullptr;
    Real* drho;                     // density_rate
    std::array<Real*, Dim> acc;     // acceleration
    std::array<Real, Dim> g{};      // body force
    std::array<Real, Dim> length{}; // box lengths of the periodic axes (0 elsewhere)
    std::array<bool, Dim> periodic{};
    Real alpha = 0, beta = 0, eta = 0; // artificial viscosity
    // Morris et al.'s (1997) viscous term (force_bodies.hpp, MomentumBody): 2 mu / (rho_i rho_j) x.grad W /
    // (r^2 + eta^2 h^2) (v_i - vv_j), vv the walls' ghost velocity where they set one (viscous_velocity), else v.
    bool morris = false;
    Real mu2 = 0, morrisEta2 = 0; // 2 mu, and the guard eta^2
    std::array<const Real*, Dim> vv{};
    bool av = false, symmetric = true, weighted = false;
    bool uniformH = false, uniformMass = false; // every particle has the same h / the same mass (then not gathered)
    // delta-SPH density diffusion (density_diffusion.hpp) in the same walk, when diffusion is set: its sum over the
    // fluid neighbours (j < fluid), times ddScale = delta c0, is added to drho; with hydrostatic, Fourtakas's form, its
    // offset (1 - u)^(1/gamma) - 1 summed by the series of hydrostatic_offset.hpp (exact beyond its range).
    bool diffusion = false, hydrostatic = false;
    Real ddScale = 0, ddRho0 = 1, ddRho0OverB = 0;
    RealPower ddPower{7.0}; // x^gamma

    std::array<Real, Dim> ddG{};
    std::size_t fluid = 0;
    const HydrostaticOffset* offset = nullptr;
};

/// @brief Row kernel: writes drho[i] and acc[.][i] from the neighbours idx[0 .. count).
template <int Dim, class Real>
using ContinuityMomentumRow = void (*)(const ContinuityMomentumArgs<Dim, Real>&, std::size_t i,
                                       const std::uint32_t* idx, std::size_t count);

/// @brief The fast row kernel for kernel type k (nullptr for the Gaussian, the one kernel without a closed-form
/// (1/r) dW/dr of polynomials), for the build pairIsa() names (AVX-512, AVX2 or portable; the environment variable
/// SPH_PAIR_ISA chooses one: core/simd_isa.hpp).
template <int Dim, class Real>
ContinuityMomentumRow<Dim, Real> continuityMomentumRow(KernelType k, const ContinuityMomentumArgs<Dim, Real>& a);

/// @brief Whether the fast path handles this combination.
bool fastContinuityMomentum(const ContinuityDensity& c, const Momentum& m, KernelType k, HSymmetrisation s);

/// @brief Whether the fast path packs the neighbours' x, v, rho and c in its own array of 8 values per particle
/// (ContinuityMomentumArgs::packed: double on the AVX-512 build).
bool fastPathPacksNeighbours();

/// @brief Runs a continuity and a momentum pass in one loop over the pairs (the fast path when it applies), and,
/// when dd is given, the density diffusion pass that follows them (in the same walk on the fast path; after it, as
/// its own pass, on the generic one).
/// The caller runs whatever lies between them in the pipeline (the equation of state) first: it must neither read
/// density_rate nor write what continuity reads.
template <int Dim, class Real>
void runContinuityAndMomentum(const ContinuityDensity& c, const Momentum& m, const PassContext<Dim, Real>& ctx,
                              bool allowFast = true, const DensityDiffusion* dd = nullptr);

/// @brief The fast path without a stored neighbour list: the rows come straight from the sorted-cell search
/// (SortedCellSearch::forEachRow, the rows neighbours() would store, in the same order), so the result has the same
/// bits as runContinuityAndMomentum over the list, and the list's memory (4 bytes per pair, twice while it is
/// assembled) is never spent. ctx.neighbours is not read. The fixed walls' rows are not even searched. Returns the
/// number of pairs visited (of the moving rows); rowOffsets, when given, receives the CSR offsets of those rows (n + 1
/// entries, 8 bytes per particle, the walls' rows empty), so row lengths can still be checked.
/// @throws InvalidArgument unless fastContinuityMomentum() holds
template <int Dim, class Real>
std::size_t
runContinuityAndMomentumOverCells(const ContinuityDensity& c, const Momentum& m, const PassContext<Dim, Real>& ctx,
                                  const SortedCellSearch<Dim, Real>& search,
                                  std::vector<std::size_t>* rowOffsets = nullptr, const DensityDiffusion* dd = nullptr);

/// @brief The walk of continuity_density, momentum and an optional density_diffusion after them (physics/walk.hpp): the
/// water pipelines. The fast row kernel where fastContinuityMomentum() holds, also with no stored list.
struct ContinuityMomentumWalk {
    using First = ContinuityDensity;
    using Second = Momentum;
    using Trailing = DensityDiffusion;

    /// Not when an energy pass comes right after the momentum: that pair shares its own walk (MomentumEnergyWalk).
    static bool accepts(const std::vector<Pass>& passes, std::size_t, std::size_t second) {
        return !(second + 1 < passes.size() && std::holds_alternative<Energy>(passes[second + 1]));
    }
    template <int Dim, class Real>
    static void run(const ContinuityDensity& c, const Momentum& m, const DensityDiffusion* dd,
                    const PassContext<Dim, Real>& ctx) {
        runContinuityAndMomentum(c, m, ctx, true, dd);
    }
    static bool rowsFromCells(const ContinuityDensity& c, const Momentum& m, KernelType k, HSymmetrisation s) {
        return fastContinuityMomentum(c, m, k, s);
    }
    template <int Dim, class Real>
    static std::size_t runOverCells(const ContinuityDensity& c, const Momentum& m, const DensityDiffusion* dd,
                                    const PassContext<Dim, Real>& ctx, const SortedCellSearch<Dim, Real>& search,
                                    std::vector<std::size_t>* rowOffsets) {
        return runContinuityAndMomentumOverCells(c, m, ctx, search, rowOffsets, dd);
    }
    static std::string_view detail(const ContinuityDensity& c, const Momentum& m, KernelType k, HSymmetrisation s) {
        return fastContinuityMomentum(c, m, k, s) ? "vectorised row kernel" : "generic pair loop";
    }
    /// The fast path's pressure factors (one evaluation) and its packed neighbour records (kept).
    static WalkMemory memory(const ContinuityDensity& c, const Momentum& m, KernelType k, HSymmetrisation s) {
        if (!fastContinuityMomentum(c, m, k, s)) return {};
        return {1, fastPathPacksNeighbours() ? 8.0 : 0.0};
    }
};

} // namespace sph
