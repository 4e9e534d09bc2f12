#include "physics/viscosity_switch.hpp"

#include <cmath>
#include <cstdint>
#include <string>

#include "core/error.hpp"
#include "physics/gradh_density.hpp"

namespace sph {

void ViscositySwitch::validate() const {
    if (!(alphaMin >= 0))
        throw InvalidArgument("viscosity_switch: alpha_min must be >= 0, got " + std::to_string(alphaMin));
    if (!(alphaMax > alphaMin))
        throw InvalidArgument("viscosity_switch: alpha_max must be > alpha_min = " + std::to_string(alphaMin) +
                              ", got " + std::to_string(alphaMax));
    if (!(decay > 0)) throw InvalidArgument("viscosity_switch: decay must be > 0 (0.1), got " + std::to_string(decay));
}

std::vector<FieldUse> ViscositySwitch::fields() const {
    return {{field::smoothing_length, FieldKind::Scalar, false}, {field::sound_speed, FieldKind::Scalar, false},
            {kVelocityDivergence, FieldKind::Scalar, false},     {kVelocityCurl, FieldKind::Scalar, false},
            {kViscosityAlpha, FieldKind::Scalar, true},          {kViscosityAlphaRate, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void ViscositySwitch::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict c = p.data(field::sound_speed);
    const Real* __restrict divv = p.data(kVelocityDivergence);
    const Real* __restrict curl = p.data(kVelocityCurl);
    Real* __restrict alpha = p.data(kViscosityAlpha);
    Real* __restrict rate = p.data(kViscosityAlphaRate);
    const Real lo = Real(alphaMin), hi = Real(alphaMax), ell = Real(decay);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    for (std::int64_t i = 0; i < n; ++i) {
        if (alpha[i] == 0) alpha[i] = hi; // not yet set: start as at a shock
        const Real compression = divv[i] < 0 ? -divv[i] : Real(0);
        Real limiter = 1;
        if (balsara) {
            const Real d = std::abs(divv[i]);
            limiter = d > 0 ? d / (d + curl[i] + Real(1e-4) * c[i] / h[i]) : Real(0);
        }
        rate[i] = -(alpha[i] - lo) * ell * c[i] / h[i] + limiter * compression * (hi - alpha[i]);
    }
}

template void ViscositySwitch::run<1, double>(const PassContext<1, double>&) const;
template void ViscositySwitch::run<2, double>(const PassContext<2, double>&) const;
template void ViscositySwitch::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
