/// @file
/// @brief The scene binding of equation_of_state (physics/scene_binding.hpp): the eos key that chooses the others, c0 =
/// "auto" (10 x the largest speed the scene expects), and the fluid's law the particle blocks take from the first
/// such pass.
#include "physics/common/equation_of_state.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <string>
#include <variant>
#include <vector>

#include "scenes/pass_parsing_helpers.hpp"

namespace sph {

using namespace scene_detail;

namespace {

constexpr std::string_view kEosTypes[] = {"ideal_gas", "tait", "isothermal"};

// What the particle blocks use of the law (Spec::fluid): c0, and for Tait the inverted law of the hydrostatic density.
FluidLaw fluidLaw(const EquationOfState& e) {
    FluidLaw f;
    if (e.type != EosType::IdealGas) f.c0 = e.c0;
    if (e.type == EosType::Tait)
        f.densityAtHead = [rho0 = e.rho0, invB = e.gamma / (e.c0 * e.c0 * e.rho0), invGamma = 1 / e.gamma](double gh) {
            return rho0 * std::pow(1 + rho0 * gh * invB, invGamma);
        };
    return f;
}

} // namespace

SceneKeys EquationOfState::sceneKeys(const PassTable& t) { // the eos decides the keys
    const std::string_view eos = t.string("eos", "ideal_gas");
    if (eos == "ideal_gas") return {"type", "eos", "gamma"};
    if (eos == "tait") return {"type", "eos", "gamma", "rho0", "c0"};
    if (eos == "isothermal") return {"type", "eos", "c0"};
    return {"type", "eos"};
}

void EquationOfState::checkSceneChoice(const PassTable& t) {
    const std::string path(t.path());
    const std::string_view eos = t.string("eos", "ideal_gas");
    const toml::node* eosNode = t.node("eos");
    if (eosNode && !eosNode->as_string())
        throw InvalidArgument(lineOf(eosNode) + path + ".eos = " + formatNode(*eosNode) +
                              ": expected a string, one of ideal_gas, "
                              "tait, isothermal");
    const std::vector<std::string_view> eosTypes(std::begin(kEosTypes), std::end(kEosTypes));
    if (std::ranges::find(eosTypes, eos) == eosTypes.end())
        throw InvalidArgument(lineOf(eosNode) + path + ".eos = \"" + std::string(eos) + "\": must be one of " +
                              joinNames(eosTypes) + suggestion(eos, eosTypes));
}

std::string EquationOfState::sceneChoice(const PassTable& t) {
    return "eos = \"" + std::string(t.string("eos", "ideal_gas")) + "\"";
}

EquationOfState EquationOfState::fromScene(const Reader& r, Spec& s) {
    EquationOfState p;
    p.type = static_cast<EosType>(r.choice("eos", kEosTypes, "ideal_gas"));
    switch (p.type) {
    case EosType::IdealGas:
        p.gamma = r.number("gamma", 1.4);
        r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
        if (!s.idealGamma) s.idealGamma = p.gamma;
        break;
    case EosType::Tait:
        p.gamma = r.number("gamma", 7.0);
        r.check("gamma", p.gamma >= 1 && std::isfinite(p.gamma), "Tait needs gamma >= 1 (7 for water)");
        p.rho0 = r.number("rho0", 1.0);
        positive(r, "rho0", p.rho0);
        if (const toml::node* c0 = r.find("c0"); c0 && c0->as_string()) {
            r.check("c0", c0->as_string()->get() == "auto",
                    "must be a number or \"auto\" (10 x the largest expected speed, from gravity and the fluid's "
                    "height or the initial velocity)");
            p.c0 = std::numeric_limits<double>::quiet_NaN(); // resolved once the particles are known (completeScene)
        } else {
            p.c0 = r.number("c0", 1.0);
            positive(r, "c0", p.c0);
        }
        break;
    case EosType::Isothermal:
        p.c0 = r.number("c0", 1.0);
        positive(r, "c0", p.c0);
        break;
    }
    if (!s.fluid) s.fluid = fluidLaw(p);
    return p;
}

// c0 = "auto": 10 x the largest expected speed (sqrt(2 g H) of the fluid's height H under gravity, or the fastest
// initial velocity).
void EquationOfState::completeScene(Spec& s, std::size_t index) {
    if (!std::isnan(c0)) return;
    const double speed = expectedSpeed(s);
    if (!(speed > 0))
        throw InvalidArgument(joinIndex("passes", index) +
                              ".c0 = \"auto\": no speed to scale it from: the fluid has "
                              "no height under gravity (a momentum body_force) and no initial velocity; give c0 "
                              "as a number (10 x the largest speed you expect)");
    c0 = 10 * speed;
    if (indexOf<EquationOfState>(s.passes) == static_cast<std::ptrdiff_t>(index)) s.fluid = fluidLaw(*this);
}

const EquationOfState* EquationOfState::firstInScene(Spec& s) {
    const std::ptrdiff_t k = indexOf<EquationOfState>(s.passes);
    if (k < 0) return nullptr;
    auto& e = std::get<EquationOfState>(s.passes[static_cast<std::size_t>(k)]);
    e.completeScene(s, static_cast<std::size_t>(k)); // c0 = "auto" resolved, if that pass has not come yet
    return &e;
}

// The keys of the eos (sceneKeys); c0 = "auto" is written as the number it resolved to (completeScene), which
// reads back to the same pass.
void EquationOfState::toScene(const EquationOfState& p, PassWriter& w) {
    w.string("eos", kEosTypes[static_cast<std::size_t>(p.type)]);
    if (p.type != EosType::Isothermal) w.number("gamma", p.gamma);
    if (p.type == EosType::Tait) w.number("rho0", p.rho0);
    if (p.type != EosType::IdealGas) w.number("c0", p.c0);
}

} // namespace sph
