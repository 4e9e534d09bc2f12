/// @file
/// @brief The [[passes]] array of a scene written from its passes (scenes/pass_writer.hpp).
#include "scenes/pass_writer.hpp"

#include <algorithm>
#include <variant>

#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"

namespace sph {

using namespace scene_detail;

toml::table passTable(const Pass& pass, int dimension) {
    toml::table t;
    PassWriter w(t, dimension);
    std::visit(
        [&]<class P>(const P& p) {
            w.string("type", P::name);
            P::toScene(p, w);
        },
        pass);
    return t;
}

toml::array passTables(const std::vector<Pass>& passes, int dimension) {
    toml::array a;
    for (const Pass& p : passes)
        a.push_back(passTable(p, dimension));
    return a;
}

std::string passesAsToml(const std::vector<Pass>& passes, int dimension) {
    std::string out;
    for (const Pass& p : passes) {
        const toml::table t = passTable(p, dimension);
        // The keys in the format reference's order (the pass's sceneKeys), then any other (none, while toScene
        // writes only keys it may: tests/scenes/pass_round_trip_test.cpp).
        std::vector<std::string_view> order = passKeys(t);
        for (auto&& [k, v] : t)
            if (std::ranges::find(order, k.str()) == order.end()) order.push_back(k.str());
        out += out.empty() ? "[[passes]]\n" : "\n[[passes]]\n";
        for (const std::string_view k : order)
            if (const toml::node* v = t.get(k)) out += formatKey(k) + " = " + formatNode(*v) + "\n";
    }
    return out;
}

} // namespace sph
