/// @file
/// @brief The scene binding of smoothing_length (physics/scene_binding.hpp).
#include "physics/common/smoothing_length.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys SmoothingLengthUpdate::sceneKeys(const PassTable&) {
    return {"type", "mode"};
}
SmoothingLengthUpdate SmoothingLengthUpdate::fromScene(const Reader& r, Spec&) {
    constexpr std::string_view modes[] = {"density", "rate"};
    SmoothingLengthUpdate p;
    p.mode = r.choice("mode", modes, "density") == 0 ? SmoothingLengthMode::Density : SmoothingLengthMode::Rate;
    return p;
}

} // namespace sph
