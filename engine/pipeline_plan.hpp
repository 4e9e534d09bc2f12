#pragma once
/// @file
/// @brief How the engine runs a scene's passes, decided once at construction (Simulation's constructor): which
/// consecutive pair passes share one walk over the neighbours, and whether that walk can take its rows straight from
/// the sorted-cell search with no stored list. evaluate() executes the plan and no longer inspects the pass list.
///
/// The walks are those of physics/fused_walks.hpp, found from what each declares (physics/walk.hpp): at a pass of a
/// walk's First type, the next pass of its Second type, when every pass listed between them commutes with the first
/// (`commute`: neither writes a field the other reads or writes) and the walk accepts the pair; then its Trailing pass,
/// when every pass listed between commutes with it. The passes between the first part and the second run before the
/// walk (an equation of state, a wall pressure between continuity and momentum), those between the second and the
/// trailing pass after it. So the plan follows from what the passes read and write, not from the order a scene happens
/// to list them in, and the results are those of the listed order, bit for bit. No pass type is named here.
///
/// List-free: the pipeline is one walk that can take its rows from the sorted cells (the fast continuity + momentum
/// kernel) and passes that read no neighbours (equations of state), on a sorted-cell search.
#include <cstddef>
#include <string>
#include <vector>

#include "physics/pass.hpp"

namespace sph {

struct PlanStep {
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    std::size_t walk = none; ///< the walk's index in FusedWalks, or none: pass `first` on its own
    std::size_t first = 0, second = none, trailing = none; ///< the walk's parts (indices into the passes)
    std::vector<std::size_t> before; ///< passes listed inside the walk that run (in their order) before it
    std::vector<std::size_t> after;  ///< passes listed inside the walk that run (in their order) after it

    bool fused() const { return walk != none; }
};

/// @brief True when neither pass writes a field the other reads or writes (their declared fields): the two give the
/// same bits in either order.
bool commute(const Pass& a, const Pass& b);

struct PipelinePlan {
    std::vector<PlanStep> steps;
    bool listFree = false; ///< one walk with rows from the cells, and passes that read no neighbours (sorted cells)

    /// @brief The plan for these passes. fuse = false (SimulationSetup::fusePasses): every pass on its own.
    static PipelinePlan make(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym, bool sortedCells,
                             bool fuse);
    /// @brief One line per walk or pass, e.g. "walk: continuity_density + momentum + density_diffusion (fast row
    /// kernel)", for `sph info`.
    std::vector<std::string> describe(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym) const;
};

} // namespace sph
