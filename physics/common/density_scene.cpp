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
void SummationDensity::toScene(const SummationDensity&, PassWriter&) {}

SceneKeys NormalisedDensity::sceneKeys(const PassTable&) {
    return {"type"};
}
NormalisedDensity NormalisedDensity::fromScene(const Reader&, Spec&) {
    return {};
}
void NormalisedDensity::toScene(const NormalisedDensity&, PassWriter&) {}

SceneKeys ContinuityDensity::sceneKeys(const PassTable&) {
    return {"type", "form"};
}
namespace {
constexpr std::string_view kContinuityForms[] = {"mass", "rho_weighted"};
} // namespace

ContinuityDensity ContinuityDensity::fromScene(const Reader& r, Spec&) {
    ContinuityDensity p;
    p.form = r.choice("form", kContinuityForms, "mass") == 0 ? ContinuityForm::Mass : ContinuityForm::RhoWeighted;
    return p;
}

void ContinuityDensity::toScene(const ContinuityDensity& p, PassWriter& w) {
    w.string("form", kContinuityForms[p.form == ContinuityForm::Mass ? 0 : 1]);
}

} // namespace sph
