/// @file
/// @brief The scene binding of reconstructed_density (physics/scene_binding.hpp).
#include "physics/corrections/reconstructed_density.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys ReconstructedDensity::sceneKeys(const PassTable&) {
    return {"type"};
}
ReconstructedDensity ReconstructedDensity::fromScene(const Reader&, Spec&) {
    return {};
}

void ReconstructedDensity::toScene(const ReconstructedDensity&, PassWriter&) {}

} // namespace sph
