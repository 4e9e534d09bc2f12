/// @file
/// @brief The scene binding of density_diffusion (physics/scene_binding.hpp): the Tait law and gravity it takes from
/// the scene, after a continuity_density pass.
#include "physics/water/density_diffusion.hpp"

#include <string>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys DensityDiffusion::sceneKeys(const PassTable&) {
    return {"type", "delta", "form"};
}

namespace {
constexpr std::string_view kForms[] = {"fourtakas", "molteni"};
} // namespace

DensityDiffusion DensityDiffusion::fromScene(const Reader& r, Spec&) { // c0, rho0, gamma, gravity: completeScene
    DensityDiffusion p;
    p.form = r.choice("form", kForms, "fourtakas") == 0 ? DiffusionForm::Fourtakas : DiffusionForm::Molteni;
    p.delta = r.number("delta", p.delta);
    nonNegative(r, "delta", p.delta);
    return p;
}

void DensityDiffusion::completeScene(Spec& s, std::size_t index) {
    const std::string path = joinIndex("passes", index);
    const EquationOfState* eos = EquationOfState::firstInScene(s);
    if (!eos || eos->type != EosType::Tait)
        throw InvalidArgument(path + " (density_diffusion): it scales with the Tait c0 (and the fourtakas form "
                                     "uses its rho0 and gamma); put an equation_of_state pass with eos = "
                                     "\"tait\" among the passes");
    c0 = eos->c0, rho0 = eos->rho0, gamma = eos->gamma;
    gravity = s.gravity;
    const std::ptrdiff_t continuity = indexOf<ContinuityDensity>(s.passes);
    if (continuity < 0 || continuity >= static_cast<std::ptrdiff_t>(index))
        throw InvalidArgument(path + " (density_diffusion): it adds to the continuity equation's density_rate; "
                                     "put a continuity_density pass before it");
}

// c0, rho0, gamma and gravity are the scene's (completeScene), not keys.
void DensityDiffusion::toScene(const DensityDiffusion& p, PassWriter& w) {
    w.number("delta", p.delta);
    w.string("form", kForms[p.form == DiffusionForm::Fourtakas ? 0 : 1]);
}

} // namespace sph
