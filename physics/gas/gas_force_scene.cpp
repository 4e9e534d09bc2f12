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
GasForce GasForce::fromScene(const Reader& r, Spec& s) {
    constexpr std::string_view signals[] = {"pressure", "velocity"};
    constexpr std::string_view formulations[] = {"density_energy", "pressure_energy"};
    GasForce p;
    p.alpha = r.number("alpha", p.alpha);
    nonNegative(r, "alpha", p.alpha);
    p.beta = r.number("beta", p.beta);
    nonNegative(r, "beta", p.beta);
    p.alphaFromSwitch = r.optBoolean("viscosity_switch").value_or(false);
    p.conductivity = r.number("conductivity", p.conductivity);
    nonNegative(r, "conductivity", p.conductivity);
    p.signal = r.choice("conductivity_signal", signals, "pressure") == 0 ? ConductivitySignal::Pressure
                                                                         : ConductivitySignal::Velocity;
    p.formulation = r.choice("formulation", formulations, "density_energy") == 0 ? GasFormulation::DensityEnergy
                                                                                 : GasFormulation::PressureEnergy;
    p.gamma = r.number("gamma", s.idealGamma.value_or(1.4));
    r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
    return p;
}

} // namespace sph
