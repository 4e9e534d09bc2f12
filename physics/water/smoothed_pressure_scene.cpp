/// @file
/// @brief The scene binding of smoothed_pressure (physics/scene_binding.hpp).
#include "physics/water/smoothed_pressure.hpp"

#include <cmath>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys SmoothedPressure::sceneKeys(const PassTable&) {
    return {"type", "gamma"};
}
SmoothedPressure SmoothedPressure::fromScene(const Reader& r, Spec& s) {
    SmoothedPressure p;
    p.gamma = r.number("gamma", 1.4);
    r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
    if (!s.idealGamma) s.idealGamma = p.gamma;
    return p;
}

void SmoothedPressure::toScene(const SmoothedPressure& p, PassWriter& w) {
    w.number("gamma", p.gamma);
}

} // namespace sph
