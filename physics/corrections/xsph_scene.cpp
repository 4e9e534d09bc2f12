/// @file
/// @brief The scene binding of xsph (physics/scene_binding.hpp).
#include "physics/corrections/xsph.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys Xsph::sceneKeys(const PassTable&) {
    return {"type", "epsilon"};
}
Xsph Xsph::fromScene(const Reader& r, Spec&) {
    Xsph p;
    p.epsilon = r.number("epsilon", p.epsilon);
    r.check("epsilon", p.epsilon >= 0 && p.epsilon <= 1, "must be in [0, 1] (Monaghan suggests 0.5)");
    return p;
}

void Xsph::toScene(const Xsph& p, PassWriter& w) {
    w.number("epsilon", p.epsilon);
}

} // namespace sph
