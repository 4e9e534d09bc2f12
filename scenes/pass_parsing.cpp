/// @file
/// @brief The [[passes]] blocks, generically: each is read by the scene binding of the pass its type names
/// (physics/scene_binding.hpp: its keys, its parse, its rules against the rest of the scene), found through the Pass
/// variant; and the rules no one pass owns (a wall block needs the pass that acts through it).
#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>

#include "core/error.hpp"
#include "scenes/pass_parsing_helpers.hpp"
#include "scenes/scene_messages.hpp"
#include "scenes/scene_reader.hpp"
#include "scenes/scene_spec.hpp"

namespace sph::scene_detail {

std::vector<std::string_view> passKeys(const toml::table& t) {
    SceneKeys keys{"type"}; // an unknown or missing type: parsePass reports it
    const PassTable table(t, "");
    visitPassType(stringAt(t, "type", ""), [&]<class P>(std::type_identity<P>) { keys = P::sceneKeys(table); });
    return keys;
}

namespace {

Pass parsePass(const toml::table& t, const std::string& path, Spec& s) {
    const toml::node* typeNode = t.get("type");
    const std::vector<std::string_view> types(kPassNames.begin(), kPassNames.end());
    if (!typeNode)
        throw InvalidArgument(lineOf(&t) + "missing required key '" + path + ".type' (one of " + joinNames(types) +
                              ")");
    if (!typeNode->as_string())
        throw InvalidArgument(lineOf(typeNode) + path + ".type = " + formatNode(*typeNode) +
                              ": expected a string, one of " + joinNames(types));
    const std::string type = typeNode->as_string()->get();
    if (std::ranges::find(types, type) == types.end())
        throw InvalidArgument(lineOf(typeNode) + path + ".type = \"" + type + "\": must be one of " + joinNames(types) +
                              suggestion(type, types));
    const PassTable table(t, path);
    visitPassType(type, [&]<class P>(std::type_identity<P>) { // a key that decides the allowed keys: before them
        if constexpr (requires { P::checkSceneChoice(table); }) P::checkSceneChoice(table);
    });
    const Reader r(t, path, Kind::Pass);
    std::optional<Pass> pass;
    visitPassType(type, [&]<class P>(std::type_identity<P>) { pass = P::fromScene(r, s); });
    if (!pass) // unreachable while the names above come from Pass: no default pass
        throw InvalidState(lineOf(typeNode) + path + ".type = \"" + type + "\": no pass of that name (one of " +
                           joinNames(types) + ")");
    return std::move(*pass);
}

// A pass declaring `wallBoundary`: the blocks with that boundary act through it, so they need one.
template <class P>
void checkWallBoundary(const Spec& s) {
    if constexpr (requires { P::wallBoundary; }) {
        const BoundaryKind k = boundaryKind(P::wallBoundary);
        if (!hasBoundary(s, k)) return;
        if (!std::ranges::any_of(s.passes, [](const Pass& q) { return std::holds_alternative<P>(q); }))
            throw InvalidArgument(firstBlock(s, k).path + ".boundary = \"" + std::string(P::wallBoundary) +
                                  "\": " + std::string(P::wallBoundaryNeed) + "; add a pass with type = \"" +
                                  std::string(P::name) + "\"");
    }
}

} // namespace

void parsePasses(const toml::table& root, Spec& s) {
    const toml::array& a = tableArray(root, "passes", "the physics, run in order each evaluation");
    for (std::size_t k = 0; k < a.size(); ++k)
        s.passes.push_back(parsePass(*a[k].as_table(), joinIndex("passes", k), s));
}

// What the passes take from the rest of the scene and their rules against it (each pass's completeScene, in the
// passes' order), then the wall blocks' need of their passes (in the variant's order).
void completePasses(Spec& s) {
    for (std::size_t k = 0; k < s.passes.size(); ++k)
        std::visit(
            [&](auto& p) {
                if constexpr (requires { p.completeScene(s, k); }) p.completeScene(s, k);
            },
            s.passes[k]);
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (checkWallBoundary<std::variant_alternative_t<I, Pass>>(s), ...);
    }
    (std::make_index_sequence<std::variant_size_v<Pass>>{});
}

} // namespace sph::scene_detail
