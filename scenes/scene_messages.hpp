#pragma once
/// @file
/// @brief The scene parser's messages: how values, keys and paths are written back to the user (the TOML they would
/// type), the "did you mean" hint, and the "file:LINE: " a message starts with. Internal to scenes/.
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "core/text.hpp"

namespace sph::scene_detail {

/// A TOML basic string, quoted and escaped.
std::string quoteString(std::string_view text);
/// A key as TOML writes it: bare when it can be, else quoted.
std::string formatKey(std::string_view key);
/// A value as TOML text (arrays and tables inline).
std::string formatNode(const toml::node& node);
/// "a string", "an integer", "a table", ... for "expected X, got Y".
std::string typeName(const toml::node& node);
/// "parent.key" ("key" at the top level).
std::string joinKey(const std::string& parent, std::string_view key);
/// "parent[i]".
std::string joinIndex(const std::string& parent, std::size_t i);
/// "'a', 'b' or 'c'".
std::string joinNames(const std::vector<std::string_view>& names);
/// "; did you mean 'x'?" for the closest allowed name (a small edit or a prefix), else "".
std::string suggestion(std::string_view given, const std::vector<std::string_view>& allowed);
/// "line N: " for a node read from the file (loadScene turns it into "file:N: "); "" for one set by --set.
std::string lineOf(const toml::node* n);
/// "file:LINE: " of a node read from a scene file, for the messages of buildSetup (after loadScene); "" for --set.
std::string fileLineOf(const toml::node* n);
/// Where a table sits, for messages: "at the top level", "in [scene]", "in passes[2]".
std::string where(const std::string& path);

} // namespace sph::scene_detail
