#include "physics/common/momentum_energy.hpp"

#include <array>
#include <cstddef>

#include "core/parallel.hpp"
#include "core/simd_isa.hpp"
#include "physics/common/force_bodies.hpp"
#include "physics/common/pair_lanes.hpp"

namespace sph {
namespace {

// The fused walk of the textbook gas scheme (momentum and energy with the same Monaghan viscosity, no physical
// viscosity, no corrected gradient, no artificial heat): MomentumBody's and EnergyBody's expressions in their order,
// the options known at compile time, and v_ij . x_ij and Pi_ij, which both bodies form from the same inputs, formed
// once. The same bits as the generic fused body.
template <int Dim, class Real, bool Symmetric>
struct TextbookBody {
    struct Acc {
        Real a[Dim];
        Real de;
    };
    const Real *m, *rho, *q, *w, *c;
    std::array<const Real*, Dim> v;
    std::array<Real*, Dim> acc;
    Real* de;
    ArtificialViscosity pi;
    Real g[Dim];
    Acc begin(std::size_t) const { return Acc{}; }
    [[gnu::always_inline]] void pair(std::size_t i, std::size_t j, const PairGeometry<Dim, Real>& geo, Acc& s) const {
        Real vdotx = 0, vdotg = 0;
        for (int d = 0; d < Dim; ++d)
            vdotx += (v[d][i] - v[d][j]) * geo.dx[d];
        const Real Pi = pi(vdotx, geo.r2, geo.h, c[i], c[j], rho[i], rho[j]);
        // momentum: -m_j (P_ij + Pi_ij) grad W (the pressure factor as MomentumBody forms it)
        const Real P = (Symmetric ? q[i] + q[j] : (q[i] + q[j]) * (w[i] * w[j])) + Pi;
        for (int d = 0; d < Dim; ++d)
            s.a[d] -= m[j] * P * geo.gradW[d];
        // energy: 1/2 m_j (P_ij + Pi_ij) v_ij . grad W (the pressure factor as EnergyBody forms it)
        const Real Pe = Symmetric ? q[i] + q[j] : (q[i] + q[j]) * w[i] * w[j];
        for (int d = 0; d < Dim; ++d)
            vdotg += (v[d][i] - v[d][j]) * geo.gradW[d];
        s.de += Real(0.5) * m[j] * (Pe + Pi) * vdotg;
    }
    void end(std::size_t i, const Acc& s) const {
        for (int d = 0; d < Dim; ++d)
            acc[d][i] = s.a[d] + g[d];
        de[i] = s.de;
    }
};

bool sameViscosity(const ArtificialViscosity& a, const ArtificialViscosity& b) {
    return a.alpha == b.alpha && a.beta == b.beta && a.eta == b.eta;
}

// Whether the textbook body computes this pair of passes.
bool textbook(const Momentum& m, const Energy& e) {
    return m.artificialViscosity && e.artificialViscosity &&
           sameViscosity(*m.artificialViscosity, *e.artificialViscosity) && m.viscosity == 0 && e.viscosity == 0 &&
           !m.correctedGradient && !e.correctedGradient && !e.artificialHeat;
}

template <bool Symmetric, int Dim, class Real>
void runTextbook(const Momentum& mom, const PressureFactors<Real>& factors, const PassContext<Dim, Real>& ctx) {
    auto& pm = ctx.particles;
    const auto& p = std::as_const(pm);
    if (ctx.hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops()) { // on SIMD lanes: the same bits
        TextbookLaneArgs<Dim, Real> args;
        args.in = laneInput(ctx, Rows::Moving);
        args.v = p.vector(field::velocity);
        args.m = p.data(field::mass);
        args.rho = p.data(field::density);
        args.q = factors.q.data();
        args.w = factors.w.data();
        args.c = p.data(field::sound_speed);
        args.acc = pm.vector(field::acceleration);
        args.de = pm.data(field::internal_energy_rate);
        for (int d = 0; d < Dim; ++d)
            args.g[static_cast<std::size_t>(d)] = Real(mom.bodyForce[static_cast<std::size_t>(d)]);
        args.alpha = mom.artificialViscosity->alpha;
        args.beta = mom.artificialViscosity->beta;
        args.eta = mom.artificialViscosity->eta;
        runLaneBlocks(args, textbookBlock<Dim, Real>(ctx.kernel, Symmetric));
        return;
    }
    TextbookBody<Dim, Real, Symmetric> body{};
    body.m = p.data(field::mass);
    body.rho = p.data(field::density);
    body.q = factors.q.data();
    body.w = factors.w.data();
    body.c = p.data(field::sound_speed);
    body.v = p.vector(field::velocity);
    body.acc = pm.vector(field::acceleration);
    body.de = pm.data(field::internal_energy_rate);
    body.pi = *mom.artificialViscosity;
    for (int d = 0; d < Dim; ++d)
        body.g[d] = Real(mom.bodyForce[static_cast<std::size_t>(d)]);
    runPairPass(ctx, body, Rows::Moving);
}

} // namespace

template <int Dim, class Real>
void runMomentumAndEnergy(const Momentum& m, const Energy& e, const PassContext<Dim, Real>& ctx) {
    if (!canFuse(m, e))
        throw InvalidArgument("runMomentumAndEnergy: the momentum and energy passes use different pressure forms");
    const PressureFactors<Real> factors(ctx.particles, m.form);
    if (textbook(m, e)) {
        if (m.form == PressureForm::Symmetric)
            runTextbook<true>(m, factors, ctx);
        else
            runTextbook<false>(m, factors, ctx);
        return;
    }
    MomentumEnergyBody<Dim, Real> body{makeMomentumBody(m, ctx.particles, factors),
                                       makeEnergyBody(e, ctx.particles, factors)};
    runPairPass(ctx, body, Rows::Moving);
}

template void runMomentumAndEnergy<1, double>(const Momentum&, const Energy&, const PassContext<1, double>&);
template void runMomentumAndEnergy<2, double>(const Momentum&, const Energy&, const PassContext<2, double>&);
template void runMomentumAndEnergy<3, double>(const Momentum&, const Energy&, const PassContext<3, double>&);

} // namespace sph
