/// @file
/// @brief The live fields of a pipeline (engine/live_fields.hpp), as the Simulation's constructor allocates them.
#include "engine/live_fields.hpp"

#include <algorithm>

namespace sph {

std::vector<LiveField> liveFieldsOf(const std::vector<LiveField>& initial, const std::vector<Pass>& passes) {
    std::vector<LiveField> live = initial;
    auto add = [&](std::string_view name, FieldKind kind) {
        if (std::ranges::none_of(live, [&](const LiveField& f) { return f.name == name; }))
            live.push_back({std::string(name), kind});
    };
    add(field::velocity, FieldKind::Vector);
    std::vector<Pass> configured = passes; // as the constructor: what a pass takes from the others
    configurePasses(configured);
    for (const Pass& pass : configured)
        std::visit(
            [&](const auto& p) {
                for (const auto& u : p.fields())
                    add(u.name, u.kind);
            },
            pass);
    return live;
}

int componentsOf(const std::vector<LiveField>& fields, int dim) {
    int n = 0;
    for (const auto& f : fields)
        n += componentCount(f.kind, dim);
    return n;
}

} // namespace sph
