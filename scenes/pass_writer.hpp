#pragma once
/// @file
/// @brief The inverse of the passes' parse: PassWriter, what a pass's scene binding writes its [[passes]] block with
/// (`static void toScene(const P&, scene_detail::PassWriter&)`, physics/scene_binding.hpp), and the [[passes]] array
/// of a scene written from its passes, generically through the Pass variant (passTables, passesAsToml).
/// Reading what is written gives back the same passes: doubles are kept exactly (formatNode writes the shortest text
/// that reads back to the same double).
#include <array>
#include <cstdint>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "physics/pass.hpp"

namespace sph::scene_detail {

/// Writes the keys of one [[passes]] block (or of a sub-table of one) into a TOML table it does not own.
class PassWriter {
public:
    /// `dimension`: the scene's, the length of the vectors a pass reads with Reader::optNumbers(k, dim).
    PassWriter(toml::table& t, int dimension) : t_(t), dimension_(dimension) {}

    int dimension() const { return dimension_; }
    const toml::table& table() const { return t_; }

    /// A floating-point value (written exactly: it reads back to the same double).
    void number(std::string_view k, double v) { t_.insert_or_assign(k, v); }
    /// An integer value (a count or an order, which the Reader accepts as a number too).
    void integer(std::string_view k, std::int64_t v) { t_.insert_or_assign(k, v); }
    void string(std::string_view k, std::string_view v) { t_.insert_or_assign(k, std::string(v)); }
    void boolean(std::string_view k, bool v) { t_.insert_or_assign(k, v); }
    /// An array of floating-point values.
    void vector(std::string_view k, std::span<const double> v) {
        toml::array a;
        for (const double x : v)
            a.push_back(x);
        t_.insert_or_assign(k, std::move(a));
    }
    /// The first dimension() components of a pass's 3-vector (a body_force: as many as the Reader reads).
    void dimVector(std::string_view k, const std::array<double, 3>& v) {
        vector(k, std::span<const double>(v).first(static_cast<std::size_t>(dimension_)));
    }
    /// An array of integers.
    void integers(std::string_view k, std::initializer_list<std::int64_t> v) {
        toml::array a;
        for (const std::int64_t x : v)
            a.push_back(x);
        t_.insert_or_assign(k, std::move(a));
    }
    /// An empty sub-table under `k` (artificial_viscosity, ...) and its writer.
    PassWriter sub(std::string_view k) {
        auto [it, inserted] = t_.insert_or_assign(k, toml::table{});
        return PassWriter(*it->second.as_table(), dimension_);
    }

private:
    toml::table& t_;
    int dimension_;
};

} // namespace sph::scene_detail

namespace sph {

/// The [[passes]] block of one pass: `type` (its name), then what its binding's toScene writes.
toml::table passTable(const Pass& pass, int dimension);
/// The [[passes]] array of a scene of that dimension whose passes are `passes`, in their order; fromScene reads each
/// block back into the same pass (operator==) in a scene with the same rest.
toml::array passTables(const std::vector<Pass>& passes, int dimension);
/// passTables as TOML text: one `[[passes]]` block each, its keys in the order of the format reference (`type`
/// first), sub-tables inline, every default filled in (what `sph info SCENE --passes-toml` prints).
std::string passesAsToml(const std::vector<Pass>& passes, int dimension);

} // namespace sph
