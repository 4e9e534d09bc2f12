#pragma once
/// @file
/// @brief The contract of a fused walk: several pair passes run in one traversal of the pairs, with the bits of the
/// passes run in turn (or, for a fast row kernel, their values to round-off, as its header states). The walks are
/// listed once, in physics/fused_walks.hpp; the pipeline plan (engine/pipeline_plan.cpp) finds them in a scene's
/// passes from these declarations alone, and the simulation runs them through them.
///
/// A walk W declares:
/// - `using First = P0; using Second = P1;`: the passes it runs together, P1 listed after P0. The passes listed between
///   them that commute with P0 (their declared fields, pipeline_plan.hpp's `commute`) run before the walk;
/// - `using Trailing = P2;` (or NoTrailing): a pass after P1 that joins the walk when every pass listed between them
///   commutes with it (they then run after the walk);
/// - `static bool accepts(const std::vector<Pass>& passes, std::size_t first, std::size_t second)`: any further
///   condition (the same pressure form, no other walk with a better claim);
/// - `template <int Dim, class Real> static void run(const P0&, const P1&, const P2* trailing, const PassContext&)`;
/// - `static std::string_view detail(const P0&, const P1&, KernelType, HSymmetrisation)`: how it runs, for `sph info`;
/// - `static WalkMemory memory(const P0&, const P1&, KernelType, HSymmetrisation)`: its arrays per particle (the
///   scene estimate);
/// - optionally, when it can take its rows straight from the sorted-cell search with no stored list:
///   `static bool rowsFromCells(const P0&, const P1&, KernelType, HSymmetrisation)` and
///   `template <int Dim, class Real> static std::size_t runOverCells(const P0&, const P1&, const P2*, const
///   PassContext&, const SortedCellSearch<Dim, Real>&, std::vector<std::size_t>* rowOffsets)` (the pairs visited).
#include <string_view>

namespace sph {

/// @brief The Trailing of a walk that takes no third pass.
struct NoTrailing {};

/// @brief The arrays of one value per particle a walk allocates: for one evaluation, and kept between evaluations.
struct WalkMemory {
    double perEvaluation = 0;
    double kept = 0;
};

} // namespace sph
