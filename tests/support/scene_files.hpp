#pragma once
// The shipped scene of a name ("dam_break_2d" or "dam_break_2d.toml"), wherever its group folder puts it under
// scenes/ (scenes/scene_catalogue.hpp): tests name scenes, not paths.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "scenes/scene_catalogue.hpp"

inline std::filesystem::path sceneFile(std::string_view name) {
    const std::filesystem::path dirs[] = {std::filesystem::path(SPH_SOURCE_DIR) / "scenes"};
    if (const auto s = sph::findScene(dirs, name)) return s->file;
    throw std::runtime_error("no shipped scene named '" + std::string(name) + "' under " + dirs[0].string());
}

// Every shipped scene file, by group then name (the catalogue's order); throws if the tree holds none.
inline std::vector<std::filesystem::path> shippedSceneFiles() {
    const std::filesystem::path dirs[] = {std::filesystem::path(SPH_SOURCE_DIR) / "scenes"};
    std::vector<std::filesystem::path> files;
    for (const auto& s : sph::findScenes(dirs))
        files.push_back(s.file);
    if (files.empty()) throw std::runtime_error("no shipped scenes under " + dirs[0].string());
    return files;
}
