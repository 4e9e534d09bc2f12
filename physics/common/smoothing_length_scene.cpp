/// @file
/// @brief The scene binding of smoothing_length (physics/scene_binding.hpp).
#include "physics/common/smoothing_length.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys SmoothingLengthUpdate::sceneKeys(const PassTable&) {
    return {"type", "mode"};
}
namespace {
constexpr std::string_view kModes[] = {"density", "rate"};
} // namespace

SmoothingLengthUpdate SmoothingLengthUpdate::fromScene(const Reader& r, Spec&) {
    SmoothingLengthUpdate p;
    p.mode = r.choice("mode", kModes, "density") == 0 ? SmoothingLengthMode::Density : SmoothingLengthMode::Rate;
    return p;
}

void SmoothingLengthUpdate::toScene(const SmoothingLengthUpdate& p, PassWriter& w) {
    w.string("mode", kModes[p.mode == SmoothingLengthMode::Density ? 0 : 1]);
}

} // namespace sph
