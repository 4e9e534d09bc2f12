/// @file
/// @brief The scene binding of elastic_stress (physics/scene_binding.hpp).
#include "physics/solids/elastic_stress.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys ElasticStress::sceneKeys(const PassTable&) {
    return {"type", "shear_modulus", "corrected_gradient"};
}
ElasticStress ElasticStress::fromScene(const Reader& r, Spec&) {
    ElasticStress p;
    p.shearModulus = r.requiredNumber("shear_modulus", "the shear modulus G = E / (2 (1 + nu))");
    positive(r, "shear_modulus", p.shearModulus);
    p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
    return p;
}

void ElasticStress::toScene(const ElasticStress& p, PassWriter& w) {
    w.number("shear_modulus", p.shearModulus);
    w.boolean("corrected_gradient", p.correctedGradient);
}

} // namespace sph
