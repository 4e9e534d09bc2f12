/// @file
/// @brief The schema of every scene table (its allowed keys, its sub-tables) and the refusal of unknown keys.
#include "scenes/scene_reader.hpp"

#include <algorithm>
#include <type_traits>

#include "core/error.hpp"
#include "physics/pass.hpp"

namespace sph::scene_detail {

std::string_view stringAt(const toml::table& t, std::string_view key, std::string_view fallback) {
    if (const toml::node* n = t.get(key))
        if (const auto* s = n->as_string()) return s->get();
    return fallback;
}

std::vector<std::string_view> allowedKeys(Kind kind, const toml::table& t) {
    switch (kind) {
    case Kind::Root:
        return {"scene",  "kernel", "search",    "domain", "integrator",   "time_step",  "relaxation",
                "health", "output", "particles", "passes", "verification", "distributed"};
    case Kind::Scene:
        return {"name", "description", "dimension", "end_time", "max_steps"};
    case Kind::Kernel:
        return {"type", "h_symmetrisation"};
    case Kind::Search:
        return {"type", "verlet_skin", "reorder_every"};
    case Kind::Domain:
        return {"lo", "hi", "periodic"};
    case Kind::Integrator:
        return {"type", "rtol", "atol"};
    case Kind::TimeStep:
        return {"mode", "dt", "cfl", "force", "viscous", "dt_min", "dt_max"};
    case Kind::Output:
        return {"every", "interval", "fields", "file", "checkpoint_every", "atomic"};
    case Kind::Distributed:
        return {"rebalance_imbalance", "halo_margin"};
    case Kind::Particles: {
        std::vector<std::string_view> keys{"generator", "lo", "hi"};
        const std::string_view generator = stringAt(t, "generator", "lattice");
        if (generator == "random")
            keys.insert(keys.end(), {"count", "seed", "relax"});
        else if (generator == "container")
            keys.insert(keys.end(), {"spacing", "layers", "walls", "face_velocity", "slip"});
        else
            keys.insert(keys.end(),
                        {"boxes", "annulus", "spacing", "offset", "jitter", "seed", "hydrostatic", "relax"});
        keys.insert(keys.end(), {"density", "mass", "velocity", "velocity_perturbation", "velocity_field",
                                 "internal_energy", "pressure", "energy_deposit", "smoothing_length",
                                 "smoothing_length_factor", "boundary", "stress_points"});
        return keys;
    }
    case Kind::VelocityPerturbation:
        return {"amplitude", "mode"};
    case Kind::VelocityField:
        return {"type", "amplitude", "wavenumber", "pressure"};
    case Kind::EnergyDeposit:
        return {"energy", "radius", "centre"};
    case Kind::Pass:
        return passKeys(t);
    case Kind::ArtificialViscosity:
        return {"alpha", "beta", "eta"};
    case Kind::ArtificialHeat:
        return {"g1", "g2"};
    case Kind::ArtificialStress:
        return {"epsilon", "exponent", "spacing"};
    case Kind::ResidualStabilisation:
        return {"coefficient", "modulus"};
    case Kind::Verification:
        return {"riemann"};
    case Kind::Riemann:
        return {"left", "right", "x0", "gamma"};
    case Kind::RiemannState:
        return {"density", "velocity", "pressure"};
    case Kind::Relaxation:
        return {"steps", "coefficient", "tolerance"};
    case Kind::Health:
        return {"energy_jump", "dt_collapse", "fail_on_wall_crossing", "neighbour_explosion", "neighbour_collapse"};
    case Kind::Box:
        return {"lo", "hi"};
    case Kind::FaceVelocity:
        return {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
    case Kind::Annulus:
        return {"centre", "inner", "outer"};
    case Kind::None:
        return {};
    }
    return {};
}

// The kind of the table under `key` of a `parent` table (nullopt: the key holds a value). `array` is set when the
// key holds an array of tables.
std::optional<Kind> childKind(Kind parent, std::string_view key, bool* array) {
    if (array) *array = false;
    switch (parent) {
    case Kind::Root:
        if (key == "scene") return Kind::Scene;
        if (key == "kernel") return Kind::Kernel;
        if (key == "search") return Kind::Search;
        if (key == "domain") return Kind::Domain;
        if (key == "integrator") return Kind::Integrator;
        if (key == "time_step") return Kind::TimeStep;
        if (key == "output") return Kind::Output;
        if (key == "distributed") return Kind::Distributed;
        if (key == "verification") return Kind::Verification;
        if (key == "health") return Kind::Health;
        if (key == "relaxation") return Kind::Relaxation;
        if (key == "particles" || key == "passes") {
            if (array) *array = true;
            return key == "particles" ? Kind::Particles : Kind::Pass;
        }
        return std::nullopt;
    case Kind::Particles:
        if (key == "velocity_perturbation") return Kind::VelocityPerturbation;
        if (key == "velocity_field") return Kind::VelocityField;
        if (key == "energy_deposit") return Kind::EnergyDeposit;
        if (key == "face_velocity") return Kind::FaceVelocity;
        if (key == "annulus") return Kind::Annulus;
        if (key == "boxes") {
            if (array) *array = true;
            return Kind::Box;
        }
        return std::nullopt;
    case Kind::Pass:
        if (key == "artificial_viscosity") return Kind::ArtificialViscosity;
        if (key == "artificial_heat") return Kind::ArtificialHeat;
        if (key == "artificial_stress") return Kind::ArtificialStress;
        if (key == "residual_stabilisation") return Kind::ResidualStabilisation;
        return std::nullopt;
    case Kind::Verification:
        if (key == "riemann") return Kind::Riemann;
        return std::nullopt;
    case Kind::Riemann:
        if (key == "left" || key == "right") return Kind::RiemannState;
        return std::nullopt;
    default:
        return std::nullopt;
    }
}

[[noreturn]] void unknownKey(std::string_view key, const std::string& tablePath,
                             const std::vector<std::string_view>& allowed, const toml::table& t, Kind kind) {
    std::string msg = lineOf(t.get(key)) + "unknown key '" + std::string(key) + "' " + where(tablePath);
    if (kind == Kind::Pass || (kind == Kind::Particles && t.get("generator"))) {
        const char* discriminator = kind == Kind::Pass ? "type" : "generator";
        if (const toml::node* d = t.get(discriminator))
            msg += " (" + std::string(discriminator) + " = " + formatNode(*d);
        if (kind == Kind::Pass) // a key that chooses the others (equation_of_state's eos), as the pass shows it
            visitPassType(stringAt(t, "type", ""), [&]<class P>(std::type_identity<P>) {
                if constexpr (requires { P::sceneChoice(PassTable(t, tablePath)); })
                    msg += ", " + P::sceneChoice(PassTable(t, tablePath));
            });
        if (t.get(discriminator)) msg += ")";
    }
    const std::string hint = suggestion(key, allowed);
    msg +=
        hint.empty() ? "; allowed keys: " + joinNames(allowed) : hint + " (allowed keys: " + joinNames(allowed) + ")";
    throw InvalidArgument(msg);
}

// Arrays of tables: particles, passes.
const toml::array& tableArray(const toml::table& root, std::string_view key, const char* what) {
    const toml::node* n = root.get(key);
    if (!n) throw InvalidArgument("missing required [[" + std::string(key) + "]] block (" + what + ")");
    const toml::array* a = n->as_array();
    if (a && a->empty())
        throw InvalidArgument(std::string(key) + ": at least one [[" + std::string(key) + "]] block needed");
    if (!a || !a->is_array_of_tables())
        throw InvalidArgument(std::string(key) + " = " + formatNode(*n) + ": expected an array of tables ([[" +
                              std::string(key) + "]] blocks), got " + typeName(*n));
    return *a;
}

} // namespace sph::scene_detail
