/// @file
/// @brief The built-in scenes: lookup and `sph list`.
#include "apps/scene_lookup.hpp"

#include <algorithm>
#include <cstdio>
#include <system_error>

#include "apps/command.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"

namespace fs = std::filesystem;

namespace sph::app {

namespace {

/// Every built-in scene, by group then name (scenes/scene_catalogue.hpp), the first directory winning.
std::vector<CatalogueEntry> builtinScenes() {
    return findScenes(builtinDirs());
}

} // namespace

std::vector<fs::path> builtinDirs() {
    std::vector<fs::path> dirs;
#ifdef SPH_SCENES_DIR
    dirs.emplace_back(SPH_SCENES_DIR);
#endif
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "scenes");
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "sph" / "scenes"); // cmake --install
    std::vector<fs::path> existing;
    for (const auto& d : dirs)
        if (fs::is_directory(d, ec) && std::ranges::find(existing, d) == existing.end()) existing.push_back(d);
    return existing;
}

fs::path resolveScene(const std::string& arg) {
    const fs::path p(arg);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
    const auto builtins = builtinScenes();
    if (p.parent_path().empty()) {
        const std::string stem = p.extension() == ".toml" ? p.stem().string() : arg;
        for (const auto& s : builtins)
            if (s.name == stem) return s.file;
    }
    std::string names;
    for (const auto& s : builtins)
        names += (names.empty() ? "" : ", ") + s.name;
    throw BadInput("no scene file '" + arg + "' and no built-in scene of that name (built-in: " +
                   (names.empty() ? "none found" : names) + "; see `sph list`)");
}

int listScenes() {
    const auto scenes = builtinScenes();
    if (scenes.empty()) {
        std::fprintf(stderr, "sph: no built-in scenes found (looked in:");
        for (const auto& d : builtinDirs())
            std::fprintf(stderr, " %s", d.string().c_str());
        std::fprintf(stderr, ")\n");
        return 0;
    }
    std::size_t width = 0;
    for (const auto& s : scenes)
        width = std::max(width, s.name.size());
    const std::string* group = nullptr;
    for (const auto& s : scenes) {
        if (!group || *group != s.group) { // a heading per group folder
            std::string title = s.group.empty() ? "Other scenes" : s.group;
            for (const auto& g : kSceneGroups)
                if (g.folder == s.group) title = std::string(g.title);
            std::printf("%s%s (scenes/%s)\n", group ? "\n" : "", title.c_str(), s.group.c_str());
            group = &s.group;
        }
        std::string description;
        try {
            description = loadScene(s.file).description;
        } catch (const std::exception& e) {
            description = std::string("(invalid: ") + e.what() + ")";
        }
        std::printf("  %-*s  %s\n", static_cast<int>(width), s.name.c_str(), description.c_str());
    }
    return 0;
}

} // namespace sph::app
