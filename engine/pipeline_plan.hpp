#pragma once
/// @file
/// @brief How the engine runs a scene's passes, decided once at construction (Simulation's constructor): which
/// consecutive pair passes share one walk over the neighbours, and whether that walk can take its rows straight from
/// the sorted-cell search with no stored list. evaluate() executes the plan and no longer inspects the pass list.
///
/// Walks shared today (each bit-identical to the passes run in turn on the generic path; the fast row kernel of
/// physics/water/continuity_momentum.hpp agrees with them to round-off):
/// - momentum followed by energy of the same pressure form (force_bodies.hpp, runMomentumAndEnergy);
/// - continuity_density then momentum (not followed by energy), with a density_diffusion after it in the same walk
///   (the water pipelines);
/// - list-free: the pipeline is that walk and equations of state only (they read no neighbours), on the fast kernel
///   and a sorted-cell search.
/// The passes listed between the parts of a walk do not prevent it when the passes' declared fields show that the
/// order does not matter (`commute`: neither writes a field the other reads or writes): those between the first part
/// and the second run before the walk (an equation of state, a wall pressure between continuity and momentum), those
/// between momentum and a density diffusion after it. So the plan follows from what the passes read and write, not
/// from the order a scene happens to list them in, and the results are those of the listed order, bit for bit.
#include <cstddef>
#include <string>
#include <vector>

#include "physics/pass.hpp"

namespace sph {

struct PlanStep {
    enum class Kind {
        Single,             ///< pass `first` on its own
        MomentumEnergy,     ///< momentum `first` and energy `second` in one walk
        ContinuityMomentum, ///< continuity `first`, momentum `second`, [diffusion `diffusion`]
    };
    static constexpr std::size_t none = static_cast<std::size_t>(-1);
    Kind kind = Kind::Single;
    std::size_t first = 0, second = none, diffusion = none;
    std::vector<std::size_t> before; ///< passes listed inside the walk that run (in their order) before it
    std::vector<std::size_t> after;  ///< passes listed inside the walk that run (in their order) after it
};

/// @brief True when neither pass writes a field the other reads or writes (their declared fields): the two give the
/// same bits in either order.
bool commute(const Pass& a, const Pass& b);

struct PipelinePlan {
    std::vector<PlanStep> steps;
    bool listFree = false; ///< one ContinuityMomentum step and equations of state only, fast kernel, sorted cells

    /// @brief The plan for these passes. fuse = false (SimulationSetup::fusePasses): every pass on its own.
    static PipelinePlan make(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym, bool sortedCells,
                             bool fuse);
    /// @brief One line per walk or pass, e.g. "walk: continuity_density + momentum + density_diffusion (fast row
    /// kernel)", for `sph info`.
    std::vector<std::string> describe(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym) const;
};

} // namespace sph
