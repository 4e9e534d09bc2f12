/// @file
/// @brief The scene binding of gradh_density (physics/scene_binding.hpp).
#include "physics/gas/gradh_density.hpp"

#include <cmath>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys GradhDensity::sceneKeys(const PassTable&) {
    return {"type", "eta", "tolerance", "max_iterations"};
}
GradhDensity GradhDensity::fromScene(const Reader& r, Spec&) {
    GradhDensity p;
    p.eta = r.number("eta", p.eta);
    positive(r, "eta", p.eta);
    p.tolerance = r.number("tolerance", p.tolerance);
    r.check("tolerance", p.tolerance > 0 && p.tolerance < 0.1, "must be in (0, 0.1) (1e-6 by default)");
    const double it = r.number("max_iterations", p.maxIterations);
    r.check("max_iterations", it >= 1 && it <= 1000 && it == std::floor(it), "must be a whole number in [1, 1000]");
    p.maxIterations = static_cast<int>(it);
    return p;
}

void GradhDensity::toScene(const GradhDensity& p, PassWriter& w) {
    w.number("eta", p.eta);
    w.number("tolerance", p.tolerance);
    w.integer("max_iterations", p.maxIterations);
}

} // namespace sph
