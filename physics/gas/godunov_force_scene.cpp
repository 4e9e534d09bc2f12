/// @file
/// @brief The scene binding of godunov_force (physics/scene_binding.hpp): gamma defaults to the ideal-gas equation of
/// state's.
#include "physics/gas/godunov_force.hpp"

#include <cmath>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys GodunovForce::sceneKeys(const PassTable&) {
    return {"type", "gamma", "order"};
}
GodunovForce GodunovForce::fromScene(const Reader& r, Spec& s) {
    GodunovForce p;
    p.gamma = r.number("gamma", s.idealGamma.value_or(1.4));
    r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
    const double order = r.number("order", 2);
    r.check("order", order == 1 || order == 2, "must be 1 (the particles' states) or 2 (limited mid-point states)");
    p.order = static_cast<int>(order);
    return p;
}

// gamma, whose default is the ideal-gas equation of state's, is written as the number it took.
void GodunovForce::toScene(const GodunovForce& p, PassWriter& w) {
    w.number("gamma", p.gamma);
    w.integer("order", p.order);
}

} // namespace sph
