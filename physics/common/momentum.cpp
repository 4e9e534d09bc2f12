#include "physics/common/momentum.hpp"

#include "physics/common/force_bodies.hpp"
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
    runPairPass(ctx, body, Rows::Moving); // fixed particles do not accelerate
}

template void Momentum::run<1, double>(const PassContext<1, double>&) const;
template void Momentum::run<2, double>(const PassContext<2, double>&) const;
template void Momentum::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
