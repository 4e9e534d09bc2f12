/// @file
/// @brief The scene binding of wall_pressure (physics/scene_binding.hpp): the equation of state it inverts and the
/// gravity it takes from the scene, its dummy wall blocks, its place between the equation of state and the momentum
/// pass, and the wall kinds it cannot share a scene with.
#include "physics/walls/wall_pressure.hpp"

#include <algorithm>
#include <string>
#include <variant>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys WallPressure::sceneKeys(const PassTable&) {
    return {"type", "slip"};
}

namespace {
constexpr std::string_view kSlips[] = {"no_slip", "free_slip"};
} // namespace

WallPressure WallPressure::fromScene(const Reader& r, Spec&) { // gravity and the equation of state: completeScene
    WallPressure p;
    p.slip = r.choice("slip", kSlips, "no_slip") == 0 ? WallSlip::NoSlip : WallSlip::FreeSlip;
    return p;
}

void WallPressure::completeScene(Spec& s, std::size_t index) {
    const std::string path = joinIndex("passes", index);
    const EquationOfState* first = EquationOfState::firstInScene(s);
    const std::ptrdiff_t edac = indexOf<Edac>(s.passes);
    if (edac >= 0 && !first) {
        // EDAC evolves the fluid's pressure; the wall's density is that of the linear law EDAC's pressure stands
        // for, rho_w = rho0 (1 + p_w / (rho0 c0^2)) (Ramachandran & Puri 2019, Adami et al. 2012 with gamma = 1),
        // rho0 the fluid's density at rest.
        const auto fluid = std::ranges::find_if(s.blocks, [](const Block& b) { return b.wall == BoundaryKind::None; });
        eos = EquationOfState{EosType::Tait, 1.0, fluid != s.blocks.end() ? fluid->density : 1.0,
                              std::get<Edac>(s.passes[static_cast<std::size_t>(edac)]).c0};
    } else if (!first || first->type != EosType::Tait) {
        throw InvalidArgument(path + " (wall_pressure): the wall density inverts the Tait equation of state; "
                                     "put an equation_of_state pass with eos = \"tait\" before it (or an "
                                     "edac pass, whose c0 it then uses with gamma = 1)");
    } else {
        eos = *first;
    }
    gravity = s.gravity;
    if (!hasBoundary(s, BoundaryKind::Dummy))
        throw InvalidArgument(path + " (wall_pressure): no particle block has boundary = \"dummy\" (or is a "
                                     "container): the pass has no wall particles to set");
    if (indexOf<WallPressure>(s.passes) != static_cast<std::ptrdiff_t>(index)) return;
    // The first one's order: between the equation of state and the momentum pass.
    const auto k = static_cast<std::ptrdiff_t>(index);
    const std::ptrdiff_t momentum = momentumIndex(s);
    if (k < indexOf<EquationOfState>(s.passes) || (momentum >= 0 && k > momentum))
        throw InvalidArgument(path + " (wall_pressure): it overwrites the walls' pressure from the fluid's, so it must "
                                     "come after the equation_of_state pass and before the momentum pass");
    // The wall kinds it cannot share a scene with: it sets every particle past the fluid, or every fixed one.
    if (hasBoundary(s, BoundaryKind::Mirror))
        throw InvalidArgument(
            firstBlock(s, BoundaryKind::Mirror).path +
            ".boundary = \"mirror\": the wall_pressure pass of the dummy walls sets every particle "
            "past the fluid, where the mirror ghosts sit, so mirror and dummy walls cannot be mixed in "
            "one scene; make every container \"mirror\" (and drop wall_pressure) or every one \"dummy\"");
    if (hasBoundary(s, BoundaryKind::Dynamic))
        throw InvalidArgument(firstBlock(s, BoundaryKind::Dynamic).path +
                              ".boundary = \"dynamic\": the wall_pressure pass sets every fixed boundary particle, so "
                              "dynamic and dummy walls cannot be mixed in one scene; make this block \"dummy\" too");
}

// Only slip: gravity and the equation of state come from the rest of the scene (completeScene), viscous from the
// momentum pass (configure), and tension is no key.
void WallPressure::toScene(const WallPressure& p, PassWriter& w) {
    w.string("slip", kSlips[p.slip == WallSlip::NoSlip ? 0 : 1]);
}

} // namespace sph
