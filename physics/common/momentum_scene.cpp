/// @file
/// @brief The scene binding of momentum (physics/scene_binding.hpp): the terms it shares with energy, its body force
/// (the scene's gravity: the first momentum pass's).
#include "physics/common/momentum.hpp"

#include <cmath>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys Momentum::sceneKeys(const PassTable&) {
    SceneKeys k = ForceTerms::keys();
    k.insert(k.end(), {"body_force", "corrected_gradient"});
    return k;
}

Momentum Momentum::fromScene(const Reader& r, Spec& s) {
    const ForceTerms terms(r);
    Momentum p;
    terms.apply(p);
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    if (const auto g = r.optNumbers("body_force", dim, kDimWhat)) {
        for (std::size_t d = 0; d < dim; ++d) {
            r.check("body_force", std::isfinite((*g)[d]), "components must be finite");
            p.bodyForce[d] = (*g)[d];
        }
    }
    if (!s.gravitySet) s.gravity = p.bodyForce, s.gravitySet = true;
    return p;
}

void Momentum::toScene(const Momentum& p, PassWriter& w) {
    ForceTerms::write(p, w);
    w.dimVector("body_force", p.bodyForce);
}

} // namespace sph
