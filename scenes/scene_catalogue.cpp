/// @file
/// @brief The built-in scenes by name, in their group folders.
#include "scenes/scene_catalogue.hpp"

#include <algorithm>
#include <map>
#include <system_error>

#include "core/error.hpp"

namespace sph {
namespace {

std::size_t groupRank(std::string_view folder) {
    for (std::size_t k = 0; k < std::size(kSceneGroups); ++k)
        if (kSceneGroups[k].folder == folder) return k;
    return std::size(kSceneGroups);
}

// The scenes of one directory: its .toml files and those of its sub-folders (one level: a group is a folder).
std::vector<CatalogueEntry> scenesOf(const std::filesystem::path& dir) {
    std::vector<CatalogueEntry> out;
    std::error_code ec;
    auto add = [&](const std::filesystem::path& file, const std::string& group) {
        if (file.extension() != ".toml" || !std::filesystem::is_regular_file(file, ec)) return;
        out.push_back({file.stem().string(), group, file});
    };
    for (const auto& e : std::filesystem::directory_iterator(dir, ec)) {
        if (e.is_directory(ec)) {
            for (const auto& f : std::filesystem::directory_iterator(e.path(), ec))
                add(f.path(), e.path().filename().string());
        } else {
            add(e.path(), "");
        }
    }
    std::map<std::string, const CatalogueEntry*> seen;
    for (const auto& s : out) {
        const auto [it, fresh] = seen.emplace(s.name, &s);
        if (!fresh)
            throw InvalidArgument("scenes directory '" + dir.string() + "' holds two scenes named '" + s.name +
                                  "': " + it->second->file.string() + " and " + s.file.string() +
                                  "; a scene's name is its file's stem and must be unique across the groups");
    }
    return out;
}

} // namespace

std::vector<CatalogueEntry> findScenes(std::span<const std::filesystem::path> dirs) {
    std::vector<CatalogueEntry> all;
    for (const auto& dir : dirs)
        for (auto& s : scenesOf(dir))
            if (std::ranges::none_of(all, [&](const CatalogueEntry& e) { return e.name == s.name; }))
                all.push_back(std::move(s));
    std::ranges::sort(all, [](const CatalogueEntry& a, const CatalogueEntry& b) {
        const auto ra = groupRank(a.group), rb = groupRank(b.group);
        if (ra != rb) return ra < rb;
        if (a.group != b.group) return a.group < b.group;
        return a.name < b.name;
    });
    return all;
}

std::optional<CatalogueEntry> findScene(std::span<const std::filesystem::path> dirs, std::string_view name) {
    if (name.ends_with(".toml")) name.remove_suffix(5);
    for (const auto& s : findScenes(dirs))
        if (s.name == name) return s;
    return std::nullopt;
}

} // namespace sph
