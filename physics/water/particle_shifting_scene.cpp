/// @file
/// @brief The scene binding of particle_shifting (physics/scene_binding.hpp).
#include "physics/water/particle_shifting.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys ParticleShifting::sceneKeys(const PassTable&) {
    return {"type", "coefficient", "speed", "spacing", "free_surface", "surface_threshold"};
}
ParticleShifting ParticleShifting::fromScene(const Reader& r, Spec&) {
    ParticleShifting p;
    p.coefficient = r.number("coefficient", p.coefficient);
    nonNegative(r, "coefficient", p.coefficient);
    p.speed = r.requiredNumber("speed", "the largest flow speed U; the shift velocity scales with it");
    positive(r, "speed", p.speed);
    p.spacing = r.requiredNumber("spacing", "the initial particle spacing dp");
    positive(r, "spacing", p.spacing);
    p.freeSurface = r.optBoolean("free_surface").value_or(false);
    p.surfaceThreshold = r.number("surface_threshold", 0.0);
    nonNegative(r, "surface_threshold", p.surfaceThreshold);
    return p;
}

void ParticleShifting::toScene(const ParticleShifting& p, PassWriter& w) {
    w.number("coefficient", p.coefficient);
    w.number("speed", p.speed);
    w.number("spacing", p.spacing);
    w.boolean("free_surface", p.freeSurface);
    w.number("surface_threshold", p.surfaceThreshold);
}

} // namespace sph
