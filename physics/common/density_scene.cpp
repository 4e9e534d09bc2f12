/// @file
/// @brief The scene bindings of summation_density, normalised_density and continuity_density
/// (physics/scene_binding.hpp).
#include "physics/common/density.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys SummationDensity::sceneKeys(const PassTable&) {
    return {"type"};
}
SummationDensity SummationDensity::fromScene(const Reader&, Spec&) {
    return {};
}

SceneKeys NormalisedDensity::sceneKeys(const PassTable&) {
    return {"type"};
}
NormalisedDensity NormalisedDensity::fromScene(const Reader&, Spec&) {
    return {};
}

SceneKeys ContinuityDensity::sceneKeys(const PassTable&) {
    return {"type", "form"};
}
ContinuityDensity ContinuityDensity::fromScene(const Reader& r, Spec&) {
    constexpr std::string_view forms[] = {"mass", "rho_weighted"};
    ContinuityDensity p;
    p.form = r.choice("form", forms, "mass") == 0 ? ContinuityForm::Mass : ContinuityForm::RhoWeighted;
    return p;
}

} // namespace sph
