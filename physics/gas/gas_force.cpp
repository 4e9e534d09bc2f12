#include "physics/gas/gas_force.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <type_traits>
#include <vector>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "physics/describe.hpp"
#include "physics/gas/gas_lanes.hpp"
#include "physics/gas/gradh_density.hpp"

namespace sph {

void GasForce::validate() const {
    if (!(alpha >= 0)) throw InvalidArgument("gas_force: alpha must be >= 0, got " + std::to_string(alpha));
    if (!(beta >= 0)) throw InvalidArgument("gas_force: beta must be >= 0, got " + std::to_string(beta));
    if (formulation == GasFormulation::PressureEnergy && !(gamma > 1))
        throw InvalidArgument("gas_force: the pressure-energy form needs gamma > 1, got " + std::to_string(gamma));
    if (!(conductivity >= 0))
        throw InvalidArgument("gas_force: conductivity must be >= 0 (0 = off), got " + std::to_string(conductivity));
}

std::string GasForce::describe() const {
    std::string s = alphaFromSwitch ? "alpha from the viscosity_switch" : "alpha=" + formatNumber(alpha);
    s += ", beta=" + formatNumber(beta) + ", conductivity=" + formatNumber(conductivity);
    if (conductivity > 0) s += signal == ConductivitySignal::Pressure ? " (pressure signal)" : " (velocity signal)";
    if (formulation == GasFormulation::DensityEnergy) return s + ", formulation=density_energy";
    return s + ", formulation=pressure_energy gamma=" + formatNumber(gamma);
}

std::vector<FieldUse> GasForce::fields() const {
    std::vector<FieldUse> f = {{field::mass, FieldKind::Scalar, false},
                               {field::velocity, FieldKind::Vector, false},
                               {field::smoothing_length, FieldKind::Scalar, false},
                               {field::density, FieldKind::Scalar, false},
                               {field::pressure, FieldKind::Scalar, false},
                               {field::sound_speed, FieldKind::Scalar, false},
                               {field::internal_energy, FieldKind::Scalar, false},
                               {field::gradh_omega, FieldKind::Scalar, false},
                               rateOf(field::acceleration, FieldKind::Vector, field::velocity),
                               rateOf(field::internal_energy_rate, FieldKind::Scalar, field::internal_energy)};
    if (alphaFromSwitch) f.push_back({field::viscosity_alpha, FieldKind::Scalar, false});
    return f;
}

template <int Dim, class Real>
void GasForce::run(const PassContext<Dim, Real>& ctx) const {
    auto& pm = ctx.particles;
    const auto& p = std::as_const(pm);
    const auto& list = ctx.neighbours;
    const auto x = p.positions();
    const auto v = p.vector(field::velocity);
    const Real* __restrict m = p.data(field::mass);
    const Real* __restrict h = p.data(field::smoothing_length);
    const Real* __restrict rho = p.data(field::density);
    const Real* __restrict pr = p.data(field::pressure);
    const Real* __restrict c = p.data(field::sound_speed);
    const Real* __restrict u = p.data(field::internal_energy);
    const Real* __restrict omega = p.data(field::gradh_omega);
    // alpha_i: the switch's (with the Cullen & Dehnen instant rise max(alpha_i, alpha_loc,i)), else the constant alpha
    // (an array either way: the pair loop reads alpha_j without a branch).
    std::vector<Real> alphaAll(p.size(), Real(alpha));
    if (alphaFromSwitch) {
        const Real* sw = p.data(field::viscosity_alpha);
        const Real* local = p.hasField(field::viscosity_alpha_local) ? p.data(field::viscosity_alpha_local) : nullptr;
        for (std::size_t i = 0; i < p.size(); ++i)
            alphaAll[i] = local ? std::max(sw[i], local[i]) : sw[i];
    }
    const Real* __restrict alphaI = alphaAll.data();
    const auto acc = pm.vector(field::acceleration);
    Real* __restrict du = pm.data(field::internal_energy_rate);
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    // Per particle, once: density-energy q_i = P_i / (Omega_i rho_i^2) (and g_i = 1); pressure-energy
    // q_i = (gamma - 1) u_i / P_i and g_i = (gamma - 1) u_i, the pair factor then being g_i g_j (q_i/g_i, q_j/g_j).
    const bool pe = formulation == GasFormulation::PressureEnergy;
    std::vector<Real> q(static_cast<std::size_t>(n)), gu(static_cast<std::size_t>(n), Real(1)),
        hInv(static_cast<std::size_t>(n));
    for (std::int64_t i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        hInv[k] = Real(1) / h[i];
        if (pe) {
            gu[k] = Real(gamma - 1) * u[i];
            q[k] = gu[k] / pr[i];
        } else {
            q[k] = pr[i] / (omega[i] * rho[i] * rho[i]);
        }
    }
    // The rows on SIMD lanes over blocks of particles (gas_lanes.hpp): the same bits as one particle at a time.
    GasForceLaneArgs<Dim, Real> args;
    args.list = &list;
    args.box = ctx.box;
    args.x = x;
    args.v = v;
    args.m = m;
    args.h = h;
    args.hInv = hInv.data();
    args.rho = rho;
    args.pr = pr;
    args.c = c;
    args.u = u;
    args.alpha = alphaI;
    args.q = q.data();
    args.gu = gu.data();
    args.acc = acc;
    args.du = du;
    args.beta = Real(beta);
    args.conductivity = Real(conductivity);
    args.bySpeed = signal == ConductivitySignal::Velocity;
    args.n = n;
    const auto block = gasForceBlock<Dim, Real>(ctx.kernel, pe, conductivity > 0);
    parallelForDynamicWith(
        0, (n + kGasLanes - 1) / kGasLanes, [] { return GasLaneScratch<Real>{}; },
        [&](std::int64_t b, GasLaneScratch<Real>& scratch) { block(args, b * kGasLanes, scratch); },
        n >= kGasParallelFrom, 256 / kGasLanes);
}

template void GasForce::run<1, double>(const PassContext<1, double>&) const;
template void GasForce::run<2, double>(const PassContext<2, double>&) const;
template void GasForce::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
