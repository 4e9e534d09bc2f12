#include "physics/common/energy.hpp"

#include <cmath>

#include "physics/common/force_bodies.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string Energy::describe() const {
    std::string s = form == PressureForm::Symmetric ? "form=symmetric" : "form=average";
    s += describeViscosity(artificialViscosity);
    if (viscosity > 0)
        s += ", viscosity mu=" + formatNumber(viscosity) +
             (viscousForm == ViscousForm::Morris ? " morris eta=" + formatNumber(viscousEta) : " strain_rate");
    if (artificialHeat)
        s += ", artificial heat g1=" + formatNumber(artificialHeat->g1) + " g2=" + formatNumber(artificialHeat->g2);
    if (correctedGradient) s += ", corrected_gradient=true";
    return s;
}

std::vector<FieldUse> Energy::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::velocity, FieldKind::Vector, false},
                               {field::density, FieldKind::Scalar, false},
                               {field::pressure, FieldKind::Scalar, false},
                               {field::internal_energy, FieldKind::Scalar, false},
                               rateOf(field::internal_energy_rate, FieldKind::Scalar, field::internal_energy)};
    if (artificialViscosity || artificialHeat) f.push_back({field::sound_speed, FieldKind::Scalar, false});
    if (viscosity != 0 && viscousForm == ViscousForm::StrainRate)
        f.push_back({field::strain_rate, FieldKind::Tensor, false});
    if (correctedGradient) f.push_back({field::gradient_correction, FieldKind::Tensor, false});
    return f;
}

template <int Dim, class Real>
void Energy::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const PressureFactors<Real> factors(p, form);
    auto body = makeEnergyBody(*this, p, factors);
    runPairPass(ctx, body, Rows::Moving); // a fixed particle's energy is not integrated
}

template void Energy::run<1, double>(const PassContext<1, double>&) const;
template void Energy::run<2, double>(const PassContext<2, double>&) const;
template void Energy::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
