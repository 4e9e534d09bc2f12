#include "physics/water/continuity_momentum.hpp"

#include <immintrin.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <type_traits>
#include <utility>

#include "core/simd_isa.hpp"
#include "physics/common/force_bodies.hpp"

namespace sph {

// The 64-byte vectors below never cross a call boundary of this file (everything is inlined into the row functions),
// so GCC's note that passing them changes the ABI without AVX-512 does not apply. (Popped at the end of the file: the
// templates are instantiated there.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace portable {
#ifdef SPH_LANES_PORTABLE_ONLY
#include "core/simd_isa_generic.inc"
#else
constexpr int kPartBytes = 16;
#include "core/simd_isa_split.inc"
#endif
#include "physics/water/continuity_momentum_rows.inc"
} // namespace portable

#ifndef SPH_LANES_PORTABLE_ONLY // (core/simd_isa.hpp)
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
constexpr int kPartBytes = 32;
#include "core/simd_isa_split.inc"
#include "physics/water/continuity_momentum_rows.inc"
} // namespace avx2
#pragma GCC pop_options

// Everything between push_options and pop_options is compiled for AVX-512 (as in search/candidate_scan.cpp); only the
// row functions, with plain pointers in and out, are called from outside.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
#include "core/parallel.hpp"
#include "core/simd_isa_avx512.inc"
#include "physics/water/continuity_momentum_rows.inc"
} // namespace avx512
#pragma GCC pop_options
#endif

namespace {

template <class Real>
bool allEqual(const Real* x, std::size_t n) {
    bool same = true;
    for (std::size_t i = 1; i < n; ++i)
        same &= x[i] == x[0];
    return same;
}

} // namespace

template <int Dim, class Real>
ContinuityMomentumRow<Dim, Real> continuityMomentumRow(KernelType k, const ContinuityMomentumArgs<Dim, Real>& a) {
#ifndef SPH_LANES_PORTABLE_ONLY
    switch (pairIsa()) {
    case PairIsa::Avx512:
        return avx512::pick<Dim, Real>(k, a);
    case PairIsa::Avx2:
        return avx2::pick<Dim, Real>(k, a);
    default:
        break;
    }
#endif
    return portable::pick<Dim, Real>(k, a); // Scalar too: the row kernel has no scalar loop
}

bool fastPathPacksNeighbours() {
    return pairIsa() == PairIsa::Avx512;
}

bool fastContinuityMomentum(const ContinuityDensity&, const Momentum& m, KernelType k, HSymmetrisation s) {
    return k != KernelType::Gaussian && k != KernelType::QuarticSpline && s == HSymmetrisation::ArithmeticMean &&
           (m.viscosity == 0 || m.viscousForm == ViscousForm::Morris) && !m.correctedGradient;
}

namespace {

// The packed neighbour records of the AVX-512 double kernel (ContinuityMomentumArgs::packed), kept between calls (one
// buffer per calling thread: no page faults per evaluation).
template <class Real>
AlignedVector<Real>& packedBuffer() {
    thread_local AlignedVector<Real> buffer;
    return buffer;
}

template <int Dim, class Real>
ContinuityMomentumArgs<Dim, Real> fastArgs(const ContinuityDensity& c, const Momentum& m,
                                           const PassContext<Dim, Real>& ctx, Real* q, const DensityDiffusion* dd,
                                           const HydrostaticOffset* offset) {
    if (!fastContinuityMomentum(c, m, ctx.kernel, ctx.hsym))
        throw InvalidArgument(
            "continuity + momentum: the fast row kernel needs a kernel other than the Gaussian and the quartic spline, "
            "h_symmetrisation arithmetic_mean, no strain-rate viscosity and no corrected gradient");
    auto& p = ctx.particles;
    const auto& cp = std::as_const(p);
    ContinuityMomentumArgs<Dim, Real> a;
    a.x = cp.positions();
    a.v = cp.vector(field::velocity);
    a.h = cp.data(field::smoothing_length);
    a.m = cp.data(field::mass);
    a.rho = cp.data(field::density);
    a.c = m.artificialViscosity ? cp.data(field::sound_speed) : a.rho; // read only with viscosity
    // The pressure factor of pressure_factors.hpp (the same expressions, so the same bits), filled by the caller.
    const Real* pr = cp.data(field::pressure);
    const bool symmetric = m.form == PressureForm::Symmetric;
    const auto n = static_cast<std::int64_t>(p.size());
    parallelFor(0, n, [&](std::int64_t i) {
        const Real inv = Real(1) / a.rho[i];
        q[i] = symmetric ? pr[i] * inv * inv : pr[i];
    });
    a.q = q;
    if constexpr (std::is_same_v<Real, double>) {
        if (fastPathPacksNeighbours()) {
            AlignedVector<Real>& packed = packedBuffer<Real>();
            if (packed.size() < 8 * p.size()) packed.resize(8 * p.size());
            Real* w = packed.data();
            parallelFor(0, n, [&](std::int64_t i) {
                Real* r = w + 8 * i;
                for (int d = 0; d < Dim; ++d)
                    r[d] = a.x[d][i], r[Dim + d] = a.v[d][i];
                r[2 * Dim] = a.rho[i];
                r[2 * Dim + 1] = a.c[i];
                for (int f = 2 * Dim + 2; f < 8; ++f)
                    r[f] = 0;
            });
            a.packed = w;
        }
    }
    a.uniformH = allEqual(a.h, p.size());
    a.uniformMass = allEqual(a.m, p.size());
    a.drho = p.data(field::density_rate);
    a.acc = p.vector(field::acceleration);
    for (int d = 0; d < Dim; ++d) {
        a.g[d] = Real(m.bodyForce[static_cast<std::size_t>(d)]);
        a.periodic[d] = ctx.box.periodic[d];
        a.length[d] = ctx.box.periodic[d] ? ctx.box.length(d) : Real(0);
    }
    if (m.artificialViscosity) {
        a.av = true;
        a.alpha = Real(m.artificialViscosity->alpha);
        a.beta = Real(m.artificialViscosity->beta);
        a.eta = Real(m.artificialViscosity->eta);
    }
    a.symmetric = m.form == PressureForm::Symmetric;
    a.weighted = c.form == ContinuityForm::RhoWeighted;
    if (m.viscosity != 0) { // Morris (fastContinuityMomentum): as makeMomentumBody
        a.morris = true;
        a.mu2 = Real(2) * Real(m.viscosity); // MomentumBody::morrisCoefficient's 2 * mu
        a.morrisEta2 = Real(m.viscousEta * m.viscousEta);
        a.vv = cp.hasField(field::viscous_velocity) ? cp.vector(field::viscous_velocity) : a.v;
    }
    if (dd) { // the parameters of DensityDiffusion::run, in the same precision
        dd->validate();
        a.diffusion = true;
        a.hydrostatic = dd->form == DiffusionForm::Fourtakas;
        a.ddScale = Real(dd->delta * dd->c0);
        a.ddRho0 = Real(dd->rho0);
        a.ddPower = RealPower(dd->gamma);
        a.ddRho0OverB = Real(dd->gamma / (dd->c0 * dd->c0));
        for (int d = 0; d < Dim; ++d)
            a.ddG[d] = Real(dd->gravity[static_cast<std::size_t>(d)]);
        a.fluid = ctx.movingCount();
        a.offset = offset;
    }
    return a;
}

} // namespace

template <int Dim, class Real>
void runContinuityAndMomentum(const ContinuityDensity& c, const Momentum& m, const PassContext<Dim, Real>& ctx,
                              bool allowFast, const DensityDiffusion* dd) {
    auto& p = ctx.particles;
    if (!(allowFast && fastContinuityMomentum(c, m, ctx.kernel, ctx.hsym))) {
        const PressureFactors<Real> factors(p, m.form);
        ContinuityMomentumBody<Dim, Real> body{makeContinuityBody(c, p), makeMomentumBody(m, p, factors)};
        runPairPass(ctx, body, Rows::Moving);
        if (dd) dd->run(ctx);
        return;
    }
    const std::unique_ptr<Real[]> q(new Real[p.size()]); // no zero-fill: every entry is written
    const HydrostaticOffset offset(dd ? 1 / dd->gamma : 1.0 / 7);
    const auto a = fastArgs(c, m, ctx, q.get(), dd, &offset);
    const auto row = continuityMomentumRow<Dim, Real>(ctx.kernel, a);
    const NeighbourList& list = ctx.neighbours;
    if (list.kind != ListKind::Full)
        throw InvalidArgument("pair passes need a full neighbour list (each particle owns its accumulator)");
    if (list.particleCount() != p.size())
        throw InvalidState("continuity + momentum: the neighbour list has " + std::to_string(list.particleCount()) +
                           " rows for " + std::to_string(p.size()) + " particles; rebuild it after resizing");
    const std::size_t* offsets = list.offsets.data();
    const std::uint32_t* indices = list.indices.data();
    // The moving particles' rows only (Rows::Moving, as the generic path): a fixed wall particle's density rate and
    // acceleration are never integrated. The walls stay neighbours.
    const auto n = static_cast<std::int64_t>(ctx.movingCount());
    parallelForDynamic(0, n, [&](std::int64_t ii) {
        const auto i = static_cast<std::size_t>(ii);
        row(a, i, indices + offsets[i], offsets[i + 1] - offsets[i]);
    });
}

template <int Dim, class Real>
std::size_t runContinuityAndMomentumOverCells(const ContinuityDensity& c, const Momentum& m,
                                              const PassContext<Dim, Real>& ctx,
                                              const SortedCellSearch<Dim, Real>& search,
                                              std::vector<std::size_t>* rowOffsets, const DensityDiffusion* dd) {
    struct Pack {
        ContinuityMomentumArgs<Dim, Real> args;
        ContinuityMomentumRow<Dim, Real> row;
        std::size_t* counts; // row i's length at counts[i + 1], or nullptr
    } pack{};
    const std::size_t n = ctx.particles.size();
    const std::unique_ptr<Real[]> q(new Real[n]); // no zero-fill: every entry is written
    const HydrostaticOffset offset(dd ? 1 / dd->gamma : 1.0 / 7);
    pack.args = fastArgs(c, m, ctx, q.get(), dd, &offset);
    pack.row = continuityMomentumRow<Dim, Real>(ctx.kernel, pack.args);
    if (rowOffsets) {
        rowOffsets->assign(n + 1, 0); // the rows not visited (fixed walls) stay empty
        pack.counts = rowOffsets->data();
    }
    const std::size_t pairs = search.forEachRow(
        [](void* context, std::size_t i, const std::uint32_t* idx, std::size_t count) {
            const auto* k = static_cast<const Pack*>(context);
            k->row(k->args, i, idx, count);
            if (k->counts) k->counts[i + 1] = count;
        },
        &pack, ctx.movingCount()); // the moving particles' rows only, as over the list
    if (rowOffsets)
        for (std::size_t i = 0; i < n; ++i)
            (*rowOffsets)[i + 1] += (*rowOffsets)[i];
    return pairs;
}

template ContinuityMomentumRow<3, float> continuityMomentumRow<3, float>(KernelType,
                                                                         const ContinuityMomentumArgs<3, float>&);
#define SPH_CM_INSTANTIATE(DIM)                                                                                        \
    template ContinuityMomentumRow<DIM, double> continuityMomentumRow<DIM, double>(                                    \
        KernelType, const ContinuityMomentumArgs<DIM, double>&);                                                       \
    template void runContinuityAndMomentum<DIM, double>(                                                               \
        const ContinuityDensity&, const Momentum&, const PassContext<DIM, double>&, bool, const DensityDiffusion*);    \
    template std::size_t runContinuityAndMomentumOverCells<DIM, double>(                                               \
        const ContinuityDensity&, const Momentum&, const PassContext<DIM, double>&,                                    \
        const SortedCellSearch<DIM, double>&, std::vector<std::size_t>*, const DensityDiffusion*)
SPH_CM_INSTANTIATE(1);
SPH_CM_INSTANTIATE(2);
SPH_CM_INSTANTIATE(3);

} // namespace sph

#pragma GCC diagnostic pop
