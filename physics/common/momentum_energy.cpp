#include "physics/common/force_bodies.hpp"

namespace sph {

template <int Dim, class Real>
void runMomentumAndEnergy(const Momentum& m, const Energy& e, const PassContext<Dim, Real>& ctx) {
    if (!canFuse(m, e))
        throw InvalidArgument("runMomentumAndEnergy: the momentum and energy passes use different pressure forms");
    const PressureFactors<Real> factors(ctx.particles, m.form);
    MomentumEnergyBody<Dim, Real> body{makeMomentumBody(m, ctx.particles, factors),
                                       makeEnergyBody(e, ctx.particles, factors)};
    runPairPass(ctx, body, Rows::Moving);
}

template void runMomentumAndEnergy<1, double>(const Momentum&, const Energy&, const PassContext<1, double>&);
template void runMomentumAndEnergy<2, double>(const Momentum&, const Energy&, const PassContext<2, double>&);
template void runMomentumAndEnergy<3, double>(const Momentum&, const Energy&, const PassContext<3, double>&);

} // namespace sph
