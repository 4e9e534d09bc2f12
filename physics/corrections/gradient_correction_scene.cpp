/// @file
/// @brief The scene binding of gradient_correction (physics/scene_binding.hpp).
#include "physics/corrections/gradient_correction.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys GradientCorrection::sceneKeys(const PassTable&) {
    return {"type", "form"};
}
namespace {
constexpr std::string_view kForms[] = {"kernel", "cspm"};
} // namespace

GradientCorrection GradientCorrection::fromScene(const Reader& r, Spec&) {
    GradientCorrection p;
    p.form = r.choice("form", kForms, "kernel") == 0 ? GradientCorrectionForm::Kernel : GradientCorrectionForm::Cspm;
    return p;
}

void GradientCorrection::toScene(const GradientCorrection& p, PassWriter& w) {
    w.string("form", kForms[p.form == GradientCorrectionForm::Kernel ? 0 : 1]);
}

} // namespace sph
