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
    // Dummy walls write the ghost velocity whenever a momentum pass has Morris's viscous term (as the constructor).
    const bool morris = std::ranges::any_of(passes, [](const Pass& q) {
        const auto* m = std::get_if<Momentum>(&q);
        return m && m->viscosity > 0 && m->viscousForm == ViscousForm::Morris;
    });
    for (Pass pass : passes) {
        if (auto* w = std::get_if<WallPressure>(&pass)) w->viscous = w->viscous || morris;
        std::visit(
            [&](const auto& p) {
                for (const auto& u : p.fields())
                    add(u.name, u.kind);
            },
            pass);
    }
    return live;
}

int componentsOf(const std::vector<LiveField>& fields, int dim) {
    int n = 0;
    for (const auto& f : fields)
        n += componentCount(f.kind, dim);
    return n;
}

} // namespace sph
