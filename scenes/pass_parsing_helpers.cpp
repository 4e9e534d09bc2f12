/// @file
/// @brief What the passes' scene bindings share (scenes/pass_parsing_helpers.hpp).
#include "scenes/pass_parsing_helpers.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <type_traits>

#include "core/error.hpp"
#include "scenes/scene_messages.hpp"

namespace sph::scene_detail {

std::optional<ArtificialViscosity> parseViscosity(const Reader& pass) {
    const auto r = pass.sub("artificial_viscosity", Kind::ArtificialViscosity);
    if (!r) return std::nullopt;
    ArtificialViscosity av;
    av.alpha = r->number("alpha", av.alpha);
    nonNegative(*r, "alpha", av.alpha);
    av.beta = r->number("beta", av.beta);
    nonNegative(*r, "beta", av.beta);
    av.eta = r->number("eta", av.eta);
    positive(*r, "eta", av.eta);
    return av;
}

void writeViscosity(PassWriter& pass, const std::optional<ArtificialViscosity>& av) {
    if (!av) return;
    PassWriter w = pass.sub("artificial_viscosity");
    w.number("alpha", av->alpha);
    w.number("beta", av->beta);
    w.number("eta", av->eta);
}

SceneKeys ForceTerms::keys() {
    return {"type", "form", "artificial_viscosity", "viscosity", "viscous_form", "viscous_eta"};
}

ForceTerms::ForceTerms(const Reader& r) {
    form = r.choice("form", kPressureForms, "symmetric") == 0 ? PressureForm::Symmetric : PressureForm::Average;
    artificialViscosity = parseViscosity(r);
    viscosity = r.number("viscosity", 0.0);
    nonNegative(r, "viscosity", viscosity);
    viscousForm =
        r.choice("viscous_form", kViscousForms, "strain_rate") == 0 ? ViscousForm::StrainRate : ViscousForm::Morris;
    viscousEta = r.number("viscous_eta", 0.1);
    nonNegative(r, "viscous_eta", viscousEta);
    r.check("viscous_eta", !r.find("viscous_eta") || viscousForm == ViscousForm::Morris,
            "is the guard of the Morris viscous term: it needs viscous_form = \"morris\" (and a viscosity)");
    correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
}

std::ptrdiff_t momentumIndex(const Spec& s) {
    for (std::size_t k = 0; k < s.passes.size(); ++k) {
        const bool momentum = std::visit(
            [](const auto& p) {
                if constexpr (requires { std::decay_t<decltype(p)>::sceneMomentum; })
                    return std::decay_t<decltype(p)>::sceneMomentum;
                else
                    return false;
            },
            s.passes[k]);
        if (momentum) return static_cast<std::ptrdiff_t>(k);
    }
    return -1;
}

bool hasBoundary(const Spec& s, BoundaryKind k) {
    return std::ranges::any_of(s.blocks, [&](const Block& b) { return b.wall == k; });
}

const Block& firstBlock(const Spec& s, BoundaryKind k) {
    return *std::ranges::find_if(s.blocks, [&](const Block& b) { return b.wall == k; });
}

BoundaryKind boundaryKind(std::string_view name) {
    const auto* k = std::ranges::find(kBoundaryKinds, name);
    if (k == std::end(kBoundaryKinds))
        throw InvalidState("no boundary kind '" + std::string(name) +
                           "' (one of none, dynamic, dummy, repulsive, mirror)");
    return static_cast<BoundaryKind>(k - std::begin(kBoundaryKinds));
}

double expectedSpeed(const Spec& s) {
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    double g = 0;
    for (std::size_t d = 0; d < dim; ++d)
        g += s.gravity[d] * s.gravity[d];
    g = std::sqrt(g);
    double top = -kInf, bottom = kInf, vmax = 0;
    for (const Block& b : s.blocks) {
        if (b.wall != BoundaryKind::None) continue;
        for (int c = 0; c < (1 << dim); ++c) { // the block's corners along -g
            double up = 0;
            for (std::size_t d = 0; d < dim; ++d)
                up -= (g > 0 ? s.gravity[d] / g : 0) * ((c >> d) & 1 ? b.hi[d] : b.lo[d]);
            top = std::max(top, up), bottom = std::min(bottom, up);
        }
        double v2 = 0;
        for (double v : b.velocity)
            v2 += v * v;
        vmax = std::max(vmax, std::sqrt(v2) + (b.perturbation ? std::abs(b.perturbation->amplitude) : 0) +
                                  (b.velocityField ? std::abs(b.velocityField->amplitude) : 0));
    }
    const double height = top > bottom ? top - bottom : 0;
    return std::max(std::sqrt(2 * g * height), vmax);
}

} // namespace sph::scene_detail
