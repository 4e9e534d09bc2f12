/// @file
/// @brief The scene binding of viscosity_switch (physics/scene_binding.hpp).
#include "physics/gas/viscosity_switch.hpp"

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

SceneKeys ViscositySwitch::sceneKeys(const PassTable&) {
    return {"type", "alpha_min", "alpha_max", "decay", "balsara", "form"};
}
namespace {
constexpr std::string_view kForms[] = {"morris_monaghan", "cullen_dehnen"};
} // namespace

ViscositySwitch ViscositySwitch::fromScene(const Reader& r, Spec&) {
    ViscositySwitch p;
    p.alphaMin = r.number("alpha_min", p.alphaMin);
    nonNegative(r, "alpha_min", p.alphaMin);
    p.alphaMax = r.number("alpha_max", p.alphaMax);
    r.check("alpha_max", p.alphaMax > p.alphaMin, "must be > alpha_min");
    p.decay = r.number("decay", p.decay);
    positive(r, "decay", p.decay);
    p.balsara = r.optBoolean("balsara").value_or(p.balsara);
    p.form = r.choice("form", kForms, "morris_monaghan") == 0 ? SwitchForm::MorrisMonaghan : SwitchForm::CullenDehnen;
    return p;
}

void ViscositySwitch::toScene(const ViscositySwitch& p, PassWriter& w) {
    w.number("alpha_min", p.alphaMin);
    w.number("alpha_max", p.alphaMax);
    w.number("decay", p.decay);
    w.boolean("balsara", p.balsara);
    w.string("form", kForms[p.form == SwitchForm::MorrisMonaghan ? 0 : 1]);
}

} // namespace sph
