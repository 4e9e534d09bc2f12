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

namespace {

// K::evaluate(r, h, w, dwdr) with 1/h given (the per-pair division hoisted out of the pair loop): the same expressions
// in the same order, so the same bits.
template <class K, class Real>
[[gnu::always_inline]] inline void kernelAt(Real r, Real h, Real hInv, Real& w, Real& dwdr) {
    const Real kappa = static_cast<Real>(K::kappa);
    const Real q = r < kappa * h ? std::min(r * hInv, kappa) : kappa;
    Real f, dfdq;
    K::shape(q, f, dfdq);
    Real norm = K::template sigma<Real>();
    for (int k = 0; k < K::dim; ++k)
        norm *= hInv;
    w = norm * f;
    dwdr = norm * hInv * dfdq;
}

} // namespace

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
    const auto& box = ctx.box;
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
    const Real b = Real(beta), au = Real(conductivity);
    const bool bySpeed = signal == ConductivitySignal::Velocity;
    // The rows for kernel K, the formulation and the conduction term fixed at compile time (PE, Conduct).
    auto rows = [&](auto kernel, auto pressureEnergy, auto conduction) {
        using K = decltype(kernel);
        constexpr bool PE = decltype(pressureEnergy)::value, Conduct = decltype(conduction)::value;
        const Real kappa = Real(K::kappa);
        parallelForDynamic(
            0, n,
            [&](std::int64_t ii) {
                const auto i = static_cast<std::size_t>(ii);
                const Real hi = h[i], qi = q[i], ai = alphaI[i];
                Real a[Dim] = {}, dui = 0, dissU = 0;
                for (const std::uint32_t jj : list.neighbours(i)) {
                    const std::size_t j = jj;
                    Real dx[Dim], r2 = 0;
                    for (int d = 0; d < Dim; ++d) {
                        dx[d] = box.minimumImage(x[d][i] - x[d][j], d);
                        r2 += dx[d] * dx[d];
                    }
                    const Real hj = h[j], hmax = hi > hj ? hi : hj;
                    if (!(r2 < kappa * kappa * hmax * hmax) || !(r2 > 0)) continue; // outside both supports
                    const Real r = std::sqrt(r2);
                    Real wi, dwi, wj, dwj;
                    kernelAt<K>(r, hi, hInv[i], wi, dwi);
                    kernelAt<K>(r, hj, hInv[j], wj, dwj);
                    Real w = 0; // v_ij . rhat_ij
                    for (int d = 0; d < Dim; ++d) {
                        dx[d] = Dim == 1 ? std::copysign(Real(1), dx[d]) : dx[d] / r; // 1-D: r = |dx| exactly
                        w += (v[d][i] - v[d][j]) * dx[d];
                    }
                    const Real fbar = Real(0.5) * (dwi + dwj); // gradbar W = fbar rhat
                    // pressure: grad W(h_i), grad W(h_j); pressure-energy: (gamma-1)^2 u_i u_j (dW_i/P_i + dW_j/P_j)
                    Real f = PE ? gu[j] * qi * dwi + gu[i] * q[j] * dwj : qi * dwi + q[j] * dwj;
                    dui += (PE ? gu[j] : Real(1)) * qi * m[j] * w * dwi;
                    const Real rhobar = Real(0.5) * (rho[i] + rho[j]);
                    if (w < 0) {
                        const Real aij = Real(0.5) * (ai + alphaI[j]);
                        const Real vsig = c[i] + c[j] - b * w;
                        const Real Pi = -Real(0.5) * aij * vsig * w / rhobar;
                        f += Pi * fbar;
                        dissU += Real(0.5) * m[j] * Pi * w * fbar;
                    }
                    if constexpr (Conduct) {
                        const Real vu = bySpeed ? std::abs(w) : std::sqrt(std::abs(pr[i] - pr[j]) / rhobar);
                        dissU += m[j] * au * vu * (u[i] - u[j]) / rhobar * fbar;
                    }
                    for (int d = 0; d < Dim; ++d)
                        a[d] -= m[j] * f * dx[d];
                }
                for (int d = 0; d < Dim; ++d)
                    acc[d][i] = a[d];
                du[i] = dui + dissU;
            },
            n >= kGasParallelFrom);
    };
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) {
        using T = std::true_type;
        using F = std::false_type;
        if (pe)
            conductivity > 0 ? rows(kernel, T{}, T{}) : rows(kernel, T{}, F{});
        else
            conductivity > 0 ? rows(kernel, F{}, T{}) : rows(kernel, F{}, F{});
    });
}

template void GasForce::run<1, double>(const PassContext<1, double>&) const;
template void GasForce::run<2, double>(const PassContext<2, double>&) const;
template void GasForce::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
