/// @file
/// @brief The scene binding of strain_rate (physics/scene_binding.hpp).
#include "physics/common/strain_rate.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys StrainRate::sceneKeys(const PassTable&) {
    return {"type", "corrected_gradient"};
}
StrainRate StrainRate::fromScene(const Reader& r, Spec&) {
    StrainRate p;
    p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
    return p;
}

void StrainRate::toScene(const StrainRate& p, PassWriter& w) {
    w.boolean("corrected_gradient", p.correctedGradient);
}

} // namespace sph
