/// @file
/// @brief The scene binding of gradient_correction (physics/scene_binding.hpp).
#include "physics/corrections/gradient_correction.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys GradientCorrection::sceneKeys(const PassTable&) {
    return {"type", "form"};
}
GradientCorrection GradientCorrection::fromScene(const Reader& r, Spec&) {
    constexpr std::string_view forms[] = {"kernel", "cspm"};
    GradientCorrection p;
    p.form = r.choice("form", forms, "kernel") == 0 ? GradientCorrectionForm::Kernel : GradientCorrectionForm::Cspm;
    return p;
}

} // namespace sph
