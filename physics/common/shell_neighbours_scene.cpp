/// @file
/// @brief The scene binding of convex_hull_shell (physics/scene_binding.hpp): no parameters.
#include "physics/common/shell_neighbours.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys ShellNeighbours::sceneKeys(const PassTable&) {
    return {"type"};
}
ShellNeighbours ShellNeighbours::fromScene(const Reader&, Spec&) {
    return {};
}
void ShellNeighbours::toScene(const ShellNeighbours&, PassWriter&) {}

} // namespace sph
