/// @file
/// @brief The scene binding of eulerian (physics/scene_binding.hpp): the last pass, with the density integrated.
#include "physics/water/eulerian.hpp"

#include <string>
#include <variant>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys EulerianAdvection::sceneKeys(const PassTable&) {
    return {"type", "corrected_gradient"};
}

EulerianAdvection EulerianAdvection::fromScene(const Reader& r, Spec&) {
    EulerianAdvection p;
    p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
    return p;
}

// The Eulerian frame: the pass adds the convective terms to every rate, so it comes last, and the density of the
// fixed nodes has to be integrated (a kernel sum over particles that do not move never changes).
void EulerianAdvection::completeScene(Spec& s, std::size_t index) {
    if (indexOf<EulerianAdvection>(s.passes) != static_cast<std::ptrdiff_t>(index)) return; // the first one
    const std::string at = joinIndex("passes", index) + " (eulerian)";
    if (index + 1 != s.passes.size())
        throw InvalidArgument(at +
                              ": it adds the convective terms to the rates every other pass computes; make "
                              "it the last pass (" +
                              joinIndex("passes", s.passes.size() - 1) + " is '" +
                              std::string(passName(s.passes.back())) + "')");
    if (indexOf<ContinuityDensity>(s.passes) < 0)
        throw InvalidArgument(at + ": the particles stay fixed, so their density must be integrated; add a "
                                   "continuity_density pass (and no summation_density, normalised_density or "
                                   "reconstructed_density)");
    for (std::size_t q = 0; q < s.passes.size(); ++q) {
        const Pass& p = s.passes[q];
        if (std::holds_alternative<SummationDensity>(p) || std::holds_alternative<NormalisedDensity>(p) ||
            std::holds_alternative<ReconstructedDensity>(p) || std::holds_alternative<GradhDensity>(p))
            throw InvalidArgument(joinIndex("passes", q) + " (" + std::string(passName(p)) + "): with the " +
                                  "eulerian pass the particles stay fixed and a kernel sum would hold the density "
                                  "constant; use continuity_density alone");
    }
}

void EulerianAdvection::toScene(const EulerianAdvection& p, PassWriter& w) {
    w.boolean("corrected_gradient", p.correctedGradient);
}

} // namespace sph
