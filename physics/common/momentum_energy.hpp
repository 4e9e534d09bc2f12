#pragma once
/// @file
/// @brief Momentum and energy in one walk over the pairs (the gas pipelines): the pair bodies of force_bodies.hpp
/// run together, bit-identical to the two passes run in turn; the textbook scheme's options at compile time.
#include <cstddef>
#include <string_view>
#include <vector>

#include "physics/common/energy.hpp"
#include "physics/common/momentum.hpp"
#include "physics/pass.hpp"
#include "physics/pass_context.hpp"
#include "physics/walk.hpp"

namespace sph {

/// @brief True when the two passes can share one loop (the same pressure form, so the same factors).
inline bool canFuse(const Momentum& m, const Energy& e) {
    return m.form == e.form;
}

/// @brief Runs a momentum and an energy pass in one loop; the result is bit-identical to running them in turn.
/// @throws InvalidArgument unless canFuse(m, e)
template <int Dim, class Real>
void runMomentumAndEnergy(const Momentum& m, const Energy& e, const PassContext<Dim, Real>& ctx);

/// @brief The walk of a momentum pass and an energy pass of the same pressure form (physics/walk.hpp).
struct MomentumEnergyWalk {
    using First = Momentum;
    using Second = Energy;
    using Trailing = NoTrailing;

    static bool accepts(const std::vector<Pass>& passes, std::size_t first, std::size_t second) {
        return canFuse(std::get<Momentum>(passes[first]), std::get<Energy>(passes[second]));
    }
    template <int Dim, class Real>
    static void run(const Momentum& m, const Energy& e, const NoTrailing*, const PassContext<Dim, Real>& ctx) {
        runMomentumAndEnergy(m, e, ctx);
    }
    static std::string_view detail(const Momentum&, const Energy&, KernelType, HSymmetrisation) {
        return "one walk over the pairs";
    }
    static WalkMemory memory(const Momentum&, const Energy&, KernelType, HSymmetrisation) { return {}; }
};

} // namespace sph
