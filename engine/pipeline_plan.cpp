#include "engine/pipeline_plan.hpp"

#include "physics/common/force_bodies.hpp"
#include "physics/water/continuity_momentum.hpp"

namespace sph {

namespace {

template <class P>
const P* at(const std::vector<Pass>& passes, std::size_t k) {
    return k < passes.size() ? std::get_if<P>(&passes[k]) : nullptr;
}

} // namespace

PipelinePlan PipelinePlan::make(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym,
                                bool sortedCells, bool fuse) {
    PipelinePlan plan;
    for (std::size_t k = 0; k < passes.size(); ++k) {
        PlanStep step;
        step.first = k;
        if (fuse) {
            const auto* m = at<Momentum>(passes, k);
            const auto* e = at<Energy>(passes, k + 1);
            if (m && e && canFuse(*m, *e)) {
                step.kind = PlanStep::Kind::MomentumEnergy;
                step.second = k + 1;
                plan.steps.push_back(step);
                ++k;
                continue;
            }
            // continuity_density, then momentum directly or after an equation of state (which reads only density,
            // which continuity does not write, so it runs first); not when an energy pass follows the momentum (that
            // pair shares its own walk).
            if (at<ContinuityDensity>(passes, k)) {
                const std::size_t mk = at<EquationOfState>(passes, k + 1) ? k + 2 : k + 1;
                if (at<Momentum>(passes, mk) && !at<Energy>(passes, mk + 1)) {
                    step.kind = PlanStep::Kind::ContinuityMomentum;
                    step.eos = mk == k + 2 ? k + 1 : PlanStep::none;
                    step.second = mk;
                    // A density diffusion right after adds to the density rate continuity wrote: the same walk.
                    if (at<DensityDiffusion>(passes, mk + 1)) step.diffusion = mk + 1;
                    plan.steps.push_back(step);
                    k = step.diffusion != PlanStep::none ? step.diffusion : mk;
                    continue;
                }
            }
        }
        plan.steps.push_back(step);
    }
    // No stored list when the one walk is the only pair pass (besides it only equations of state, which read no
    // neighbours), on the fast kernel, and the search is sorted cells.
    if (fuse && sortedCells) {
        std::size_t walks = 0, others = 0;
        bool fast = false;
        for (const auto& s : plan.steps) {
            if (s.kind == PlanStep::Kind::ContinuityMomentum) {
                ++walks;
                fast = fastContinuityMomentum(std::get<ContinuityDensity>(passes[s.first]),
                                              std::get<Momentum>(passes[s.second]), kernel, hsym);
            } else if (!(s.kind == PlanStep::Kind::Single && at<EquationOfState>(passes, s.first))) {
                ++others;
            }
        }
        plan.listFree = walks == 1 && others == 0 && fast;
    }
    return plan;
}

std::vector<std::string> PipelinePlan::describe(const std::vector<Pass>& passes, KernelType kernel,
                                                HSymmetrisation hsym) const {
    std::vector<std::string> lines;
    for (const auto& s : steps) {
        const std::string first(passName(passes[s.first]));
        switch (s.kind) {
        case PlanStep::Kind::Single:
            lines.push_back("pass: " + first);
            break;
        case PlanStep::Kind::MomentumEnergy:
            lines.push_back("walk: momentum + energy (one walk over the pairs)");
            break;
        case PlanStep::Kind::ContinuityMomentum: {
            std::string line;
            if (s.eos != PlanStep::none) line = "pass: equation_of_state (before the walk), then ";
            line += "walk: continuity_density + momentum";
            if (s.diffusion != PlanStep::none) line += " + density_diffusion";
            const bool fast = fastContinuityMomentum(std::get<ContinuityDensity>(passes[s.first]),
                                                     std::get<Momentum>(passes[s.second]), kernel, hsym);
            line += fast ? " (vectorised row kernel" : " (generic pair loop";
            line += listFree ? ", rows straight from the sorted cells, no stored list)" : ")";
            lines.push_back(line);
            break;
        }
        }
    }
    return lines;
}

} // namespace sph
