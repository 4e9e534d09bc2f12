#pragma once
/// @file
/// @brief What a pass's scene binding is declared with: forward declarations only (no TOML in the pass headers).
///
/// A pass's scene binding turns a [[passes]] block of its type into the pass. It is declared on the pass struct,
/// beside `name`, and defined in the pass's own `<header>_scene.cpp` (the one file of the pass that knows the scene
/// format, so the physics .cpp files compile without it); scenes/ reaches it through the Pass variant only:
/// - `static SceneKeys sceneKeys(const scene_detail::PassTable&)`: the keys the block allows, in the order of the
///   format reference (scenes/README.md);
/// - `static P fromScene(const scene_detail::Reader&, scene_detail::Spec&)`: the parse, with its defaults, ranges and
///   messages (the Reader names the key path, value and file line of a bad value);
/// - `static void toScene(const P&, scene_detail::PassWriter&)`: the inverse of fromScene (scenes/pass_writer.hpp):
///   every key fromScene reads, with the pass's values, so that fromScene on the block gives back the same pass
///   (`type` is written by the caller, passTables). A value fromScene does not read from the block (one completeScene
///   takes from the rest of the scene) is not written; a key whose value was "auto" is written as the resolved number;
/// - `void completeScene(scene_detail::Spec&, std::size_t index)`, only on a pass that takes something from the rest
///   of the scene or has rules against the other passes: called in the passes' order once every block is read.
/// Optional traits the scene checks read: `static constexpr std::string_view wallBoundary` (the blocks with that
/// boundary need a pass of this type, with the reason `wallBoundaryNeed`), `static constexpr bool sceneMomentum` (the
/// momentum pass of the order rules), and for a key that chooses the others (equation_of_state's eos)
/// `static void checkSceneChoice(const scene_detail::PassTable&)` and `static std::string sceneChoice(...)`.
#include <string_view>
#include <vector>

namespace sph::scene_detail {
class Reader;
class PassTable;
class PassWriter;
struct Spec;
} // namespace sph::scene_detail

namespace sph {
/// The keys a [[passes]] block of one type allows.
using SceneKeys = std::vector<std::string_view>;
} // namespace sph
