/// @file
/// @brief Scene parsing, validation and particle generation; the format is documented in scenes/README.md.
#include "scenes/scene.hpp"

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
#include "engine/particle_relaxation.hpp"
#include "kernels/cubic_spline.hpp"

namespace sph {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- messages ------------------------------------------------------------------------------------------------------

std::string formatNumber(double v) {
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    if (std::isnan(v)) return "nan";
    std::array<char, 32> buf{};
    const auto r = std::to_chars(buf.data(), buf.data() + buf.size(), v);
    return std::string(buf.data(), r.ptr);
}

std::string quoteString(std::string_view text) {
    std::string out = "\"";
    for (const char c : text) {
        switch (c) {
        case '"':
            out += "\\\"";
            break;
        case '\\':
            out += "\\\\";
            break;
        case '\n':
            out += "\\n";
            break;
        case '\t':
            out += "\\t";
            break;
        case '\r':
            out += "\\r";
            break;
        default:
            if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
                char buf[8];
                std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
                out += buf;
            } else {
                out += c;
            }
        }
    }
    return out + "\"";
}

std::string formatKey(std::string_view key) {
    const bool bare = !key.empty() && std::ranges::all_of(key, [](char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    });
    return bare ? std::string(key) : quoteString(key);
}

// The value as TOML text on one line (tables inline; floats in their shortest round-trip form).
std::string formatNode(const toml::node& node) {
    if (const auto* t = node.as_table()) {
        std::string out = "{";
        bool first = true;
        for (auto&& [k, v] : *t) {
            out += (first ? " " : ", ") + formatKey(k.str()) + " = " + formatNode(v);
            first = false;
        }
        return out + (first ? "}" : " }");
    }
    if (const auto* a = node.as_array()) {
        std::string out = "[";
        for (std::size_t i = 0; i < a->size(); ++i)
            out += (i ? ", " : " ") + formatNode((*a)[i]);
        return out + (a->empty() ? "]" : " ]");
    }
    if (const auto* s = node.as_string()) return quoteString(s->get());
    if (const auto* i = node.as_integer()) return std::to_string(i->get());
    if (const auto* b = node.as_boolean()) return b->get() ? "true" : "false";
    if (const auto* f = node.as_floating_point()) {
        std::string text = formatNumber(f->get());
        if (std::isfinite(f->get()) && text.find_first_of(".eE") == std::string::npos) text += ".0";
        return text;
    }
    std::ostringstream os; // dates and times
    node.visit([&](const auto& n) { os << n; });
    return os.str();
}

std::string typeName(const toml::node& node) {
    switch (node.type()) {
    case toml::node_type::table:
        return "a table";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a float";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::date:
        return "a date";
    case toml::node_type::time:
        return "a time";
    case toml::node_type::date_time:
        return "a date-time";
    default:
        return "nothing";
    }
}

std::string joinKey(const std::string& parent, std::string_view key) {
    return parent.empty() ? std::string(key) : parent + "." + std::string(key);
}

std::string joinIndex(const std::string& parent, std::size_t i) {
    return parent + "[" + std::to_string(i) + "]";
}

std::string joinNames(const std::vector<std::string_view>& names) {
    std::string s;
    for (auto n : names)
        s += (s.empty() ? "" : ", ") + std::string(n);
    return s;
}

// Optimal-string-alignment distance (Levenshtein with adjacent transpositions).
std::size_t editDistance(std::string_view a, std::string_view b) {
    const std::size_t n = a.size(), m = b.size();
    std::vector<std::vector<std::size_t>> d(n + 1, std::vector<std::size_t>(m + 1));
    for (std::size_t i = 0; i <= n; ++i)
        d[i][0] = i;
    for (std::size_t j = 0; j <= m; ++j)
        d[0][j] = j;
    for (std::size_t i = 1; i <= n; ++i)
        for (std::size_t j = 1; j <= m; ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1])
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
        }
    return d[n][m];
}

// "; did you mean 'x'?" for the closest allowed name (a small edit or a prefix), else "".
std::string suggestion(std::string_view given, const std::vector<std::string_view>& allowed) {
    std::string_view best;
    std::size_t bestDistance = std::numeric_limits<std::size_t>::max();
    for (auto a : allowed) {
        const std::size_t d = editDistance(given, a);
        if (d < bestDistance) bestDistance = d, best = a;
    }
    if (!best.empty() && bestDistance <= std::max<std::size_t>(2, given.size() / 3)) {
        return "; did you mean '" + std::string(best) + "'?";
    }
    for (auto a : allowed)
        if (given.size() >= 3 && (a.starts_with(given) || given.starts_with(a)))
            return "; did you mean '" + std::string(a) + "'?";
    return "";
}

// Where a table sits, for messages: "at the top level", "in [scene]", "in passes[2]".
// "line N: " for a node read from the file (loadScene turns it into "file:N: "); "" for one set by --set.
std::string lineOf(const toml::node* n) {
    const bool fromFile = n && n->source().path && n->source().begin.line > 0; // --set values have no path
    return fromFile ? "line " + std::to_string(n->source().begin.line) + ": " : "";
}

// "file:LINE: " of a node read from a scene file, for the messages of buildSetup (after loadScene); "" for --set.
std::string fileLineOf(const toml::node* n) {
    if (!n || !n->source().path || n->source().begin.line == 0) return "";
    return *n->source().path + ":" + std::to_string(n->source().begin.line) + ": ";
}

std::string where(const std::string& path) {
    if (path.empty()) return "at the top level";
    if (path.find_first_of(".[") == std::string::npos) return "in [" + path + "]";
    return "in " + path;
}

// ---- schema: the allowed keys of every table -----------------------------------------------------------------------

enum class Kind {
    None, // no schema (inside an array of values)
    Root,
    Scene,
    Kernel,
    Search,
    Domain,
    Integrator,
    TimeStep,
    Output,
    Particles,
    VelocityPerturbation,
    VelocityField,
    EnergyDeposit,
    Pass,
    ArtificialViscosity,
    ArtificialHeat,
    ArtificialStress,
    Verification,
    Riemann,
    RiemannState,
    Health,
    Relaxation,
    Box,
    FaceVelocity
};

constexpr std::string_view kEosTypes[] = {"ideal_gas", "tait", "isothermal"};
constexpr std::string_view kGenerators[] = {"lattice", "random", "container"};
// boundary = true is "dynamic"; in BoundaryKind's order.
constexpr std::string_view kBoundaryKinds[] = {"none", "dynamic", "dummy", "repulsive", "mirror"};
// In HSymmetrisation's order ("none": the unsymmetrised gather form, for demonstrating its momentum error).
constexpr std::string_view kHsymNames[] = {"arithmetic_mean", "harmonic_mean", "min", "max", "averaged_kernel", "none"};

std::string_view stringAt(const toml::table& t, std::string_view key, std::string_view fallback) {
    if (const toml::node* n = t.get(key))
        if (const auto* s = n->as_string()) return s->get();
    return fallback;
}

// The keys of a [[passes]] block of the type it names (PassSchema, with the parser below).
std::vector<std::string_view> passKeys(const toml::table& t);

std::vector<std::string_view> allowedKeys(Kind kind, const toml::table& t) {
    switch (kind) {
    case Kind::Root:
        return {"scene",      "kernel", "search", "domain",    "integrator", "time_step",
                "relaxation", "health", "output", "particles", "passes",     "verification"};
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
    case Kind::Particles: {
        std::vector<std::string_view> keys{"generator", "lo", "hi"};
        const std::string_view generator = stringAt(t, "generator", "lattice");
        if (generator == "random")
            keys.insert(keys.end(), {"count", "seed", "relax"});
        else if (generator == "container")
            keys.insert(keys.end(), {"spacing", "layers", "walls", "face_velocity", "slip"});
        else
            keys.insert(keys.end(), {"boxes", "spacing", "offset", "jitter", "seed", "hydrostatic", "relax"});
        keys.insert(keys.end(),
                    {"density", "mass", "velocity", "velocity_perturbation", "velocity_field", "internal_energy",
                     "pressure", "energy_deposit", "smoothing_length", "smoothing_length_factor", "boundary"});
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
    case Kind::None:
        return {};
    }
    return {};
}

// The kind of the table under `key` of a `parent` table (nullopt: the key holds a value). `array` is set when the
// key holds an array of tables.
std::optional<Kind> childKind(Kind parent, std::string_view key, bool* array = nullptr) {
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
        if (key == "boxes") {
            if (array) *array = true;
            return Kind::Box;
        }
        return std::nullopt;
    case Kind::Pass:
        if (key == "artificial_viscosity") return Kind::ArtificialViscosity;
        if (key == "artificial_heat") return Kind::ArtificialHeat;
        if (key == "artificial_stress") return Kind::ArtificialStress;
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
        if (kind == Kind::Pass && stringAt(t, "type", "") == EquationOfState::name)
            msg += ", eos = \"" + std::string(stringAt(t, "eos", "ideal_gas")) + "\"";
        if (t.get(discriminator)) msg += ")";
    }
    const std::string hint = suggestion(key, allowed);
    msg +=
        hint.empty() ? "; allowed keys: " + joinNames(allowed) : hint + " (allowed keys: " + joinNames(allowed) + ")";
    throw InvalidArgument(msg);
}

// ---- typed access to one table, with key-path messages -----------------------------------------------------------

class Reader {
public:
    Reader(const toml::table& t, std::string path, Kind kind) : t_(t), path_(std::move(path)) {
        const auto allowed = allowedKeys(kind, t);
        for (auto&& [k, v] : t) {
            if (std::ranges::find(allowed, k.str()) == allowed.end()) unknownKey(k.str(), path_, allowed, t, kind);
        }
    }

    const std::string& path() const { return path_; }
    std::string key(std::string_view k) const { return joinKey(path_, k); }
    const toml::node* find(std::string_view k) const { return t_.get(k); }
    bool has(std::string_view k) const { return t_.get(k) != nullptr; }
    const toml::table& table() const { return t_; }

    /// "<path> = <value>: <what>"
    [[noreturn]] void fail(std::string_view k, const std::string& what) const {
        const toml::node* n = find(k);
        throw InvalidArgument(lineOf(n ? n : &t_) + key(k) + (n ? " = " + formatNode(*n) : std::string()) + ": " +
                              what);
    }
    void check(std::string_view k, bool ok, const std::string& what) const {
        if (!ok) fail(k, what);
    }
    [[noreturn]] void missing(std::string_view k, const std::string& what) const {
        throw InvalidArgument(lineOf(&t_) + "missing required key '" + key(k) + "' (" + what + ")");
    }

    static std::optional<double> asNumber(const toml::node& n) {
        if (const auto* i = n.as_integer()) return static_cast<double>(i->get());
        if (const auto* f = n.as_floating_point()) return f->get();
        return std::nullopt;
    }

    std::optional<double> optNumber(std::string_view k) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        const auto v = asNumber(*n);
        if (!v) fail(k, "expected a number, got " + typeName(*n));
        return v;
    }
    double number(std::string_view k, double fallback) const { return optNumber(k).value_or(fallback); }
    double requiredNumber(std::string_view k, const std::string& what) const {
        const auto v = optNumber(k);
        if (!v) missing(k, what);
        return *v;
    }

    std::optional<std::int64_t> optInteger(std::string_view k) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        if (const auto* i = n->as_integer()) return i->get();
        if (const auto* f = n->as_floating_point()) {
            const double v = f->get();
            if (std::isfinite(v) && v == std::floor(v) && std::abs(v) < 9.0e18) return static_cast<std::int64_t>(v);
            fail(k, "expected an integer");
        }
        fail(k, "expected an integer, got " + typeName(*n));
    }
    std::int64_t integer(std::string_view k, std::int64_t fallback) const { return optInteger(k).value_or(fallback); }

    std::optional<bool> optBoolean(std::string_view k) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        if (const auto* b = n->as_boolean()) return b->get();
        fail(k, "expected true or false, got " + typeName(*n));
    }

    std::optional<std::string> optString(std::string_view k) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        if (const auto* s = n->as_string()) return s->get();
        fail(k, "expected a string, got " + typeName(*n));
    }
    std::string string(std::string_view k, std::string_view fallback) const {
        return optString(k).value_or(std::string(fallback));
    }

    /// A string that must be one of `names`; returns its index.
    template <std::size_t N>
    std::size_t choice(std::string_view k, const std::string_view (&names)[N], std::string_view fallback) const {
        const std::string v = string(k, fallback);
        for (std::size_t i = 0; i < N; ++i)
            if (names[i] == v) return i;
        const std::vector<std::string_view> allowed(std::begin(names), std::end(names));
        fail(k, "must be one of " + joinNames(allowed) + suggestion(v, allowed));
    }

    /// An array of exactly `len` numbers (len = the scene's dimension, usually).
    std::optional<std::vector<double>> optNumbers(std::string_view k, std::size_t len, const char* lenWhat) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        const std::string expect =
            "expected an array of " + std::to_string(len) + " number" + (len == 1 ? "" : "s") + " (" + lenWhat + ")";
        const toml::array* a = n->as_array();
        if (!a) fail(k, expect + ", got " + typeName(*n));
        if (a->size() != len) fail(k, expect + ", got " + std::to_string(a->size()) + " element(s)");
        std::vector<double> out;
        for (const toml::node& e : *a) {
            const auto v = asNumber(e);
            if (!v) fail(k, expect + ", got an element that is " + typeName(e));
            out.push_back(*v);
        }
        return out;
    }

    std::optional<std::vector<std::string>> optStrings(std::string_view k) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        const toml::array* a = n->as_array();
        if (!a) fail(k, "expected an array of strings, got " + typeName(*n));
        std::vector<std::string> out;
        for (const toml::node& e : *a) {
            const auto* s = e.as_string();
            if (!s) fail(k, "expected an array of strings, got an element that is " + typeName(e));
            out.push_back(s->get());
        }
        return out;
    }

    /// A sub-table (nullopt when absent).
    std::optional<Reader> sub(std::string_view k, Kind kind) const {
        const toml::node* n = find(k);
        if (!n) return std::nullopt;
        const toml::table* t = n->as_table();
        if (!t) fail(k, "expected a table, got " + typeName(*n));
        return Reader(*t, key(k), kind);
    }

private:
    const toml::table& t_;
    std::string path_;
};

// Range helpers: check the value read from key k.
void positive(const Reader& r, std::string_view k, double v) {
    r.check(k, v > 0 && std::isfinite(v), "must be > 0 and finite");
}
void nonNegative(const Reader& r, std::string_view k, double v) {
    r.check(k, v >= 0 && std::isfinite(v), "must be >= 0 and finite");
}

// ---- the parsed scene, dimension-independent ---------------------------------------------------------------------

struct Perturbation {
    double amplitude = 0;
    std::vector<double> mode;
};

// velocity_field = { type = "taylor_green", ... }: the 2-D Taylor-Green vortex of the block's square.
struct VelocityField {
    double amplitude = 0;  // U
    double wavenumber = 1; // n: n x n vortex pairs across the block
    // Also set the vortex's pressure through the density: rho = density + p / c0^2 (c0 of the first
    // equation_of_state pass, tait or isothermal), 0 = none.
    double pressureC0 = 0;
};

// energy_deposit = { energy, radius, centre }: E spread over the block's particles with a cubic-spline weight of
// support `radius` about `centre`.
struct EnergyDeposit {
    double energy = 0;
    double radius = 0;
    std::vector<double> centre;
};

enum class BoundaryKind { None, Dynamic, Dummy, Repulsive, Mirror };

// generator = "container": wall particles around the box [lo, hi] (its inner faces), `layers` deep, on the faces
// listed (walled[2 d] = lo side of axis d, walled[2 d + 1] = hi side).
struct Container {
    std::vector<double> lo, hi;
    std::vector<bool> walled;
    std::int64_t layers = 0;
    // face_velocity = { y_hi = [1, 0] }: the velocity of the wall particles beyond that face (a lid), per face
    // (empty: the block's velocity). A corner beyond several such faces takes their mean.
    std::vector<std::vector<double>> faceVelocity;
};

struct Block {
    std::string path;                 // "particles[k]"
    const toml::node* node = nullptr; // its table (in the Scene's table), for file:line in later messages
    bool random = false;
    bool boundary = false; // fixed boundary particles in the store (SimulationSetup::boundaryCount)
    BoundaryKind wall = BoundaryKind::None;
    WallSlip mirrorSlip = WallSlip::NoSlip; // boundary = "mirror": the ghosts' velocity (physics/mirror_walls.hpp)
    std::optional<Container> container;
    std::vector<std::pair<std::vector<double>, std::vector<double>>> boxes; // lattice: a union of boxes (lo, hi)
    bool hydrostatic = false; // lattice: the density of a fluid at rest under the momentum pass's gravity
    bool relax = false;       // packed by the [relaxation] before the fields are set (engine/particle_relaxation.hpp)
    std::vector<double> lo, hi;
    double spacing = 0;
    double offset = 0.5;
    double jitter = 0;
    std::int64_t count = 0; // random
    std::uint64_t seed = 1;
    double density = 0;
    std::optional<double> mass;
    std::vector<double> velocity;
    std::optional<Perturbation> perturbation;
    std::optional<VelocityField> velocityField;
    std::optional<EnergyDeposit> energyDeposit;
    std::optional<double> internalEnergy; // already converted from pressure when pressure was given
    std::optional<double> h, hFactor;
    std::vector<std::int64_t> cells; // lattice: count per axis (of the bounding box, from lo)
    std::int64_t total = 0;
};

struct Spec {
    Scene header;
    KernelType kernel = KernelType::CubicSpline;
    HSymmetrisation hsym = HSymmetrisation::ArithmeticMean;
    SearchType search = SearchType::SortedCells;
    double verletSkin = 0;
    int reorderEvery = 10;
    bool hasDomain = false;
    std::vector<double> lo, hi;
    std::vector<bool> periodic;
    IntegratorType integrator = IntegratorType::LeapFrog;
    AdaptiveSettings adaptive;
    TimeStepPolicy timestep;
    HealthChecks health;
    RelaxationSettings relaxation;
    std::vector<Pass> passes;
    std::optional<double> idealGamma; // gamma of the first ideal-gas equation_of_state pass
    std::optional<EquationOfState> firstEos;
    std::vector<std::size_t> autoC0;        // equation_of_state passes with c0 = "auto"
    std::array<double, 3> gravity{0, 0, 0}; // body_force of the first momentum pass
    bool failOnWallCrossing = false;
    bool gravitySet = false;
    bool anyEnergy = false; // a block sets internal_energy or pressure
    std::vector<Block> blocks;
};

const char* kDimWhat = "one per axis: the scene's dimension";

void parseSceneTable(const toml::table& root, std::string_view defaultName, Spec& s) {
    const toml::node* n = root.get("scene");
    if (!n) throw InvalidArgument("missing required table [scene] (with at least dimension and end_time)");
    if (!n->as_table()) throw InvalidArgument("scene = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "scene", Kind::Scene);
    Scene& h = s.header;
    h.name = r.string("name", defaultName);
    r.check("name", !h.name.empty(), "must not be empty");
    h.description = r.string("description", "");
    const auto dim = r.optInteger("dimension");
    if (!dim) r.missing("dimension", "1, 2 or 3");
    r.check("dimension", *dim >= 1 && *dim <= 3, "must be 1, 2 or 3");
    h.dimension = static_cast<int>(*dim);
    h.maxSteps = r.integer("max_steps", 0);
    r.check("max_steps", h.maxSteps >= 0, "must be >= 0 (0 = unlimited)");
    if (const auto end = r.optNumber("end_time")) {
        positive(r, "end_time", *end);
        h.endTime = *end;
    } else if (h.maxSteps > 0) {
        h.endTime = kInf;
    } else {
        r.missing("end_time", "the simulated time to reach; or set a positive scene.max_steps");
    }
}

void parseKernel(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("kernel");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("kernel = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "kernel", Kind::Kernel);
    std::vector<std::string_view> names;
    for (KernelType k : allKernelTypes)
        names.push_back(kernelName(k));
    const std::string type = r.string("type", "cubic_spline");
    bool found = false;
    for (KernelType k : allKernelTypes)
        if (kernelName(k) == type) s.kernel = k, found = true;
    if (!found) r.fail("type", "must be one of " + joinNames(names) + suggestion(type, names));
    s.hsym = static_cast<HSymmetrisation>(r.choice("h_symmetrisation", kHsymNames, "arithmetic_mean"));
}

void parseSearch(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("search");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("search = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "search", Kind::Search);
    s.search = static_cast<SearchType>(r.choice("type", kSearchNames, "sorted_cells"));
    s.verletSkin = r.number("verlet_skin", 0.0);
    nonNegative(r, "verlet_skin", s.verletSkin);
    const std::int64_t every = r.integer("reorder_every", 10);
    r.check("reorder_every", every >= 0 && every <= std::numeric_limits<int>::max(), "must be >= 0 (0 = never)");
    s.reorderEvery = static_cast<int>(every);
}

void parseDomain(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("domain");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("domain = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "domain", Kind::Domain);
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    const auto lo = r.optNumbers("lo", dim, kDimWhat);
    const auto hi = r.optNumbers("hi", dim, kDimWhat);
    if (!lo) r.missing("lo", "the lower corner, an array of " + std::to_string(dim) + " number(s)");
    if (!hi) r.missing("hi", "the upper corner, an array of " + std::to_string(dim) + " number(s)");
    s.hasDomain = true;
    s.lo = *lo;
    s.hi = *hi;
    s.periodic.assign(dim, false);
    if (const toml::node* p = r.find("periodic")) {
        if (const auto* b = p->as_boolean()) {
            s.periodic.assign(dim, b->get());
        } else {
            const toml::array* a = p->as_array();
            const std::string expect = "expected true, false or an array of " + std::to_string(dim) + " booleans";
            if (!a || a->size() != dim) r.fail("periodic", expect);
            for (std::size_t d = 0; d < dim; ++d) {
                const auto* b = (*a)[d].as_boolean();
                if (!b) r.fail("periodic", expect);
                s.periodic[d] = b->get();
            }
        }
    }
    for (std::size_t d = 0; d < dim; ++d) {
        r.check("hi", !std::isnan(s.lo[d]) && !std::isnan(s.hi[d]) && s.lo[d] < s.hi[d],
                "must exceed domain.lo on every axis (axis " + std::to_string(d) + ": lo = " + formatNumber(s.lo[d]) +
                    ", hi = " + formatNumber(s.hi[d]) + ")");
        if (s.periodic[d])
            r.check("periodic", std::isfinite(s.lo[d]) && std::isfinite(s.hi[d]),
                    "a periodic axis needs finite domain.lo and domain.hi (axis " + std::to_string(d) + ")");
    }
}

void parseIntegrator(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("integrator");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("integrator = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "integrator", Kind::Integrator);
    s.integrator = static_cast<IntegratorType>(r.choice("type", kIntegratorNames, "leap_frog"));
    s.adaptive.rtol = r.number("rtol", s.adaptive.rtol);
    positive(r, "rtol", s.adaptive.rtol);
    s.adaptive.atol = r.number("atol", s.adaptive.atol);
    positive(r, "atol", s.adaptive.atol);
}

void parseTimeStep(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("time_step");
    TimeStepPolicy& ts = s.timestep;
    if (!n)
        throw InvalidArgument("missing required table [time_step] (mode = \"fixed\" with dt, or mode = \"adaptive\")");
    if (!n->as_table())
        throw InvalidArgument("time_step = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "time_step", Kind::TimeStep);
    constexpr std::string_view modes[] = {"fixed", "adaptive"};
    ts.mode = static_cast<TimeStepMode>(r.choice("mode", modes, "fixed"));
    if (const auto dt = r.optNumber("dt")) {
        positive(r, "dt", *dt);
        ts.dt = *dt;
    } else if (ts.mode == TimeStepMode::Fixed) {
        r.missing("dt", "the fixed time step; or set time_step.mode = \"adaptive\"");
    }
    ts.cfl = r.number("cfl", ts.cfl);
    positive(r, "cfl", ts.cfl);
    // Courant-Friedrichs-Lewy: an explicit step must not carry a signal beyond one smoothing length (C < 1).
    r.check("cfl", ts.cfl < 1, "must be < 1 (the CFL condition of an explicit step; 0.1-0.4 is usual)");
    ts.force = r.number("force", ts.force);
    positive(r, "force", ts.force);
    ts.viscous = r.number("viscous", ts.viscous);
    positive(r, "viscous", ts.viscous);
    ts.dtMin = r.number("dt_min", 0.0);
    nonNegative(r, "dt_min", ts.dtMin);
    ts.dtMax = r.number("dt_max", kInf);
    r.check("dt_max", ts.dtMax > ts.dtMin, "must exceed time_step.dt_min = " + formatNumber(ts.dtMin));
}

void parseRelaxation(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("relaxation");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("relaxation = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "relaxation", Kind::Relaxation);
    RelaxationSettings& x = s.relaxation;
    const std::int64_t steps = r.integer("steps", x.steps);
    r.check("steps", steps >= 1 && steps <= 1000000, "must be in [1, 1000000] (the most iterations)");
    x.steps = static_cast<int>(steps);
    x.coefficient = r.number("coefficient", x.coefficient);
    r.check("coefficient", x.coefficient > 0 && x.coefficient <= 0.5,
            "must be in (0, 0.5]: the shift per iteration, in units of h^2 grad C");
    x.tolerance = r.number("tolerance", x.tolerance);
    nonNegative(r, "tolerance", x.tolerance);
}

void parseHealth(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("health");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("health = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "health", Kind::Health);
    HealthChecks& h = s.health;
    h.energyJump = r.number("energy_jump", h.energyJump);
    nonNegative(r, "energy_jump", h.energyJump);
    h.dtCollapse = r.number("dt_collapse", h.dtCollapse);
    r.check("dt_collapse", h.dtCollapse >= 0 && h.dtCollapse < 1, "must be in [0, 1) (0 = off)");
    h.neighbourExplosion = r.number("neighbour_explosion", h.neighbourExplosion);
    r.check("neighbour_explosion", h.neighbourExplosion == 0 || h.neighbourExplosion > 1, "must be > 1 (0 = off)");
    h.neighbourCollapse = r.number("neighbour_collapse", h.neighbourCollapse);
    r.check("neighbour_collapse", h.neighbourCollapse >= 0 && h.neighbourCollapse < 1, "must be in [0, 1) (0 = off)");
    s.failOnWallCrossing = r.optBoolean("fail_on_wall_crossing").value_or(false);
}

void parseOutput(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("output");
    if (!n) return;
    if (!n->as_table()) throw InvalidArgument("output = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    Reader r(*n->as_table(), "output", Kind::Output);
    OutputSettings& o = s.header.output;
    o.every = r.integer("every", 0);
    r.check("every", o.every >= 0, "must be >= 0 (0 = use output.interval)");
    o.interval = r.number("interval", 0.0);
    nonNegative(r, "interval", o.interval);
    if (o.every > 0 && o.interval > 0)
        r.fail("interval", "set only one of output.every (steps, here " + std::to_string(o.every) +
                               ") and output.interval (simulated time)");
    o.fields = r.optStrings("fields").value_or(std::vector<std::string>{});
    for (const auto& f : o.fields)
        r.check("fields", !f.empty(), "field names must not be empty");
    o.file = r.string("file", "run.h5");
    const std::filesystem::path file(o.file);
    r.check("file", !o.file.empty() && file.is_relative() && file.has_filename(),
            "must be a relative file name (it is placed inside the --out directory)");
    r.check("file", file.extension() != ".xmf", "must not end in .xmf (the XDMF sidecar gets that name)");
    r.check("file", file.extension() != ".snapshots",
            "must not end in .snapshots (the directory of the snapshot files gets that name)");
    r.check("file", file != "checkpoint.h5", "must not be checkpoint.h5 (the checkpoint's name)");
    o.checkpointEvery = r.integer("checkpoint_every", 0);
    r.check("checkpoint_every", o.checkpointEvery >= 0, "must be >= 0 (steps between checkpoints; 0 = none)");
    o.atomic = r.optBoolean("atomic").value_or(true);
}

// ---- passes ------------------------------------------------------------------------------------------------------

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

std::vector<std::string_view> passKeys(const toml::table& t) {
    Keys keys{"type"}; // an unknown or missing type: parsePass reports it
    visitPassType(stringAt(t, "type", ""), [&]<class P>(std::type_identity<P>) { keys = PassSchema<P>::keys(t); });
    return keys;
}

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

// ---- particle blocks ---------------------------------------------------------------------------------------------

// Whether the lattice point x belongs to the block: outside the container's inside (a wall), or inside one of the
// boxes (half-open [lo, hi), so boxes sharing a face share no point).
bool keepPoint(const Block& b, const double* x, int dim) {
    if (b.container) {
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            if (x[d] < b.container->lo[d] || x[d] > b.container->hi[d]) return true;
        return false;
    }
    if (b.boxes.empty()) return true;
    for (const auto& [lo, hi] : b.boxes) {
        bool inside = true;
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim) && inside; ++d)
            inside = x[d] >= lo[d] && x[d] < hi[d];
        if (inside) return true;
    }
    return false;
}

// Calls f(x) for every lattice point of the block that keepPoint keeps, axis 0 fastest (jitter not applied).
template <class F>
void forLattice(const Block& b, int dim, F&& f) {
    std::array<std::int64_t, 3> k{0, 0, 0};
    std::int64_t cells = 1;
    for (std::int64_t c : b.cells)
        cells *= c;
    double x[3] = {0, 0, 0};
    for (std::int64_t q = 0; q < cells; ++q) {
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            x[d] = b.lo[d] + (static_cast<double>(k[d]) + b.offset) * b.spacing;
        if (keepPoint(b, x, dim)) f(x);
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d) {
            if (++k[d] < b.cells[d]) break;
            k[d] = 0;
        }
    }
}

// A container's `walls`: which faces are walls (walled[2 d] = lo side of axis d, walled[2 d + 1] = hi side).
std::vector<bool> containerWalls(const Reader& r, const Spec& s) {
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    constexpr std::string_view faces[] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
    const std::vector<std::string_view> allowedFaces(std::begin(faces), std::begin(faces) + 2 * dim);
    // By default every face is a wall but the top: the face against gravity (the first momentum pass's
    // body_force, its largest component); without gravity every face.
    std::vector<bool> walled(2 * dim, true);
    std::size_t up = dim;
    for (std::size_t d = 0; d < dim; ++d)
        if (s.gravity[d] != 0 && (up == dim || std::abs(s.gravity[d]) > std::abs(s.gravity[up]))) up = d;
    if (up < dim) walled[2 * up + (s.gravity[up] < 0 ? 1 : 0)] = false;
    if (const auto w = r.optStrings("walls")) {
        walled.assign(2 * dim, false);
        for (const auto& f : *w) {
            const auto it = std::ranges::find(allowedFaces, f);
            if (it == allowedFaces.end())
                r.fail("walls",
                       "'" + f + "' is not a face; allowed: " + joinNames(allowedFaces) + suggestion(f, allowedFaces));
            walled[static_cast<std::size_t>(it - allowedFaces.begin())] = true;
        }
    }
    return walled;
}

// generator = "container" with boundary = "mirror": the walled faces as planes of Liu & Liu's type II ghost particles
// (physics/mirror_walls.hpp). No particle is laid (the ghosts take every value from the fluid): only lo, hi, walls and
// slip are read.
Block parseMirrorContainer(const Reader& r, Block b, const Spec& s) {
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    for (std::string_view key : {"spacing", "layers", "face_velocity", "seed", "density", "mass", "velocity",
                                 "velocity_perturbation", "velocity_field", "internal_energy", "pressure",
                                 "energy_deposit", "smoothing_length", "smoothing_length_factor"})
        r.check(key, !r.has(key),
                "mirror walls lay no particles (their ghosts take every value from the fluid beside the wall); a "
                "mirror container reads only lo, hi, walls and slip: remove it");
    Container c;
    c.lo = b.lo, c.hi = b.hi;
    c.walled = containerWalls(r, s);
    for (std::size_t d = 0; d < dim; ++d)
        if (d < s.periodic.size() && s.periodic[d] && (c.walled[2 * d] || c.walled[2 * d + 1]))
            r.fail("walls", "axis " + std::to_string(d) +
                                " is periodic ([domain] periodic): a mirror wall would close "
                                "it; list only the faces of the other axes (e.g. walls = [\"y_lo\", \"y_hi\"])");
    r.check("walls", std::ranges::find(c.walled, true) != c.walled.end(), "lists no face: no mirror wall");
    constexpr std::string_view slips[] = {"no_slip", "free_slip"};
    b.mirrorSlip = r.choice("slip", slips, "no_slip") == 0 ? WallSlip::NoSlip : WallSlip::FreeSlip;
    b.container = c;
    b.wall = BoundaryKind::Mirror;
    b.total = 0;
    return b;
}

Block parseBlock(const toml::table& t, const std::string& path, const Spec& s) {
    Block b;
    b.path = path;
    b.node = &t;
    {
        const toml::node* g = t.get("generator");
        const std::vector<std::string_view> gens(std::begin(kGenerators), std::end(kGenerators));
        if (g && (!g->as_string() || std::ranges::find(gens, g->as_string()->get()) == gens.end()))
            throw InvalidArgument(lineOf(g) + path + ".generator = " + formatNode(*g) + ": must be one of " +
                                  joinNames(gens) + (g->as_string() ? suggestion(g->as_string()->get(), gens) : ""));
    }
    const Reader r(t, path, Kind::Particles);
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    const std::size_t generator = r.choice("generator", kGenerators, "lattice");
    b.random = generator == 1;
    auto corners = [&](const Reader& q, std::vector<double>& lo, std::vector<double>& hi, const std::string& what) {
        const auto l = q.optNumbers("lo", dim, kDimWhat);
        const auto h = q.optNumbers("hi", dim, kDimWhat);
        if (!l) q.missing("lo", "lower corner of the " + what + ", an array of " + std::to_string(dim) + " number(s)");
        if (!h) q.missing("hi", "upper corner of the " + what + ", an array of " + std::to_string(dim) + " number(s)");
        lo = *l, hi = *h;
        for (std::size_t d = 0; d < dim; ++d)
            q.check("hi", std::isfinite(lo[d]) && std::isfinite(hi[d]) && lo[d] < hi[d],
                    "must exceed " + q.path() + ".lo on every axis, both finite (axis " + std::to_string(d) +
                        ": lo = " + formatNumber(lo[d]) + ", hi = " + formatNumber(hi[d]) + ")");
    };
    if (const toml::node* boxes = r.find("boxes")) { // a union of boxes on one lattice
        r.check("boxes", !r.has("lo") && !r.has("hi"), "give either boxes or lo and hi, not both");
        const toml::array* a = boxes->as_array();
        if (!a || a->empty() || !a->is_array_of_tables())
            r.fail("boxes", "expected an array of tables {lo = [...], hi = [...]}, at least one");
        for (std::size_t k = 0; k < a->size(); ++k) {
            const Reader q(*(*a)[k].as_table(), joinIndex(r.key("boxes"), k), Kind::Box);
            std::vector<double> lo, hi;
            corners(q, lo, hi, "box");
            b.boxes.emplace_back(lo, hi);
        }
        b.lo = b.boxes[0].first, b.hi = b.boxes[0].second; // the bounding box: the lattice's extent
        for (const auto& [lo, hi] : b.boxes)
            for (std::size_t d = 0; d < dim; ++d)
                b.lo[d] = std::min(b.lo[d], lo[d]), b.hi[d] = std::max(b.hi[d], hi[d]);
    } else {
        corners(r, b.lo, b.hi, generator == 2 ? "container's inside (the walls' inner faces)" : "block");
    }
    if (generator == 2 && stringAt(t, "boundary", "") == "mirror") return parseMirrorContainer(r, std::move(b), s);
    const std::int64_t seed = r.integer("seed", 1);
    r.check("seed", seed >= 0, "must be >= 0");
    b.seed = static_cast<std::uint64_t>(seed);

    double volume = 1;
    for (std::size_t d = 0; d < dim; ++d)
        volume *= b.hi[d] - b.lo[d];
    constexpr std::int64_t kMaxParticles = std::int64_t{1} << 32;
    double spacing = 0; // lattice spacing, or the mean spacing of a random block
    if (b.random) {
        const auto count = r.optInteger("count");
        if (!count) r.missing("count", "the number of particles placed uniformly at random in [lo, hi)");
        r.check("count", *count >= 1 && *count < kMaxParticles, "must be >= 1 and below 2^32");
        b.count = b.total = *count;
        spacing = std::pow(volume / static_cast<double>(b.count), 1.0 / static_cast<double>(dim));
    } else {
        b.spacing = r.requiredNumber("spacing", "the lattice spacing");
        positive(r, "spacing", b.spacing);
        if (generator == 2) {
            Container c;
            c.lo = b.lo, c.hi = b.hi;
            for (std::size_t d = 0; d < dim; ++d) {
                const double n = (c.hi[d] - c.lo[d]) / b.spacing;
                r.check("spacing", std::abs(n - std::round(n)) <= 1e-6 * std::max(1.0, n),
                        "must divide the container's inside into whole cells (axis " + std::to_string(d) +
                            ": (hi - lo) / "
                            "spacing = " +
                            formatNumber(n) + "), so the fluid lattice and the walls line up");
            }
            c.walled = containerWalls(r, s);
            b.container = c;
        }
        b.offset = r.number("offset", 0.5);
        r.check("offset", b.offset >= 0 && b.offset <= 1, "must be in [0, 1] (0.5 = cell-centred)");
        b.jitter = r.number("jitter", 0.0);
        r.check("jitter", b.jitter >= 0 && b.jitter < 0.5, "must be in [0, 0.5) (a fraction of the spacing)");
        if (b.container) { // the lattice covers the walls: the inside grown by `layers` cells on each walled face
            Container& c = *b.container;
            const std::optional<double> h = r.optNumber("smoothing_length");
            const std::optional<double> hf = r.optNumber("smoothing_length_factor");
            const double hh = h ? *h : hf ? *hf * b.spacing : 0;
            const double kappa = visitKernel<1>(s.kernel, [](auto k) { return double(decltype(k)::kappa); });
            // The kernel support kappa h of the fluid beside the wall must lie inside the wall: ceil(kappa h / dx).
            // (Held at 65 before the conversion: a huge h must give the range message, not an overflow.)
            const double cells = hh > 0 && std::isfinite(hh) ? std::ceil(kappa * hh / b.spacing - 1e-9) : 3;
            const std::int64_t support = static_cast<std::int64_t>(std::min(cells, 65.0));
            c.layers = r.integer("layers", support);
            r.check("layers", c.layers >= 1 && c.layers <= 64,
                    "must be in [1, 64] (default ceil(kappa h / spacing) = " + std::to_string(support) +
                        ", the kernel support of the fluid beside the wall)");
            for (std::size_t d = 0; d < dim; ++d) {
                if (c.walled[2 * d]) b.lo[d] -= static_cast<double>(c.layers) * b.spacing;
                if (c.walled[2 * d + 1]) b.hi[d] += static_cast<double>(c.layers) * b.spacing;
            }
        }
        b.total = 1;
        for (std::size_t d = 0; d < dim; ++d) {
            const double cells = std::round((b.hi[d] - b.lo[d]) / b.spacing);
            r.check("spacing", cells >= 1,
                    "is larger than the block (axis " + std::to_string(d) +
                        " holds round((hi - lo)/spacing) = 0 "
                        "particles)");
            r.check("spacing",
                    cells < static_cast<double>(kMaxParticles) &&
                        static_cast<double>(b.total) * cells < static_cast<double>(kMaxParticles),
                    "gives 2^32 or more particles");
            b.cells.push_back(static_cast<std::int64_t>(cells));
            b.total *= b.cells.back();
        }
        spacing = b.spacing;
        if (b.container || !b.boxes.empty()) { // count the lattice points kept
            std::int64_t kept = 0;
            if (b.container) { // the grown box's cells minus the inside's (a whole number of cells per axis)
                std::int64_t inside = 1;
                for (std::size_t d = 0; d < dim; ++d)
                    inside *= std::llround((b.container->hi[d] - b.container->lo[d]) / b.spacing);
                kept = b.total - inside;
            } else { // a union may overlap: count the points themselves
                forLattice(b, static_cast<int>(dim), [&](const double*) { ++kept; });
            }
            r.check(b.container ? "walls" : "boxes", kept > 0, "leaves no particles");
            b.total = kept;
        }
    }

    if (const toml::node* kind = r.find("boundary"); kind && kind->as_boolean()) {
        b.wall = kind->as_boolean()->get() ? BoundaryKind::Dynamic : BoundaryKind::None;
    } else if (kind) {
        if (!kind->as_string())
            r.fail("boundary",
                   "expected true, false or one of " + joinNames({"dynamic", "dummy", "repulsive", "mirror"}));
        b.wall = static_cast<BoundaryKind>(r.choice("boundary", kBoundaryKinds, "none"));
        r.check("boundary", b.wall != BoundaryKind::Mirror,
                "mirror walls are the faces of a container: use generator = \"container\" (lo, hi: its inside)");
    } else if (b.container) {
        b.wall = BoundaryKind::Dummy;
    }
    if (b.container)
        r.check("boundary", b.wall != BoundaryKind::None,
                "a container is made of wall particles: dynamic, dummy or repulsive (or mirror: ghost particles)");
    r.check("slip", !r.has("slip"), "is for boundary = \"mirror\" (dummy walls take slip from the wall_pressure pass)");
    b.boundary = b.wall == BoundaryKind::Dynamic || b.wall == BoundaryKind::Dummy;
    b.relax = r.optBoolean("relax").value_or(false);
    r.check("relax", !b.relax || (!b.boundary && b.wall == BoundaryKind::None),
            "is for fluid blocks: the wall particles stay where the generator puts them");
    b.hydrostatic = r.optBoolean("hydrostatic").value_or(false);
    if (b.hydrostatic) {
        r.check("hydrostatic", !b.boundary && b.wall == BoundaryKind::None, "is for fluid blocks, not walls");
        if (!s.firstEos || s.firstEos->type != EosType::Tait)
            r.fail("hydrostatic",
                   "the hydrostatic density inverts the Tait equation: put an equation_of_state pass with "
                   "eos = \"tait\" among the passes");
    }
    b.density = r.requiredNumber("density", "the initial density");
    positive(r, "density", b.density);
    b.mass = r.optNumber("mass");
    if (b.mass) positive(r, "mass", *b.mass);
    b.velocity = r.optNumbers("velocity", dim, kDimWhat).value_or(std::vector<double>(dim, 0.0));
    for (double v : b.velocity)
        r.check("velocity", std::isfinite(v), "components must be finite");
    if (const auto fr = r.sub("face_velocity", Kind::FaceVelocity)) { // allowed on a container only (allowedKeys)
        constexpr std::string_view faces[] = {"x_lo", "x_hi", "y_lo", "y_hi", "z_lo", "z_hi"};
        r.check("face_velocity", b.container.has_value(), "is for generator = \"container\" (its faces)");
        Container& c = *b.container;
        c.faceVelocity.assign(2 * dim, {});
        for (std::size_t f = 0; f < 6; ++f) {
            if (!fr->has(faces[f])) continue;
            fr->check(faces[f], f < 2 * dim, "is not a face of a " + std::to_string(dim) + "-D container");
            fr->check(faces[f], c.walled[f], "is not among the block's walls: list it in walls to give it a velocity");
            c.faceVelocity[f] = *fr->optNumbers(faces[f], dim, kDimWhat);
            for (double v : c.faceVelocity[f])
                fr->check(faces[f], std::isfinite(v), "components must be finite");
        }
    }
    if (const auto pr = r.sub("velocity_perturbation", Kind::VelocityPerturbation)) {
        Perturbation p;
        p.amplitude = pr->requiredNumber("amplitude", "the velocity amplitude of the sine wave");
        pr->check("amplitude", std::isfinite(p.amplitude), "must be finite");
        std::vector<double> mode(dim, 0.0);
        mode[0] = 1;
        p.mode = pr->optNumbers("mode", dim, kDimWhat).value_or(mode);
        double norm = 0;
        for (double m : p.mode) {
            pr->check("mode", std::isfinite(m), "components must be finite");
            norm += m * m;
        }
        pr->check("mode", norm > 0, "must not be all zero");
        b.perturbation = p;
    }
    if (const auto fr = r.sub("velocity_field", Kind::VelocityField)) {
        constexpr std::string_view fieldTypes[] = {"taylor_green"};
        (void)fr->choice("type", fieldTypes, "taylor_green");
        r.check("velocity_field", dim == 2,
                "the Taylor-Green vortex is 2-D; the scene is " + std::to_string(dim) + "-D");
        const double side = b.hi[0] - b.lo[0];
        r.check("velocity_field", std::abs((b.hi[1] - b.lo[1]) - side) <= 1e-12 * side,
                "the Taylor-Green vortex needs a square block (hi - lo equal on both axes), else it is not "
                "divergence-free");
        VelocityField f;
        f.amplitude = fr->requiredNumber("amplitude", "the velocity scale U of the vortex");
        fr->check("amplitude", std::isfinite(f.amplitude), "must be finite");
        f.wavenumber = fr->number("wavenumber", 1.0);
        fr->check("wavenumber", f.wavenumber >= 1 && f.wavenumber == std::floor(f.wavenumber) && f.wavenumber < 1e6,
                  "must be a whole number >= 1 (vortex pairs across the block: periodic only then)");
        if (fr->optBoolean("pressure").value_or(false)) {
            if (!s.firstEos || s.firstEos->type == EosType::IdealGas)
                fr->fail("pressure", "setting the vortex's pressure through the density (rho = density + p / c0^2) "
                                     "needs a first equation_of_state pass with eos = \"tait\" or \"isothermal\"");
            f.pressureC0 = s.firstEos->c0;
            if (!(f.pressureC0 > 0))
                fr->fail("pressure", "needs a numeric c0 in the equation_of_state pass (not \"auto\")");
        }
        b.velocityField = f;
    }

    const auto e = r.optNumber("internal_energy");
    const auto p = r.optNumber("pressure");
    if (e && p) r.fail("pressure", "give either internal_energy or pressure, not both");
    if (e) {
        nonNegative(r, "internal_energy", *e);
        b.internalEnergy = e;
    }
    if (p) {
        nonNegative(r, "pressure", *p);
        if (!s.idealGamma)
            r.fail("pressure", "converting a pressure to internal energy needs an equation_of_state pass with "
                               "eos = \"ideal_gas\" (e = p / ((gamma - 1) rho)); give internal_energy instead");
        b.internalEnergy = *p / ((*s.idealGamma - 1) * b.density);
    }
    if (const auto er = r.sub("energy_deposit", Kind::EnergyDeposit)) {
        EnergyDeposit d;
        d.energy = er->requiredNumber("energy", "the total energy E deposited");
        positive(*er, "energy", d.energy);
        d.radius = er->requiredNumber("radius", "the support radius of the deposit");
        positive(*er, "radius", d.radius);
        std::vector<double> centre(dim);
        for (std::size_t a = 0; a < dim; ++a)
            centre[a] = 0.5 * (b.lo[a] + b.hi[a]);
        d.centre = er->optNumbers("centre", dim, kDimWhat).value_or(centre);
        for (double c : d.centre)
            er->check("centre", std::isfinite(c), "components must be finite");
        b.energyDeposit = d;
    }

    b.h = r.optNumber("smoothing_length");
    b.hFactor = r.optNumber("smoothing_length_factor");
    if (b.h && b.hFactor)
        r.fail("smoothing_length_factor", "give either smoothing_length or smoothing_length_factor, not both");
    if (b.h) positive(r, "smoothing_length", *b.h);
    if (b.hFactor) {
        positive(r, "smoothing_length_factor", *b.hFactor);
        b.h = *b.hFactor * spacing;
    }
    if (!b.h)
        r.missing("smoothing_length", std::string("absolute; or smoothing_length_factor, a multiple of the ") +
                                          (b.random ? "mean spacing (volume/count)^(1/dimension)" : "spacing"));
    if (!b.mass) b.mass = b.density * (b.random ? volume / static_cast<double>(b.count) : std::pow(spacing, dim));
    return b;
}

void parseBlocks(const toml::table& root, Spec& s) {
    const toml::array& a = tableArray(root, "particles", "a particle generator: lattice or random");
    std::int64_t total = 0;
    for (std::size_t k = 0; k < a.size(); ++k) {
        s.blocks.push_back(parseBlock(*a[k].as_table(), joinIndex("particles", k), s));
        total += s.blocks.back().total;
        s.anyEnergy = s.anyEnergy || s.blocks.back().internalEnergy || s.blocks.back().energyDeposit;
        if (total >= (std::int64_t{1} << 32))
            throw InvalidArgument("particles: the blocks hold " + std::to_string(total) +
                                  " particles, the limit is 2^32 - 1");
    }
}

void parseVerification(const toml::table& root, Spec& s) {
    const toml::node* n = root.get("verification");
    if (!n) return;
    if (!n->as_table())
        throw InvalidArgument("verification = " + formatNode(*n) + ": expected a table, got " + typeName(*n));
    const Reader r(*n->as_table(), "verification", Kind::Verification);
    const auto rr = r.sub("riemann", Kind::Riemann);
    if (!rr) return;
    RiemannVerification v;
    auto state = [&](std::string_view side) {
        const auto st = rr->sub(side, Kind::RiemannState);
        if (!st) rr->missing(side, "a table { density = ..., velocity = ..., pressure = ... }");
        GasState g{};
        g.rho = st->requiredNumber("density", "the density of this side");
        positive(*st, "density", g.rho);
        g.u = st->number("velocity", 0.0);
        st->check("velocity", std::isfinite(g.u), "must be finite");
        g.p = st->requiredNumber("pressure", "the pressure of this side");
        nonNegative(*st, "pressure", g.p);
        return g;
    };
    v.left = state("left");
    v.right = state("right");
    v.x0 = rr->number("x0", 0.0);
    rr->check("x0", std::isfinite(v.x0), "must be finite");
    v.gamma = rr->number("gamma", s.idealGamma.value_or(1.4));
    rr->check("gamma", v.gamma > 1 && std::isfinite(v.gamma), "must be > 1");
    try {
        ExactRiemann solver(v.left, v.right, v.gamma);
        (void)solver;
    } catch (const std::exception& e) {
        throw InvalidArgument(rr->path() + ": the exact solver rejects these states: " + e.what());
    }
    s.header.verification.riemann = v;
}

// What the passes take from the rest of the scene: c0 = "auto" of a Tait equation of state (10 x the largest expected
// speed: sqrt(2 g H) of the fluid's height H under gravity, or the fastest initial velocity), the equation of state
// and gravity of the wall and diffusion passes, the wall points' spacing as the repulsive range; and the checks that
// every wall block has its pass and every wall pass its blocks.
void completePasses(Spec& s) {
    const std::size_t dim = static_cast<std::size_t>(s.header.dimension);
    auto has = [&](BoundaryKind k) {
        return std::ranges::any_of(s.blocks, [&](const Block& b) { return b.wall == k; });
    };
    auto firstBlock = [&](BoundaryKind k) {
        return *std::ranges::find_if(s.blocks, [&](const Block& b) { return b.wall == k; });
    };
    if (!s.autoC0.empty()) {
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
        const double speed = std::max(std::sqrt(2 * g * height), vmax);
        for (std::size_t k : s.autoC0) {
            if (!(speed > 0))
                throw InvalidArgument(
                    joinIndex("passes", k) +
                    ".c0 = \"auto\": no speed to scale it from: the fluid has "
                    "no height under gravity (a momentum body_force) and no initial velocity; give c0 "
                    "as a number (10 x the largest speed you expect)");
            std::get<EquationOfState>(s.passes[k]).c0 = 10 * speed;
        }
        if (s.firstEos && std::isnan(s.firstEos->c0)) s.firstEos->c0 = 10 * speed;
    }
    for (std::size_t k = 0; k < s.passes.size(); ++k) {
        const std::string path = joinIndex("passes", k);
        if (auto* w = std::get_if<WallPressure>(&s.passes[k])) {
            const auto edac =
                std::ranges::find_if(s.passes, [](const Pass& q) { return std::holds_alternative<Edac>(q); });
            if (edac != s.passes.end() && !s.firstEos) {
                // EDAC evolves the fluid's pressure; the wall's density is that of the linear law EDAC's pressure
                // stands for, rho_w = rho0 (1 + p_w / (rho0 c0^2)) (Ramachandran & Puri 2019, Adami et al. 2012 with
                // gamma = 1), rho0 the fluid's density at rest.
                const auto fluid =
                    std::ranges::find_if(s.blocks, [](const Block& b) { return b.wall == BoundaryKind::None; });
                w->eos = EquationOfState{EosType::Tait, 1.0, fluid != s.blocks.end() ? fluid->density : 1.0,
                                         std::get<Edac>(*edac).c0};
            } else if (!s.firstEos || s.firstEos->type != EosType::Tait) {
                throw InvalidArgument(path + " (wall_pressure): the wall density inverts the Tait equation of state; "
                                             "put an equation_of_state pass with eos = \"tait\" before it (or an "
                                             "edac pass, whose c0 it then uses with gamma = 1)");
            } else {
                w->eos = *s.firstEos;
            }
            w->gravity = s.gravity;
            if (!has(BoundaryKind::Dummy))
                throw InvalidArgument(path + " (wall_pressure): no particle block has boundary = \"dummy\" (or is a "
                                             "container): the pass has no wall particles to set");
        }
        if (auto* tv = std::get_if<TransportVelocity>(&s.passes[k]); tv && std::isnan(tv->backgroundPressure)) {
            if (!s.firstEos || s.firstEos->type != EosType::Tait)
                throw InvalidArgument(path + ".background_pressure = \"auto\": it is rho0 c0^2 of a Tait equation of "
                                             "state, and the scene has none; give the pressure as a number");
            tv->backgroundPressure = s.firstEos->rho0 * s.firstEos->c0 * s.firstEos->c0;
        }
        if (auto* dd = std::get_if<DensityDiffusion>(&s.passes[k])) {
            if (!s.firstEos || s.firstEos->type != EosType::Tait)
                throw InvalidArgument(path + " (density_diffusion): it scales with the Tait c0 (and the fourtakas form "
                                             "uses its rho0 and gamma); put an equation_of_state pass with eos = "
                                             "\"tait\" among the passes");
            dd->c0 = s.firstEos->c0, dd->rho0 = s.firstEos->rho0, dd->gamma = s.firstEos->gamma;
            dd->gravity = s.gravity;
            const bool continuity =
                std::ranges::any_of(s.passes.begin(), s.passes.begin() + static_cast<std::ptrdiff_t>(k),
                                    [](const Pass& q) { return std::holds_alternative<ContinuityDensity>(q); });
            if (!continuity)
                throw InvalidArgument(path + " (density_diffusion): it adds to the continuity equation's density_rate; "
                                             "put a continuity_density pass before it");
        }
        if (auto* rw = std::get_if<RepulsiveWall>(&s.passes[k])) {
            if (!has(BoundaryKind::Repulsive))
                throw InvalidArgument(path + " (repulsive_wall): no particle block has boundary = \"repulsive\": the "
                                             "pass has no wall points");
            if (!(rw->range > 0)) rw->range = firstBlock(BoundaryKind::Repulsive).spacing;
            if (!(rw->range > 0))
                throw InvalidArgument(path + ".range: the repulsive wall block is not a lattice; give range (r0)");
        }
    }
    // Order: the wall pressure between the equation of state and the momentum pass; the repulsive force after the
    // momentum pass (which resets the acceleration it adds to).
    auto indexOf = [&](auto pred) {
        for (std::size_t k = 0; k < s.passes.size(); ++k)
            if (pred(s.passes[k])) return static_cast<std::ptrdiff_t>(k);
        return std::ptrdiff_t{-1};
    };
    const auto isMomentum = [](const Pass& q) {
        return std::holds_alternative<Momentum>(q) || std::holds_alternative<StressMomentum>(q);
    };
    const std::ptrdiff_t eos = indexOf([](const Pass& q) { return std::holds_alternative<EquationOfState>(q); });
    const std::ptrdiff_t momentum = indexOf(isMomentum);
    const std::ptrdiff_t wall = indexOf([](const Pass& q) { return std::holds_alternative<WallPressure>(q); });
    const std::ptrdiff_t repulsive = indexOf([](const Pass& q) { return std::holds_alternative<RepulsiveWall>(q); });
    if (wall >= 0 && (wall < eos || (momentum >= 0 && wall > momentum)))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(wall)) +
                              " (wall_pressure): it overwrites the walls' pressure from the fluid's, so it must come "
                              "after the equation_of_state pass and before the momentum pass");
    const std::ptrdiff_t edac = indexOf([](const Pass& q) { return std::holds_alternative<Edac>(q); });
    if (edac >= 0 && eos >= 0)
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(edac)) +
                              " (edac): it evolves the pressure itself, and " +
                              joinIndex("passes", static_cast<std::size_t>(eos)) +
                              " (equation_of_state) would overwrite it; use one of the two");
    if (edac >= 0 && momentum >= 0 && edac > momentum)
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(edac)) +
                              " (edac): the momentum pass reads its pressure and sound speed; put edac before it");
    const std::ptrdiff_t transport =
        indexOf([](const Pass& q) { return std::holds_alternative<TransportVelocity>(q); });
    if (transport >= 0 && (momentum < 0 || transport < momentum))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(transport)) +
                              " (transport_velocity): its extra stress adds to the acceleration that a momentum pass "
                              "computes; put it after the momentum pass");
    if (repulsive >= 0 && (momentum < 0 || repulsive < momentum))
        throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(repulsive)) +
                              " (repulsive_wall): it adds to the acceleration that a momentum pass computes; put it "
                              "after the momentum pass");
    // The Eulerian frame: the pass adds the convective terms to every rate, so it comes last, and the density of the
    // fixed nodes has to be integrated (a kernel sum over particles that do not move never changes).
    const std::ptrdiff_t eulerian = indexOf([](const Pass& q) { return std::holds_alternative<EulerianAdvection>(q); });
    if (eulerian >= 0) {
        const std::string at = joinIndex("passes", static_cast<std::size_t>(eulerian)) + " (eulerian)";
        if (eulerian + 1 != static_cast<std::ptrdiff_t>(s.passes.size()))
            throw InvalidArgument(at +
                                  ": it adds the convective terms to the rates every other pass computes; make "
                                  "it the last pass (" +
                                  joinIndex("passes", s.passes.size() - 1) + " is '" +
                                  std::string(passName(s.passes.back())) + "')");
        if (indexOf([](const Pass& q) { return std::holds_alternative<ContinuityDensity>(q); }) < 0)
            throw InvalidArgument(at + ": the particles stay fixed, so their density must be integrated; add a "
                                       "continuity_density pass (and no summation_density, normalised_density or "
                                       "reconstructed_density)");
        const std::ptrdiff_t summed = indexOf([](const Pass& q) {
            return std::holds_alternative<SummationDensity>(q) || std::holds_alternative<NormalisedDensity>(q) ||
                   std::holds_alternative<ReconstructedDensity>(q) || std::holds_alternative<GradhDensity>(q);
        });
        if (summed >= 0)
            throw InvalidArgument(joinIndex("passes", static_cast<std::size_t>(summed)) + " (" +
                                  std::string(passName(s.passes[static_cast<std::size_t>(summed)])) + "): with the " +
                                  "eulerian pass the particles stay fixed and a kernel sum would hold the density "
                                  "constant; use continuity_density alone");
    }
    auto needPass = [&](BoundaryKind k, std::string_view pass, const char* what) {
        if (!has(k)) return;
        const bool found = std::ranges::any_of(s.passes, [&](const Pass& q) { return passName(q) == pass; });
        if (!found)
            throw InvalidArgument(firstBlock(k).path + ".boundary = \"" +
                                  std::string(kBoundaryKinds[static_cast<int>(k)]) + "\": " + what +
                                  "; add a pass with type = \"" + std::string(pass) + "\"");
    };
    needPass(BoundaryKind::Dummy, "wall_pressure",
             "dummy wall particles take their pressure from the wall_pressure pass");
    needPass(BoundaryKind::Repulsive, "repulsive_wall", "repulsive wall points act through the repulsive_wall pass");
    if (has(BoundaryKind::Mirror) && has(BoundaryKind::Dummy))
        throw InvalidArgument(
            firstBlock(BoundaryKind::Mirror).path +
            ".boundary = \"mirror\": the wall_pressure pass of the dummy walls sets every particle "
            "past the fluid, where the mirror ghosts sit, so mirror and dummy walls cannot be mixed in "
            "one scene; make every container \"mirror\" (and drop wall_pressure) or every one \"dummy\"");
    if (has(BoundaryKind::Dummy) && has(BoundaryKind::Dynamic))
        throw InvalidArgument(firstBlock(BoundaryKind::Dynamic).path +
                              ".boundary = \"dynamic\": the wall_pressure pass sets every fixed boundary particle, so "
                              "dynamic and dummy walls cannot be mixed in one scene; make this block \"dummy\" too");
}

Spec parseSpec(const toml::table& root, std::string_view defaultName) {
    Spec s;
    const Reader top(root, "", Kind::Root); // unknown top-level tables
    parseSceneTable(root, defaultName, s);
    parseKernel(root, s);
    parseSearch(root, s);
    parseDomain(root, s);
    parseIntegrator(root, s);
    parseTimeStep(root, s);
    parseHealth(root, s);
    parseRelaxation(root, s);
    parseOutput(root, s);
    parsePasses(root, s); // before the particles: a pressure is converted with the ideal-gas gamma
    parseBlocks(root, s);
    completePasses(s);
    parseVerification(root, s);
    return s;
}

// ---- overrides ---------------------------------------------------------------------------------------------------

// The value of an override: a TOML value if it parses as one, else the text as a bare-word string.
toml::table overrideValue(std::string_view text) {
    try {
        toml::table t = toml::parse("v = " + std::string(text));
        if (t.size() == 1 && t.get("v")) return t;
    } catch (const toml::parse_error&) {
    }
    toml::table t;
    t.insert("v", std::string(text));
    return t;
}

bool parseIndex(std::string_view seg, std::size_t& index) {
    if (seg.empty()) return false;
    const auto r = std::from_chars(seg.data(), seg.data() + seg.size(), index);
    return r.ec == std::errc() && r.ptr == seg.data() + seg.size();
}

// ---- particles ---------------------------------------------------------------------------------------------------

// SplitMix64 (Steele, Lea & Flood 2014): a tiny, portable generator, so a seed gives the same particles everywhere.
struct SplitMix64 {
    std::uint64_t state;
    std::uint64_t next() {
        std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        return z ^ (z >> 31);
    }
    double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; } // [0, 1)
};

// The Taylor-Green vortex (Taylor & Green 1937) of the square block, k = 2 pi n / L, coordinates from lo:
//   u = -U cos(kx) sin(ky),  v = U sin(kx) cos(ky),  p = -rho0 U^2 / 4 (cos 2kx + cos 2ky)
// (the pressure balancing u . grad u = -grad p / rho0: low at the vortex centres, high at the stagnation points),
// added to the block's velocity; with pressureC0 > 0 the pressure is set through the density and mass,
// rho = rho0 + p / c0^2 (the weakly compressible EOS to first order).
void taylorGreen(const Block& b, const VelocityField& f, double x, double y, double& u, double& v, double& m,
                 double& rho) {
    const double k = 2 * std::numbers::pi * f.wavenumber / (b.hi[0] - b.lo[0]);
    const double kx = k * (x - b.lo[0]), ky = k * (y - b.lo[1]);
    u += -f.amplitude * std::cos(kx) * std::sin(ky);
    v += f.amplitude * std::sin(kx) * std::cos(ky);
    if (f.pressureC0 > 0) {
        const double p = -b.density * f.amplitude * f.amplitude / 4 * (std::cos(2 * kx) + std::cos(2 * ky));
        rho = b.density + p / (f.pressureC0 * f.pressureC0);
        m *= rho / b.density;
    }
}

// Adds e_i += E w_i / sum_j m_j w_j over the block's particles, w_i = W_cubic(|x_i - centre|) of support `radius`,
// so that sum_i m_i (added e_i) = E. Distances are not wrapped across periodic axes.
template <int Dim>
void depositEnergy(const Block& b, const EnergyDeposit& d, Particles<Dim>& p, std::size_t first) {
    const auto x = p.positions();
    const double* m = p.data(field::mass);
    double* e = p.data(field::internal_energy);
    const double h = d.radius / CubicSpline<Dim>::kappa;
    std::vector<double> w(static_cast<std::size_t>(b.total));
    double sum = 0;
    for (std::size_t q = 0; q < w.size(); ++q) {
        double r2 = 0;
        for (int a = 0; a < Dim; ++a)
            r2 += (x[a][first + q] - d.centre[static_cast<std::size_t>(a)]) *
                  (x[a][first + q] - d.centre[static_cast<std::size_t>(a)]);
        w[q] = CubicSpline<Dim>::W(std::sqrt(r2), h);
        sum += m[first + q] * w[q];
    }
    if (!(sum > 0))
        throw InvalidArgument(b.path + ".energy_deposit.radius = " + formatNumber(d.radius) +
                              ": no particle of the block lies within it of the centre; make it a few spacings");
    for (std::size_t q = 0; q < w.size(); ++q)
        e[first + q] += d.energy * w[q] / sum;
}

// The Tait density of a fluid at rest under gravity g below the block's top face: p = rho0 (g . x - min_c g . c) over
// the corners c of the block's bounding box (the face farthest against g), rho = rho0 (1 + p / B)^(1/gamma).
struct Hydrostatic {
    double rho0 = 1, invB = 0, invGamma = 1, top = 0;
    std::array<double, 3> g{0, 0, 0};
    double density(const double* x, int dim) const {
        double gx = 0;
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            gx += g[d] * x[d];
        return rho0 * std::pow(1 + rho0 * (gx - top) * invB, invGamma);
    }
};

template <int Dim>
void generate(const Block& b, std::size_t blockIndex, Particles<Dim>& p, std::size_t first, bool energy,
              const std::array<double, 3>& gravity, const std::optional<EquationOfState>& eos, bool place = true) {
    SplitMix64 rng{b.seed ^ (0xD1B54A32D192ED03ull * (blockIndex + 1))};
    auto x = p.positions();
    auto v = p.vector(field::velocity);
    double* m = p.data(field::mass);
    double* rho = p.data(field::density);
    double* h = p.data(field::smoothing_length);
    double* e = energy ? p.data(field::internal_energy) : nullptr;
    Hydrostatic hs;
    if (b.hydrostatic) {
        hs.rho0 = eos->rho0, hs.invB = eos->gamma / (eos->c0 * eos->c0 * eos->rho0), hs.invGamma = 1 / eos->gamma;
        hs.g = gravity;
        hs.top = kInf;
        for (int c = 0; c < (1 << Dim); ++c) {
            double gc = 0;
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d)
                gc += gravity[d] * ((c >> d) & 1 ? b.hi[d] : b.lo[d]);
            hs.top = std::min(hs.top, gc);
        }
    }
    if (!b.random && place) { // the kept lattice points, in order, straight into the store
        std::size_t i = first;
        forLattice(b, Dim, [&](const double* q) {
            for (int d = 0; d < Dim; ++d)
                x[d][i] = q[d];
            ++i;
        });
    }
    for (std::int64_t q = 0; q < b.total; ++q) {
        const std::size_t i = first + static_cast<std::size_t>(q);
        for (int d = 0; d < Dim; ++d) {
            const auto dd = static_cast<std::size_t>(d);
            if (!place) break; // the fields only, at the positions already there (after a relaxation)
            if (b.random)
                x[d][i] = b.lo[dd] + rng.uniform() * (b.hi[dd] - b.lo[dd]);
            else if (b.jitter > 0)
                x[d][i] += b.jitter * b.spacing * (2 * rng.uniform() - 1);
        }
        m[i] = *b.mass;
        rho[i] = b.density;
        if (b.hydrostatic) {
            double xi[3] = {0, 0, 0};
            for (int d = 0; d < Dim; ++d)
                xi[d] = x[d][i];
            rho[i] = hs.density(xi, Dim);
        }
        h[i] = *b.h;
        if (e) e[i] = b.internalEnergy.value_or(0.0);
        double phase = 0, norm = 0;
        if (b.perturbation)
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
                phase += b.perturbation->mode[d] * (x[static_cast<int>(d)][i] - b.lo[d]) / (b.hi[d] - b.lo[d]);
                norm += b.perturbation->mode[d] * b.perturbation->mode[d];
            }
        const std::vector<double>* faceV[6] = {}; // the moving faces this wall particle lies beyond
        std::size_t beyond = 0;
        if (b.container && !b.container->faceVelocity.empty())
            for (std::size_t f = 0; f < 2 * static_cast<std::size_t>(Dim); ++f) {
                const double xf = x[static_cast<int>(f / 2)][i];
                const bool out = f % 2 ? xf > b.container->hi[f / 2] : xf < b.container->lo[f / 2];
                if (out && !b.container->faceVelocity[f].empty()) faceV[beyond++] = &b.container->faceVelocity[f];
            }
        for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
            double vd = b.velocity[d];
            if (beyond > 0) {
                vd = 0;
                for (std::size_t k = 0; k < beyond; ++k)
                    vd += (*faceV[k])[d] / static_cast<double>(beyond);
            }
            if (b.perturbation)
                vd += b.perturbation->amplitude * b.perturbation->mode[d] / std::sqrt(norm) *
                      std::sin(2 * std::numbers::pi * phase);
            v[static_cast<int>(d)][i] = vd;
        }
        if constexpr (Dim == 2)
            if (b.velocityField) taylorGreen(b, *b.velocityField, x[0][i], x[1][i], v[0][i], v[1][i], m[i], rho[i]);
    }
    if (b.energyDeposit) depositEnergy<Dim>(b, *b.energyDeposit, p, first);
}

// A whole document: top-level values, then [tables] and [[arrays of tables]], deeper tables inline.
std::string formatDocument(const toml::table& root) {
    std::string out;
    auto entries = [&](const toml::table& t) {
        for (auto&& [k, v] : t)
            out += formatKey(k.str()) + " = " + formatNode(v) + "\n";
    };
    for (auto&& [k, v] : root) {
        const auto* a = v.as_array();
        if (!v.is_table() && !(a && a->is_array_of_tables())) out += formatKey(k.str()) + " = " + formatNode(v) + "\n";
    }
    // The sections in the order of the format reference, then any others (which the parser would reject).
    std::vector<std::string_view> order = allowedKeys(Kind::Root, root);
    for (auto&& [k, v] : root)
        if (std::ranges::find(order, k.str()) == order.end()) order.push_back(k.str());
    for (const std::string_view k : order) {
        const toml::node* v = root.get(k);
        if (!v) continue;
        if (const auto* t = v->as_table()) {
            out += (out.empty() ? "[" : "\n[") + formatKey(k) + "]\n";
            entries(*t);
        } else if (const auto* a = v->as_array(); a && a->is_array_of_tables()) {
            for (const toml::node& e : *a) {
                out += (out.empty() ? "[[" : "\n[[") + formatKey(k) + "]]\n";
                entries(*e.as_table());
            }
        }
    }
    return out;
}

} // namespace

// ---- public API --------------------------------------------------------------------------------------------------

void applyOverride(toml::table& root, std::string_view assignment) {
    const std::string prefix = "--set '" + std::string(assignment) + "': ";
    const std::size_t eq = assignment.find('=');
    if (eq == std::string_view::npos || eq == 0)
        throw InvalidArgument(prefix + "expected key=value, e.g. time_step.dt=0.001 or passes.2.viscosity=0.1");
    std::string_view keyText = assignment.substr(0, eq);
    while (!keyText.empty() && keyText.back() == ' ')
        keyText.remove_suffix(1);
    std::string_view valueText = assignment.substr(eq + 1);
    while (!valueText.empty() && valueText.front() == ' ')
        valueText.remove_prefix(1);
    std::vector<std::string> segments;
    for (std::size_t start = 0;;) {
        const std::size_t dot = keyText.find('.', start);
        segments.emplace_back(
            keyText.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
        if (segments.back().empty())
            throw InvalidArgument(prefix + "empty key in the path '" + std::string(keyText) + "'");
        if (dot == std::string_view::npos) break;
        start = dot + 1;
    }

    toml::node* cur = &root;
    Kind kind = Kind::Root;
    std::string path;
    for (std::size_t s = 0; s < segments.size(); ++s) {
        const std::string& seg = segments[s];
        const bool last = s + 1 == segments.size();
        if (toml::table* t = cur->as_table()) {
            const auto allowed = allowedKeys(kind, *t);
            toml::node* child = t->get(seg);
            const std::string childPath = joinKey(path, seg);
            if (!child && kind == Kind::None) throw InvalidArgument(prefix + "'" + childPath + "' does not exist");
            if (!child && std::ranges::find(allowed, seg) == allowed.end()) {
                try {
                    unknownKey(seg, path, allowed, *t, kind);
                } catch (const InvalidArgument& e) {
                    throw InvalidArgument(prefix + e.what());
                }
            }
            bool isArray = false;
            const auto ck = childKind(kind, seg, &isArray);
            if (last) {
                toml::table value = overrideValue(valueText);
                t->insert_or_assign(seg, std::move(*value.get("v")));
                return;
            }
            if (!child) {
                if (!ck || isArray)
                    throw InvalidArgument(
                        prefix + "'" + childPath + "' does not exist" +
                        (isArray ? " (add the [[" + seg + "]] block to the scene file)" : " and is not a table"));
                t->insert(seg, toml::table{});
                child = t->get(seg);
            }
            cur = child;
            kind = ck.value_or(Kind::None);
            path = childPath;
        } else if (toml::array* a = cur->as_array()) {
            std::size_t index = 0;
            if (!parseIndex(seg, index))
                throw InvalidArgument(prefix + "'" + path + "' is an array: expected an index 0.." +
                                      std::to_string(a->empty() ? 0 : a->size() - 1) + ", got '" + seg + "'");
            if (index >= a->size())
                throw InvalidArgument(prefix + "index " + seg + " is out of range: '" + path + "' has " +
                                      std::to_string(a->size()) + " element(s)");
            const std::string childPath = joinIndex(path, index);
            if (last) {
                toml::table value = overrideValue(valueText);
                a->replace(a->cbegin() + static_cast<std::ptrdiff_t>(index), std::move(*value.get("v")));
                return;
            }
            cur = a->get(index);
            if (!cur->is_table() && !cur->is_array())
                throw InvalidArgument(prefix + "'" + childPath + "' is " + typeName(*cur) + ", not a table");
            if (!cur->is_table()) kind = Kind::None;
            path = childPath;
        } else {
            throw InvalidArgument(prefix + "'" + path + "' is " + typeName(*cur) + ", not a table: cannot set '" +
                                  std::string(keyText) + "'");
        }
    }
}

namespace {

toml::table parseToml(std::string_view text, const std::string& source) {
    try {
        return toml::parse(text, source);
    } catch (const toml::parse_error& e) {
        const auto& src = e.source();
        throw InvalidArgument(source + ":" + std::to_string(src.begin.line) + ":" + std::to_string(src.begin.column) +
                              ": TOML syntax error: " + std::string(e.description()));
    }
}

Scene finishScene(toml::table table, std::string_view defaultName, std::span<const std::string> overrides) {
    Scene scene;
    scene.table = std::move(table);
    for (const std::string& o : overrides)
        applyOverride(scene.table, o);
    const Spec spec = parseSpec(scene.table, defaultName);
    scene.name = spec.header.name;
    scene.description = spec.header.description;
    scene.dimension = spec.header.dimension;
    scene.endTime = spec.header.endTime;
    scene.maxSteps = spec.header.maxSteps;
    scene.output = spec.header.output;
    scene.verification = spec.header.verification;
    return scene;
}

} // namespace

Scene parseScene(std::string_view tomlText, std::string_view defaultName, std::span<const std::string> overrides) {
    return finishScene(parseToml(tomlText, std::string(defaultName)), defaultName, overrides);
}

Scene loadScene(const std::filesystem::path& path, std::span<const std::string> overrides) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InvalidArgument("cannot open scene file '" + path.string() + "'");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw InvalidArgument("cannot read scene file '" + path.string() + "'");
    toml::table table = parseToml(text.str(), path.string());
    try {
        return finishScene(std::move(table), path.stem().string(), overrides);
    } catch (const InvalidArgument& e) {
        // "line N: ..." from a value of the file becomes "file:N: ..." (the compilers' form, which editors follow).
        const std::string_view what = e.what();
        if (what.starts_with("line ")) {
            const std::size_t colon = what.find(':');
            throw InvalidArgument(path.string() + ":" + std::string(what.substr(5, colon - 5)) +
                                  std::string(what.substr(colon)));
        }
        throw InvalidArgument(path.string() + ": " + e.what());
    }
}

std::string passLocation(const Scene& scene, std::size_t k) {
    const toml::node* passes = scene.table.get("passes");
    const toml::array* a = passes ? passes->as_array() : nullptr;
    return a && k < a->size() ? fileLineOf(&(*a)[k]) : "";
}

std::string sceneToml(const Scene& scene) {
    return formatDocument(scene.table);
}

template <int Dim>
SimulationSetup<Dim> buildSetup(const Scene& scene) {
    if (scene.dimension != Dim)
        throw InvalidArgument("buildSetup<" + std::to_string(Dim) + ">: scene '" + scene.name + "' is " +
                              std::to_string(scene.dimension) + "-D");
    const Spec spec = parseSpec(scene.table, scene.name);
    SimulationSetup<Dim> setup;
    setup.scene = scene.name;
    setup.kernel = spec.kernel;
    setup.hsym = spec.hsym;
    setup.search = spec.search;
    setup.verletSkin = spec.verletSkin;
    setup.reorderEvery = spec.reorderEvery;
    setup.passes = spec.passes;
    setup.integrator = spec.integrator;
    setup.adaptive = spec.adaptive;
    setup.timestep = spec.timestep;
    setup.health = spec.health;
    setup.walls.failOnCrossing = spec.failOnWallCrossing;
    for (const Block& b : spec.blocks) // the containers' inner faces: the last line of defence
        if (b.container)
            for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d) {
                if (b.container->walled[2 * d]) setup.walls.lo[d] = std::max(setup.walls.lo[d], b.container->lo[d]);
                if (b.container->walled[2 * d + 1]) setup.walls.hi[d] = std::min(setup.walls.hi[d], b.container->hi[d]);
            }
    for (const Block& b : spec.blocks) // mirror walls: the container's walled faces as planes
        if (b.wall == BoundaryKind::Mirror)
            for (int d = 0; d < Dim; ++d)
                for (int side = 0; side < 2; ++side)
                    if (b.container->walled[static_cast<std::size_t>(2 * d + side)])
                        setup.mirror.planes.push_back({d,
                                                       side == 0 ? b.container->lo[static_cast<std::size_t>(d)]
                                                                 : b.container->hi[static_cast<std::size_t>(d)],
                                                       side == 0, b.mirrorSlip});
    if (spec.hasDomain) {
        std::array<double, Dim> lo{}, hi{};
        std::array<bool, Dim> periodic{};
        for (int d = 0; d < Dim; ++d) {
            lo[d] = spec.lo[static_cast<std::size_t>(d)];
            hi[d] = spec.hi[static_cast<std::size_t>(d)];
            periodic[d] = spec.periodic[static_cast<std::size_t>(d)];
        }
        setup.box = Box<Dim>::make(lo, hi, periodic);
    }

    // Repulsive wall points are geometry of the repulsive_wall passes, not particles.
    auto points = std::make_shared<std::vector<std::array<double, 3>>>();
    for (std::size_t k = 0; k < spec.blocks.size(); ++k) {
        const Block& b = spec.blocks[k];
        if (b.wall != BoundaryKind::Repulsive) continue;
        Particles<Dim> q(static_cast<std::size_t>(b.total));
        for (const char* f : {"mass", "density", "smoothing_length"})
            q.addField(f, FieldKind::Scalar);
        q.addField(field::velocity, FieldKind::Vector);
        generate<Dim>(b, k, q, 0, false, spec.gravity, spec.firstEos);
        for (std::size_t i = 0; i < q.size(); ++i) {
            std::array<double, 3> x{0, 0, 0};
            for (int d = 0; d < Dim; ++d)
                x[static_cast<std::size_t>(d)] = q.data(field::position, d)[i];
            points->push_back(x);
        }
    }
    for (auto& pass : setup.passes)
        if (auto* rw = std::get_if<RepulsiveWall>(&pass)) rw->points = points;

    std::size_t total = 0;
    for (const Block& b : spec.blocks)
        if (b.wall != BoundaryKind::Repulsive) total += static_cast<std::size_t>(b.total);
    Particles<Dim> p(total);
    p.addField(field::mass, FieldKind::Scalar);
    p.addField(field::density, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    const bool energy = spec.anyEnergy || spec.idealGamma.has_value();
    if (energy) p.addField(field::internal_energy, FieldKind::Scalar);
    p.addField(field::smoothing_length, FieldKind::Scalar);
    // Moving particles first, then the fixed boundary blocks: the simulation keeps boundary particles at the end.
    std::vector<std::size_t> blockOrder;
    for (int pass = 0; pass < 2; ++pass)
        for (std::size_t k = 0; k < spec.blocks.size(); ++k)
            if (spec.blocks[k].wall != BoundaryKind::Repulsive && spec.blocks[k].wall != BoundaryKind::Mirror &&
                spec.blocks[k].boundary == (pass == 1)) {
                blockOrder.push_back(k);
                if (pass == 1) setup.boundaryCount += static_cast<std::size_t>(spec.blocks[k].total);
            }
    std::size_t first = 0;
    for (const std::size_t k : blockOrder) {
        const Block& b = spec.blocks[k];
        generate<Dim>(b, k, p, first, energy, spec.gravity, spec.firstEos);
        // A periodic axis wraps the particles (the simulation does); a bounded one must hold them.
        if (spec.hasDomain) {
            const auto x = p.positions();
            for (std::size_t i = first; i < first + static_cast<std::size_t>(b.total); ++i)
                for (int d = 0; d < Dim; ++d) {
                    if (setup.box.periodic[d]) continue;
                    if (x[d][i] < setup.box.lo[d] || x[d][i] > setup.box.hi[d])
                        throw InvalidArgument(fileLineOf(b.node) + b.path + ": particle " + std::to_string(i - first) +
                                              " at x[" + std::to_string(d) + "] = " + formatNumber(x[d][i]) +
                                              " lies outside the [domain] [" + formatNumber(setup.box.lo[d]) + ", " +
                                              formatNumber(setup.box.hi[d]) + "] on that (non-periodic) axis");
                }
        }
        first += static_cast<std::size_t>(b.total);
    }
    // Packing: the relaxed blocks move (the others count in the kernel sum), then their fields are set again at the
    // new positions (a velocity field, the hydrostatic density).
    std::vector<char> movable(total, 0);
    first = 0;
    for (const std::size_t k : blockOrder) {
        if (spec.blocks[k].relax)
            std::fill_n(movable.begin() + static_cast<std::ptrdiff_t>(first), spec.blocks[k].total, char(1));
        first += static_cast<std::size_t>(spec.blocks[k].total);
    }
    if (std::ranges::find(movable, char(1)) != movable.end()) {
        setup.relaxation = relaxParticles<Dim>(p, movable, setup.box, spec.kernel, spec.hsym, spec.relaxation);
        first = 0;
        for (const std::size_t k : blockOrder) {
            if (spec.blocks[k].relax)
                generate<Dim>(spec.blocks[k], k, p, first, energy, spec.gravity, spec.firstEos, false);
            first += static_cast<std::size_t>(spec.blocks[k].total);
        }
    }
    setup.particles = std::move(p);
    return setup;
}

template SimulationSetup<1> buildSetup<1>(const Scene&);
template SimulationSetup<2> buildSetup<2>(const Scene&);
template SimulationSetup<3> buildSetup<3>(const Scene&);

} // namespace sph
