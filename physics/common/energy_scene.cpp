/// @file
/// @brief The scene binding of energy (physics/scene_binding.hpp): the terms it shares with momentum, its artificial
/// heat.
#include "physics/common/energy.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys Energy::sceneKeys(const PassTable&) {
    SceneKeys k = ForceTerms::keys();
    k.insert(k.end(), {"artificial_heat", "corrected_gradient"});
    return k;
}

Energy Energy::fromScene(const Reader& r, Spec&) {
    const ForceTerms terms(r);
    Energy p;
    terms.apply(p);
    if (const auto heat = r.sub("artificial_heat", Kind::ArtificialHeat)) {
        ArtificialHeat ah;
        ah.g1 = heat->number("g1", ah.g1);
        nonNegative(*heat, "g1", ah.g1);
        ah.g2 = heat->number("g2", ah.g2);
        nonNegative(*heat, "g2", ah.g2);
        p.artificialHeat = ah;
    }
    return p;
}

void Energy::toScene(const Energy& p, PassWriter& w) {
    ForceTerms::write(p, w);
    if (p.artificialHeat) {
        PassWriter heat = w.sub("artificial_heat");
        heat.number("g1", p.artificialHeat->g1);
        heat.number("g2", p.artificialHeat->g2);
    }
}

} // namespace sph
