/// @file
/// @brief The scene binding of repulsive_wall (physics/scene_binding.hpp): its wall points are the boundary =
/// "repulsive" blocks (their spacing the default range), and it comes after the momentum pass.
#include "physics/walls/repulsive_wall.hpp"

#include <cmath>
#include <string>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys RepulsiveWall::sceneKeys(const PassTable&) {
    return {"type", "strength", "range", "exponents"};
}

RepulsiveWall RepulsiveWall::fromScene(const Reader& r, Spec&) { // the points: buildSetup; the default range below
    RepulsiveWall p;
    p.strength = r.requiredNumber("strength", "D, a squared speed: Liu & Liu take 5 g H for a dam break");
    positive(r, "strength", p.strength);
    p.range = r.number("range", 0.0);
    if (r.has("range")) positive(r, "range", p.range);
    if (const auto e = r.optNumbers("exponents", 2, "n1 and n2")) {
        r.check("exponents",
                (*e)[0] == std::floor((*e)[0]) && (*e)[1] == std::floor((*e)[1]) && (*e)[1] > 0 && (*e)[0] > (*e)[1] &&
                    (*e)[0] <= 64,
                "must be two whole numbers n1 > n2 > 0 (Monaghan: [12, 4])");
        p.n1 = static_cast<int>((*e)[0]);
        p.n2 = static_cast<int>((*e)[1]);
    }
    return p;
}

void RepulsiveWall::completeScene(Spec& s, std::size_t index) {
    const std::string path = joinIndex("passes", index);
    if (!hasBoundary(s, BoundaryKind::Repulsive))
        throw InvalidArgument(path + " (repulsive_wall): no particle block has boundary = \"repulsive\": the "
                                     "pass has no wall points");
    if (!(range > 0)) range = firstBlock(s, BoundaryKind::Repulsive).spacing;
    if (!(range > 0))
        throw InvalidArgument(path + ".range: the repulsive wall block is not a lattice; give range (r0)");
    // The first one's order: after the momentum pass, which resets the acceleration it adds to.
    const auto k = static_cast<std::ptrdiff_t>(index);
    const std::ptrdiff_t momentum = momentumIndex(s);
    if (indexOf<RepulsiveWall>(s.passes) == k && (momentum < 0 || k < momentum))
        throw InvalidArgument(path +
                              " (repulsive_wall): it adds to the acceleration that a momentum pass computes; put "
                              "it after the momentum pass");
}

// range, when the block did not give it, is written as the spacing it took (completeScene); the points are the
// repulsive blocks', not keys.
void RepulsiveWall::toScene(const RepulsiveWall& p, PassWriter& w) {
    w.number("strength", p.strength);
    w.number("range", p.range);
    w.integers("exponents", {p.n1, p.n2});
}

} // namespace sph
