#pragma once
/// @file
/// @brief The built-in scenes: `.toml` files in group folders under a scenes directory (scenes/gas/sod_gradh.toml is
/// the scene `sod_gradh` of the group `gas`), found by name. A scene's name is its file's stem, unique across groups.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

/// @brief One scene file of a scenes directory.
struct CatalogueEntry {
    std::string name;           ///< the file's stem: what `sph run NAME` takes
    std::string group;          ///< its folder under the scenes directory ("" for a file at the top)
    std::filesystem::path file; ///< the .toml file
};

/// @brief The groups in the order `sph list` shows them, each with its title. A folder not listed here comes after
/// them, titled by its name.
struct SceneGroup {
    std::string_view folder;
    std::string_view title;
};
inline constexpr SceneGroup kSceneGroups[] = {
    {"water", "Water: free surfaces and vortices"},
    {"walls", "Wall-bounded flows: tanks, channels, cavities"},
    {"gas", "Gas dynamics: shock tubes, blasts"},
    {"lecture", "The lecture's examples (Liu & Liu 2003)"},
    {"failures", "Failure gallery: methods shown failing where SPH is known to fail (each asserted by a test)"},
};

/// @brief Every scene of the directories, sorted by group (kSceneGroups' order) then name; a name found in an earlier
/// directory hides the same name in a later one. Directories that do not exist are skipped.
/// @throws InvalidArgument when one directory holds two scenes of the same name (in two groups).
std::vector<CatalogueEntry> findScenes(std::span<const std::filesystem::path> dirs);

/// @brief The scene of that name (a stem, or a stem with ".toml"), or nullopt.
std::optional<CatalogueEntry> findScene(std::span<const std::filesystem::path> dirs, std::string_view name);

} // namespace sph
