#include "physics/common/equation_of_state.hpp"

#include "physics/common/real_power.hpp"

#include <cmath>
#include <string>

#include "core/parallel.hpp"
#include "physics/describe.hpp"

namespace sph {

std::string EquationOfState::describe() const {
    switch (type) {
    case EosType::IdealGas:
        return "ideal_gas, gamma=" + formatNumber(gamma);
    case EosType::Tait:
        return "tait, gamma=" + formatNumber(gamma) + " rho0=" + formatNumber(rho0) + " c0=" + formatNumber(c0);
    case EosType::Isothermal:
        return "isothermal, c0=" + formatNumber(c0);
    }
    return "";
}

std::vector<FieldUse> EquationOfState::fields() const {
    std::vector<FieldUse> f = {{field::density, FieldKind::Scalar, false},
                               {field::pressure, FieldKind::Scalar, true},
                               {field::sound_speed, FieldKind::Scalar, true}};
    if (type == EosType::IdealGas) f.push_back({field::internal_energy, FieldKind::Scalar, false});
    return f;
}

void EquationOfState::validate() const {
    if (type == EosType::IdealGas && !(gamma > 1))
        throw InvalidArgument("equation_of_state: ideal gas needs gamma > 1, got " + std::to_string(gamma));
    if (type == EosType::Tait && !(gamma >= 1))
        throw InvalidArgument("equation_of_state: Tait needs gamma >= 1 (7 for water), got " + std::to_string(gamma));
    if (type != EosType::IdealGas && !(c0 > 0))
        throw InvalidArgument("equation_of_state: c0 must be > 0, got " + std::to_string(c0));
    if (type == EosType::Tait && !(rho0 > 0))
        throw InvalidArgument("equation_of_state: rho0 must be > 0, got " + std::to_string(rho0));
}

template <int Dim, class Real>
void EquationOfState::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    const std::int64_t n = static_cast<std::int64_t>(p.size());
    const Real* __restrict rho = p.data(field::density);
    Real* __restrict pr = p.data(field::pressure);
    Real* __restrict c = p.data(field::sound_speed);
    const Real g = Real(gamma);
    if (type == EosType::IdealGas) {
        const Real* __restrict e = p.data(field::internal_energy);
        parallelFor(0, n, [&](std::int64_t i) {
            pr[i] = (g - 1) * rho[i] * e[i];
            c[i] = std::sqrt(g * (g - 1) * std::max(e[i], Real(0)));
        });
    } else if (type == EosType::Tait) {
        const Real r0 = Real(rho0), cc = Real(c0), B = cc * cc * r0 / g;
        const RealPower pressurePower(gamma), soundPower(0.5 * (gamma - 1)); // whole numbers for gamma = 7
        parallelFor(0, n, [&](std::int64_t i) {
            const Real ratio = rho[i] / r0;
            pr[i] = B * (pressurePower(ratio) - 1);
            c[i] = cc * soundPower(ratio);
        });
    } else {
        const Real cc = Real(c0);
        parallelFor(0, n, [&](std::int64_t i) {
            pr[i] = cc * cc * rho[i];
            c[i] = cc;
        });
    }
}

template void EquationOfState::run<1, double>(const PassContext<1, double>&) const;
template void EquationOfState::run<2, double>(const PassContext<2, double>&) const;
template void EquationOfState::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
