#pragma once
/// @file
/// @brief `sph info`: what a scene holds and will cost, from the file alone (scenes/scene_estimate.hpp); with
/// `build`, the built simulation's figures too; with `passesToml`, only the scene's passes as TOML, every default
/// filled in (scenes/pass_writer.hpp). Prints on stdout.
#include <filesystem>

#include "scenes/scene.hpp"

namespace sph::app {

/// @return the exit code (0)
/// @throws BadInput for a scene that cannot be built (with `build`)
int infoCommand(const Scene& scene, const std::filesystem::path& file, bool build, bool passesToml = false);

} // namespace sph::app
