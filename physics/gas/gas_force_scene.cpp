/// @file
/// @brief The scene binding of gas_force (physics/scene_binding.hpp): gamma defaults to the ideal-gas equation of
/// state's.
#include "physics/gas/gas_force.hpp"

#include <cmath>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys GasForce::sceneKeys(const PassTable&) {
    return {"type", "alpha", "beta", "viscosity_switch", "conductivity", "conductivity_signal", "formulation", "gamma"};
}
namespace {
constexpr std::string_view kSignals[] = {"pressure", "velocity"};
constexpr std::string_view kFormulations[] = {"density_energy", "pressure_energy"};
} // namespace

GasForce GasForce::fromScene(const Reader& r, Spec& s) {
    GasForce p;
    p.alpha = r.number("alpha", p.alpha);
    nonNegative(r, "alpha", p.alpha);
    p.beta = r.number("beta", p.beta);
    nonNegative(r, "beta", p.beta);
    p.alphaFromSwitch = r.optBoolean("viscosity_switch").value_or(false);
    p.conductivity = r.number("conductivity", p.conductivity);
    nonNegative(r, "conductivity", p.conductivity);
    p.signal = r.choice("conductivity_signal", kSignals, "pressure") == 0 ? ConductivitySignal::Pressure
                                                                          : ConductivitySignal::Velocity;
    p.formulation = r.choice("formulation", kFormulations, "density_energy") == 0 ? GasFormulation::DensityEnergy
                                                                                  : GasFormulation::PressureEnergy;
    p.gamma = r.number("gamma", s.idealGamma.value_or(1.4));
    r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
    return p;
}

// gamma, whose default is the ideal-gas equation of state's, is written as the number it took.
void GasForce::toScene(const GasForce& p, PassWriter& w) {
    w.number("alpha", p.alpha);
    w.number("beta", p.beta);
    w.boolean("viscosity_switch", p.alphaFromSwitch);
    w.number("conductivity", p.conductivity);
    w.string("conductivity_signal", kSignals[p.signal == ConductivitySignal::Pressure ? 0 : 1]);
    w.string("formulation", kFormulations[p.formulation == GasFormulation::DensityEnergy ? 0 : 1]);
    w.number("gamma", p.gamma);
}

} // namespace sph
