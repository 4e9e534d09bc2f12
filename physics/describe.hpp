#pragma once
/// @file
/// @brief Pieces of the passes' describe(): their parameters as one line of text (what `sph info` prints).
#include <array>
#include <optional>
#include <string>

#include "core/text.hpp"
#include "physics/common/artificial_viscosity.hpp"

namespace sph {

/// "true" or "false".
std::string describeFlag(bool v);
/// "[x, y, z]".
std::string describeVector(const std::array<double, 3>& v);
/// ", artificial viscosity alpha=A beta=B eta=E", or "" without one.
std::string describeViscosity(const std::optional<ArtificialViscosity>& av);

} // namespace sph
