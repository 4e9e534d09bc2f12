#pragma once
/// @file
/// @brief The schema of a scene (which keys every table allows, which keys hold sub-tables) and Reader, the typed
/// access to one table that refuses unknown keys and names the key path, value and file line of every bad value.
/// Internal to scenes/ and the passes' scene bindings (physics/scene_binding.hpp).
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/error.hpp"
#include "scenes/scene_messages.hpp"

namespace sph::scene_detail {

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
    Distributed,
    Particles,
    VelocityPerturbation,
    VelocityField,
    EnergyDeposit,
    Pass,
    ArtificialViscosity,
    ArtificialHeat,
    ArtificialStress,
    ResidualStabilisation,
    Verification,
    Riemann,
    RiemannState,
    Health,
    Relaxation,
    Box,
    FaceVelocity,
    Annulus
};

inline constexpr std::string_view kGenerators[] = {"lattice", "random", "container"};
// boundary = true is "dynamic"; in BoundaryKind's order.
inline constexpr std::string_view kBoundaryKinds[] = {"none", "dynamic", "dummy", "repulsive", "mirror"};

/// The string under `key`, or `fallback` when absent or not a string (for choosing a schema before reading).
std::string_view stringAt(const toml::table& t, std::string_view key, std::string_view fallback);
/// A read-only view of a [[passes]] block's table: what a pass's scene binding (physics/scene_binding.hpp) may look at
/// before its Reader exists, to choose its keys or check the key that chooses them.
class PassTable {
public:
    PassTable(const toml::table& t, std::string_view path) : t_(t), path_(path) {}
    /// The block's path ("passes[k]"; empty where the keys are chosen without one).
    std::string_view path() const { return path_; }
    /// The string under `key`, or `fallback` when absent or not a string.
    std::string_view string(std::string_view key, std::string_view fallback) const {
        return stringAt(t_, key, fallback);
    }
    /// The node under `key` (nullptr when absent), for a message with its value and file line (lineOf, formatNode).
    const toml::node* node(std::string_view key) const { return t_.get(key); }

private:
    const toml::table& t_;
    std::string_view path_;
};
/// The keys of a [[passes]] block of the type it names (its pass's sceneKeys, scenes/pass_parsing.cpp).
std::vector<std::string_view> passKeys(const toml::table& t);
/// The keys a table of this kind allows (for a pass or a particle block, those of its type or generator).
std::vector<std::string_view> allowedKeys(Kind kind, const toml::table& t);
/// The kind of the table under `key` of a `parent` table (nullopt: the key holds a value). `array` is set when the
/// key holds an array of tables.
std::optional<Kind> childKind(Kind parent, std::string_view key, bool* array = nullptr);
/// Throws the message for an unknown key: where it is, the closest allowed key, the allowed keys.
[[noreturn]] void unknownKey(std::string_view key, const std::string& tablePath,
                             const std::vector<std::string_view>& allowed, const toml::table& t, Kind kind);
/// The array of tables under `key` ([[particles]], [[passes]]): present, not empty.
const toml::array& tableArray(const toml::table& root, std::string_view key, const char* what);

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
inline void positive(const Reader& r, std::string_view k, double v) {
    r.check(k, v > 0 && std::isfinite(v), "must be > 0 and finite");
}
inline void nonNegative(const Reader& r, std::string_view k, double v) {
    r.check(k, v >= 0 && std::isfinite(v), "must be >= 0 and finite");
}

} // namespace sph::scene_detail
