/// @file
/// @brief The scene binding of edac (physics/scene_binding.hpp): no equation of state beside it, and before the
/// momentum pass.
#include "physics/water/edac.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys Edac::sceneKeys(const PassTable&) {
    return {"type", "c0", "alpha"};
}

Edac Edac::fromScene(const Reader& r, Spec&) {
    Edac p;
    p.c0 = r.requiredNumber("c0", "the artificial sound speed, 10 x the largest flow speed");
    positive(r, "c0", p.c0);
    p.alpha = r.number("alpha", p.alpha);
    nonNegative(r, "alpha", p.alpha);
    return p;
}

void Edac::completeScene(Spec& s, std::size_t index) {
    const auto k = static_cast<std::ptrdiff_t>(index);
    if (indexOf<Edac>(s.passes) != k) return; // the rules name the first one
    const std::ptrdiff_t eos = indexOf<EquationOfState>(s.passes);
    if (eos >= 0)
        throw InvalidArgument(joinIndex("passes", index) + " (edac): it evolves the pressure itself, and " +
                              joinIndex("passes", static_cast<std::size_t>(eos)) +
                              " (equation_of_state) would overwrite it; use one of the two");
    const std::ptrdiff_t momentum = momentumIndex(s);
    if (momentum >= 0 && k > momentum)
        throw InvalidArgument(joinIndex("passes", index) +
                              " (edac): the momentum pass reads its pressure and sound speed; put edac before it");
}

void Edac::toScene(const Edac& p, PassWriter& w) {
    w.number("c0", p.c0);
    w.number("alpha", p.alpha);
}

} // namespace sph
