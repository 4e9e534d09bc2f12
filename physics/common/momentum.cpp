#include "physics/common/momentum.hpp"

#include "core/simd_isa.hpp"
#include "physics/common/force_bodies.hpp"
#include "physics/common/pair_lanes.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string Momentum::describe() const {
    std::string s = form == PressureForm::Symmetric ? "form=symmetric" : "form=average";
    s += describeViscosity(artificialViscosity);
    if (viscosity > 0)
        s += ", viscosity mu=" + formatNumber(viscosity) +
             (viscousForm == ViscousForm::Morris ? " morris eta=" + formatNumber(viscousEta) : " strain_rate");
    if (bodyForce != std::array<double, 3>{0, 0, 0}) s += ", body force " + describeVector(bodyForce);
    if (correctedGradient) s += ", corrected_gradient=true";
    return s;
}

std::vector<FieldUse> Momentum::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::density, FieldKind::Scalar, false},
                               {field::pressure, FieldKind::Scalar, false},
                               rateOf(field::acceleration, FieldKind::Vector, field::velocity)};
    if (artificialViscosity) {
        f.push_back({field::velocity, FieldKind::Vector, false});
        f.push_back({field::sound_speed, FieldKind::Scalar, false});
    }
    if (viscosity != 0 && viscousForm == ViscousForm::StrainRate)
        f.push_back({field::strain_rate, FieldKind::Tensor, false});
    if (viscosity != 0 && viscousForm == ViscousForm::Morris && !artificialViscosity)
        f.push_back({field::velocity, FieldKind::Vector, false});
    if (correctedGradient) f.push_back({field::gradient_correction, FieldKind::Tensor, false});
    return f;
}

template <int Dim, class Real>
void Momentum::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const PressureFactors<Real> factors(p, form);
    auto body = makeMomentumBody(*this, p, factors);
    const bool lanes = !correctedGradient && (viscosity == 0 || viscousForm == ViscousForm::Morris) &&
                       ctx.hsym != HSymmetrisation::AveragedKernel && !scalarPairLoops();
    if (lanes) { // on SIMD lanes over particles, MomentumBody's expressions: the same bits (pair_lanes.hpp)
        MomentumLaneArgs<Dim, Real> args;
        args.in = laneInput(ctx, Rows::Moving); // fixed particles do not accelerate
        args.v = body.v;
        args.vv = body.vv;
        args.m = body.m;
        args.rho = body.rho;
        args.q = body.q;
        args.w = body.w;
        args.c = body.c;
        args.acc = body.acc;
        for (int d = 0; d < Dim; ++d)
            args.g[static_cast<std::size_t>(d)] = body.g[d];
        args.symmetric = body.symmetric;
        args.av = body.av;
        args.morris = body.viscous && body.morris;
        args.alpha = body.pi.alpha;
        args.beta = body.pi.beta;
        args.eta = body.pi.eta;
        args.mu = body.mu;
        args.eta2 = body.eta2;
        runLaneBlocks(args, momentumBlock<Dim, Real>(ctx.kernel));
        return;
    }
    runPairPass(ctx, body, Rows::Moving); // fixed particles do not accelerate
}

template void Momentum::run<1, double>(const PassContext<1, double>&) const;
template void Momentum::run<2, double>(const PassContext<2, double>&) const;
template void Momentum::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
