#pragma once
/// @file
/// @brief The built-in scenes of the `sph` command: where they are looked for, a scene argument resolved to a file,
/// and `sph list`.
#include <filesystem>
#include <string>
#include <vector>

namespace sph::app {

/// The directories holding built-in scenes, existing ones only: this source tree's scenes/ (SPH_SCENES_DIR), then
/// <exe dir>/../scenes and <exe dir>/../share/sph/scenes (an installed tree).
std::vector<std::filesystem::path> builtinDirs();
/// A scene file, or the name of a built-in scene, as a file.
/// @throws BadInput naming the built-in scenes
std::filesystem::path resolveScene(const std::string& arg);
/// `sph list`: the built-in scenes group by group with their descriptions, on stdout.
int listScenes();

} // namespace sph::app
