/// @file
/// @brief The [[passes]] blocks: one PassSchema<P> per pass type (its keys, defaults, ranges and parse), found by the
/// pass's name through the Pass variant.
#include "scenes/scene_spec.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <type_traits>

#include "core/error.hpp"
#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"

namespace sph::scene_detail {

namespace {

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

// One schema per alternative of Pass: its allowed keys (in the order of the format reference) and its parser.
// PassSchema<P> has no primary definition, so an alternative without a schema does not compile.
using Keys = std::vector<std::string_view>;
template <class P>
struct PassSchema;

template <>
struct PassSchema<SummationDensity> {
    static Keys keys(const toml::table&) { return {"type"}; }
    static SummationDensity parse(const Reader&, Spec&) { return {}; }
};

template <>
struct PassSchema<NormalisedDensity> {
    static Keys keys(const toml::table&) { return {"type"}; }
    static NormalisedDensity parse(const Reader&, Spec&) { return {}; }
};

template <>
struct PassSchema<ContinuityDensity> {
    static Keys keys(const toml::table&) { return {"type", "form"}; }
    static ContinuityDensity parse(const Reader& r, Spec&) {
        constexpr std::string_view forms[] = {"mass", "rho_weighted"};
        ContinuityDensity p;
        p.form = r.choice("form", forms, "mass") == 0 ? ContinuityForm::Mass : ContinuityForm::RhoWeighted;
        return p;
    }
};

template <>
struct PassSchema<ReconstructedDensity> {
    static Keys keys(const toml::table&) { return {"type"}; }
    static ReconstructedDensity parse(const Reader&, Spec&) { return {}; }
};

template <>
struct PassSchema<EquationOfState> {
    static Keys keys(const toml::table& t) { // the eos decides the keys
        const std::string_view eos = stringAt(t, "eos", "ideal_gas");
        if (eos == "ideal_gas") return {"type", "eos", "gamma"};
        if (eos == "tait") return {"type", "eos", "gamma", "rho0", "c0"};
        if (eos == "isothermal") return {"type", "eos", "c0"};
        return {"type", "eos"};
    }
    static EquationOfState parse(const Reader& r, Spec& s) {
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
                p.c0 = std::numeric_limits<double>::quiet_NaN(); // resolved once the particles are known
                s.autoC0.push_back(s.passes.size());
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
        if (!s.firstEos) s.firstEos = p;
        return p;
    }
};

template <>
struct PassSchema<GradientCorrection> {
    static Keys keys(const toml::table&) { return {"type", "form"}; }
    static GradientCorrection parse(const Reader& r, Spec&) {
        constexpr std::string_view forms[] = {"kernel", "cspm"};
        GradientCorrection p;
        p.form = r.choice("form", forms, "kernel") == 0 ? GradientCorrectionForm::Kernel : GradientCorrectionForm::Cspm;
        return p;
    }
};

template <>
struct PassSchema<StrainRate> {
    static Keys keys(const toml::table&) { return {"type", "corrected_gradient"}; }
    static StrainRate parse(const Reader& r, Spec&) {
        StrainRate p;
        p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
        return p;
    }
};

// The terms momentum and energy share, read in this order (the first bad key is the one reported).
struct ForceTerms {
    PressureForm form;
    std::optional<ArtificialViscosity> artificialViscosity;
    double viscosity;
    ViscousForm viscousForm;
    double viscousEta;
    bool correctedGradient;

    static Keys keys() { return {"type", "form", "artificial_viscosity", "viscosity", "viscous_form", "viscous_eta"}; }
    explicit ForceTerms(const Reader& r) {
        constexpr std::string_view pressureForms[] = {"symmetric", "average"};
        form = r.choice("form", pressureForms, "symmetric") == 0 ? PressureForm::Symmetric : PressureForm::Average;
        artificialViscosity = parseViscosity(r);
        viscosity = r.number("viscosity", 0.0);
        nonNegative(r, "viscosity", viscosity);
        constexpr std::string_view viscousForms[] = {"strain_rate", "morris"};
        viscousForm =
            r.choice("viscous_form", viscousForms, "strain_rate") == 0 ? ViscousForm::StrainRate : ViscousForm::Morris;
        viscousEta = r.number("viscous_eta", 0.1);
        nonNegative(r, "viscous_eta", viscousEta);
        r.check("viscous_eta", !r.find("viscous_eta") || viscousForm == ViscousForm::Morris,
                "is the guard of the Morris viscous term: it needs viscous_form = \"morris\" (and a viscosity)");
        correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
    }
    template <class P>
    void apply(P& p) const {
        p.form = form;
        p.artificialViscosity = artificialViscosity;
        p.viscosity = viscosity;
        p.viscousForm = viscousForm;
        p.viscousEta = viscousEta;
        p.correctedGradient = correctedGradient;
    }
};

template <>
struct PassSchema<Momentum> {
    static Keys keys(const toml::table&) {
        Keys k = ForceTerms::keys();
        k.insert(k.end(), {"body_force", "corrected_gradient"});
        return k;
    }
    static Momentum parse(const Reader& r, Spec& s) {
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
};

template <>
struct PassSchema<Energy> {
    static Keys keys(const toml::table&) {
        Keys k = ForceTerms::keys();
        k.insert(k.end(), {"artificial_heat", "corrected_gradient"});
        return k;
    }
    static Energy parse(const Reader& r, Spec&) {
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
};

template <>
struct PassSchema<SmoothingLengthUpdate> {
    static Keys keys(const toml::table&) { return {"type", "mode"}; }
    static SmoothingLengthUpdate parse(const Reader& r, Spec&) {
        constexpr std::string_view modes[] = {"density", "rate"};
        SmoothingLengthUpdate p;
        p.mode = r.choice("mode", modes, "density") == 0 ? SmoothingLengthMode::Density : SmoothingLengthMode::Rate;
        return p;
    }
};

template <>
struct PassSchema<ElasticStress> {
    static Keys keys(const toml::table&) { return {"type", "shear_modulus", "corrected_gradient"}; }
    static ElasticStress parse(const Reader& r, Spec&) {
        ElasticStress p;
        p.shearModulus = r.requiredNumber("shear_modulus", "the shear modulus G = E / (2 (1 + nu))");
        positive(r, "shear_modulus", p.shearModulus);
        p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
        return p;
    }
};

template <>
struct PassSchema<StressMomentum> {
    static Keys keys(const toml::table&) {
        return {"type", "artificial_viscosity", "artificial_stress", "corrected_gradient", "body_force"};
    }
    static StressMomentum parse(const Reader& r, Spec& s) {
        StressMomentum p;
        p.artificialViscosity = parseViscosity(r);
        if (const auto as = r.sub("artificial_stress", Kind::ArtificialStress)) {
            ArtificialStress a;
            a.epsilon = as->number("epsilon", a.epsilon);
            positive(*as, "epsilon", a.epsilon);
            a.exponent = as->number("exponent", a.exponent);
            positive(*as, "exponent", a.exponent);
            a.spacing = as->requiredNumber("spacing", "the initial particle spacing dp of f = W(r) / W(dp)");
            positive(*as, "spacing", a.spacing);
            p.artificialStress = a;
        }
        p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
        const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
        if (const auto g = r.optNumbers("body_force", dim, kDimWhat))
            for (std::size_t d = 0; d < dim; ++d) {
                r.check("body_force", std::isfinite((*g)[d]), "components must be finite");
                p.bodyForce[d] = (*g)[d];
            }
        return p;
    }
};

template <>
struct PassSchema<Xsph> {
    static Keys keys(const toml::table&) { return {"type", "epsilon"}; }
    static Xsph parse(const Reader& r, Spec&) {
        Xsph p;
        p.epsilon = r.number("epsilon", p.epsilon);
        r.check("epsilon", p.epsilon >= 0 && p.epsilon <= 1, "must be in [0, 1] (Monaghan suggests 0.5)");
        return p;
    }
};

template <>
struct PassSchema<ParticleShifting> {
    static Keys keys(const toml::table&) {
        return {"type", "coefficient", "speed", "spacing", "free_surface", "surface_threshold"};
    }
    static ParticleShifting parse(const Reader& r, Spec&) {
        ParticleShifting p;
        p.coefficient = r.number("coefficient", p.coefficient);
        nonNegative(r, "coefficient", p.coefficient);
        p.speed = r.requiredNumber("speed", "the largest flow speed U; the shift velocity scales with it");
        positive(r, "speed", p.speed);
        p.spacing = r.requiredNumber("spacing", "the initial particle spacing dp");
        positive(r, "spacing", p.spacing);
        p.freeSurface = r.optBoolean("free_surface").value_or(false);
        p.surfaceThreshold = r.number("surface_threshold", 0.0);
        nonNegative(r, "surface_threshold", p.surfaceThreshold);
        return p;
    }
};

template <>
struct PassSchema<GradhDensity> {
    static Keys keys(const toml::table&) { return {"type", "eta", "tolerance", "max_iterations"}; }
    static GradhDensity parse(const Reader& r, Spec&) {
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
};

template <>
struct PassSchema<GasForce> {
    static Keys keys(const toml::table&) {
        return {"type",        "alpha", "beta", "viscosity_switch", "conductivity", "conductivity_signal",
                "formulation", "gamma"};
    }
    static GasForce parse(const Reader& r, Spec& s) {
        constexpr std::string_view signals[] = {"pressure", "velocity"};
        constexpr std::string_view formulations[] = {"density_energy", "pressure_energy"};
        GasForce p;
        p.alpha = r.number("alpha", p.alpha);
        nonNegative(r, "alpha", p.alpha);
        p.beta = r.number("beta", p.beta);
        nonNegative(r, "beta", p.beta);
        p.alphaFromSwitch = r.optBoolean("viscosity_switch").value_or(false);
        p.conductivity = r.number("conductivity", p.conductivity);
        nonNegative(r, "conductivity", p.conductivity);
        p.signal = r.choice("conductivity_signal", signals, "pressure") == 0 ? ConductivitySignal::Pressure
                                                                             : ConductivitySignal::Velocity;
        p.formulation = r.choice("formulation", formulations, "density_energy") == 0 ? GasFormulation::DensityEnergy
                                                                                     : GasFormulation::PressureEnergy;
        p.gamma = r.number("gamma", s.idealGamma.value_or(1.4));
        r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
        return p;
    }
};

template <>
struct PassSchema<ViscositySwitch> {
    static Keys keys(const toml::table&) { return {"type", "alpha_min", "alpha_max", "decay", "balsara", "form"}; }
    static ViscositySwitch parse(const Reader& r, Spec&) {
        ViscositySwitch p;
        p.alphaMin = r.number("alpha_min", p.alphaMin);
        nonNegative(r, "alpha_min", p.alphaMin);
        p.alphaMax = r.number("alpha_max", p.alphaMax);
        r.check("alpha_max", p.alphaMax > p.alphaMin, "must be > alpha_min");
        p.decay = r.number("decay", p.decay);
        positive(r, "decay", p.decay);
        p.balsara = r.optBoolean("balsara").value_or(p.balsara);
        constexpr std::string_view forms[] = {"morris_monaghan", "cullen_dehnen"};
        p.form =
            r.choice("form", forms, "morris_monaghan") == 0 ? SwitchForm::MorrisMonaghan : SwitchForm::CullenDehnen;
        return p;
    }
};

template <>
struct PassSchema<WallPressure> { // gravity and the equation of state are filled in by completePasses
    static Keys keys(const toml::table&) { return {"type", "slip"}; }
    static WallPressure parse(const Reader& r, Spec&) {
        constexpr std::string_view slips[] = {"no_slip", "free_slip"};
        WallPressure p;
        p.slip = r.choice("slip", slips, "no_slip") == 0 ? WallSlip::NoSlip : WallSlip::FreeSlip;
        return p;
    }
};

template <>
struct PassSchema<DensityDiffusion> { // c0, rho0, gamma and gravity are filled in by completePasses
    static Keys keys(const toml::table&) { return {"type", "delta", "form"}; }
    static DensityDiffusion parse(const Reader& r, Spec&) {
        constexpr std::string_view forms[] = {"fourtakas", "molteni"};
        DensityDiffusion p;
        p.form = r.choice("form", forms, "fourtakas") == 0 ? DiffusionForm::Fourtakas : DiffusionForm::Molteni;
        p.delta = r.number("delta", p.delta);
        nonNegative(r, "delta", p.delta);
        return p;
    }
};

template <>
struct PassSchema<RepulsiveWall> { // the points (and the default range) come from the boundary = "repulsive" blocks
    static Keys keys(const toml::table&) { return {"type", "strength", "range", "exponents"}; }
    static RepulsiveWall parse(const Reader& r, Spec&) {
        RepulsiveWall p;
        p.strength = r.requiredNumber("strength", "D, a squared speed: Liu & Liu take 5 g H for a dam break");
        positive(r, "strength", p.strength);
        p.range = r.number("range", 0.0);
        if (r.has("range")) positive(r, "range", p.range);
        if (const auto e = r.optNumbers("exponents", 2, "n1 and n2")) {
            r.check("exponents",
                    (*e)[0] == std::floor((*e)[0]) && (*e)[1] == std::floor((*e)[1]) && (*e)[1] > 0 &&
                        (*e)[0] > (*e)[1] && (*e)[0] <= 64,
                    "must be two whole numbers n1 > n2 > 0 (Monaghan: [12, 4])");
            p.n1 = static_cast<int>((*e)[0]);
            p.n2 = static_cast<int>((*e)[1]);
        }
        return p;
    }
};

template <>
struct PassSchema<SmoothedPressure> {
    static Keys keys(const toml::table&) { return {"type", "gamma"}; }
    static SmoothedPressure parse(const Reader& r, Spec& s) {
        SmoothedPressure p;
        p.gamma = r.number("gamma", 1.4);
        r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
        if (!s.idealGamma) s.idealGamma = p.gamma;
        return p;
    }
};

template <>
struct PassSchema<TransportVelocity> { // background_pressure = "auto" is filled in by completePasses
    static Keys keys(const toml::table&) { return {"type", "background_pressure"}; }
    static TransportVelocity parse(const Reader& r, Spec&) {
        TransportVelocity p;
        if (const toml::node* pb = r.find("background_pressure"); !pb || pb->as_string()) {
            if (pb)
                r.check("background_pressure", pb->as_string()->get() == "auto",
                        "must be a number > 0 or \"auto\" (rho0 c0^2 of the Tait equation of state)");
            p.backgroundPressure = std::numeric_limits<double>::quiet_NaN();
        } else {
            p.backgroundPressure = r.number("background_pressure", 0.0);
            positive(r, "background_pressure", p.backgroundPressure);
        }
        return p;
    }
};

template <>
struct PassSchema<Edac> {
    static Keys keys(const toml::table&) { return {"type", "c0", "alpha"}; }
    static Edac parse(const Reader& r, Spec&) {
        Edac p;
        p.c0 = r.requiredNumber("c0", "the artificial sound speed, 10 x the largest flow speed");
        positive(r, "c0", p.c0);
        p.alpha = r.number("alpha", p.alpha);
        nonNegative(r, "alpha", p.alpha);
        return p;
    }
};

template <>
struct PassSchema<GodunovForce> {
    static Keys keys(const toml::table&) { return {"type", "gamma", "order"}; }
    static GodunovForce parse(const Reader& r, Spec& s) {
        GodunovForce p;
        p.gamma = r.number("gamma", s.idealGamma.value_or(1.4));
        r.check("gamma", p.gamma > 1 && std::isfinite(p.gamma), "the ideal gas needs gamma > 1 (and finite)");
        const double order = r.number("order", 2);
        r.check("order", order == 1 || order == 2, "must be 1 (the particles' states) or 2 (limited mid-point states)");
        p.order = static_cast<int>(order);
        return p;
    }
};

template <>
struct PassSchema<EulerianAdvection> {
    static Keys keys(const toml::table&) { return {"type", "corrected_gradient"}; }
    static EulerianAdvection parse(const Reader& r, Spec&) {
        EulerianAdvection p;
        p.correctedGradient = r.optBoolean("corrected_gradient").value_or(false);
        return p;
    }
};

} // namespace

std::vector<std::string_view> passKeys(const toml::table& t) {
    Keys keys{"type"}; // an unknown or missing type: parsePass reports it
    visitPassType(stringAt(t, "type", ""), [&]<class P>(std::type_identity<P>) { keys = PassSchema<P>::keys(t); });
    return keys;
}

namespace {

Pass parsePass(const toml::table& t, const std::string& path, Spec& s) {
    const toml::node* typeNode = t.get("type");
    const std::vector<std::string_view> types(kPassNames.begin(), kPassNames.end());
    if (!typeNode)
        throw InvalidArgument(lineOf(&t) + "missing required key '" + path + ".type' (one of " + joinNames(types) +
                              ")");
    if (!typeNode->as_string())
        throw InvalidArgument(lineOf(typeNode) + path + ".type = " + formatNode(*typeNode) +
                              ": expected a string, one of " + joinNames(types));
    const std::string type = typeNode->as_string()->get();
    if (std::ranges::find(types, type) == types.end())
        throw InvalidArgument(lineOf(typeNode) + path + ".type = \"" + type + "\": must be one of " + joinNames(types) +
                              suggestion(type, types));
    if (type == EquationOfState::name) { // the eos decides the allowed keys: check it before them
        const std::string_view eos = stringAt(t, "eos", "ideal_gas");
        const toml::node* eosNode = t.get("eos");
        if (eosNode && !eosNode->as_string())
            throw InvalidArgument(lineOf(eosNode) + path + ".eos = " + formatNode(*eosNode) +
                                  ": expected a string, one of ideal_gas, "
                                  "tait, isothermal");
        const std::vector<std::string_view> eosTypes(std::begin(kEosTypes), std::end(kEosTypes));
        if (std::ranges::find(eosTypes, eos) == eosTypes.end())
            throw InvalidArgument(lineOf(eosNode) + path + ".eos = \"" + std::string(eos) + "\": must be one of " +
                                  joinNames(eosTypes) + suggestion(eos, eosTypes));
    }
    const Reader r(t, path, Kind::Pass);
    std::optional<Pass> pass;
    visitPassType(type, [&]<class P>(std::type_identity<P>) { pass = PassSchema<P>::parse(r, s); });
    if (!pass) // unreachable while the names above come from Pass: no default pass
        throw InvalidState(lineOf(typeNode) + path + ".type = \"" + type + "\": no pass of that name (one of " +
                           joinNames(types) + ")");
    return std::move(*pass);
}

} // namespace

void parsePasses(const toml::table& root, Spec& s) {
    const toml::array& a = tableArray(root, "passes", "the physics, run in order each evaluation");
    for (std::size_t k = 0; k < a.size(); ++k)
        s.passes.push_back(parsePass(*a[k].as_table(), joinIndex("passes", k), s));
    // The momentum of a solid includes the deviatoric stress that an elastic_stress pass advances.
    const bool elastic =
        std::ranges::any_of(s.passes, [](const Pass& p) { return std::holds_alternative<ElasticStress>(p); });
    for (auto& p : s.passes)
        if (auto* m = std::get_if<StressMomentum>(&p)) m->deviatoric = elastic;
}

} // namespace sph::scene_detail
