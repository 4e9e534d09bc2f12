#include "engine/pipeline_plan.hpp"

#include <algorithm>

#include "core/text.hpp"

#include "physics/common/force_bodies.hpp"
#include "physics/water/continuity_momentum.hpp"

namespace sph {

namespace {

template <class P>
const P* at(const std::vector<Pass>& passes, std::size_t k) {
    return k < passes.size() ? std::get_if<P>(&passes[k]) : nullptr;
}

} // namespace

bool commute(const Pass& a, const Pass& b) {
    const auto fa = std::visit([](const auto& p) { return p.fields(); }, a);
    const auto fb = std::visit([](const auto& p) { return p.fields(); }, b);
    for (const FieldUse& x : fa)
        for (const FieldUse& y : fb)
            if (x.name == y.name && (x.written || y.written)) return false;
    return true;
}

namespace {

// The passes after `k` up to the first of type P, when every one between commutes with passes[k] (so it may run
// before it); fills `between` and returns the index of the P, or PlanStep::none.
template <class P>
std::size_t reachAcross(const std::vector<Pass>& passes, std::size_t k, std::vector<std::size_t>& between) {
    between.clear();
    for (std::size_t j = k + 1; j < passes.size(); ++j) {
        if (std::holds_alternative<P>(passes[j])) return j;
        if (!commute(passes[j], passes[k])) return PlanStep::none;
        between.push_back(j);
    }
    return PlanStep::none;
}

// The first density_diffusion after `m` whose passes between commute with it (they then run after the walk).
std::size_t diffusionAfter(const std::vector<Pass>& passes, std::size_t m, std::vector<std::size_t>& between) {
    between.clear();
    for (std::size_t j = m + 1; j < passes.size(); ++j) {
        if (std::holds_alternative<DensityDiffusion>(passes[j])) {
            for (std::size_t b : between)
                if (!commute(passes[b], passes[j])) return PlanStep::none;
            return j;
        }
        between.push_back(j);
    }
    return PlanStep::none;
}

} // namespace

PipelinePlan PipelinePlan::make(const std::vector<Pass>& passes, KernelType kernel, HSymmetrisation hsym,
                                bool sortedCells, bool fuse) {
    PipelinePlan plan;
    std::vector<bool> planned(passes.size(), false);
    std::vector<std::size_t> between, after;
    for (std::size_t k = 0; k < passes.size(); ++k) {
        if (planned[k]) continue;
        PlanStep step;
        step.first = k;
        if (fuse) {
            if (const auto* m = at<Momentum>(passes, k)) {
                const std::size_t e = reachAcross<Energy>(passes, k, between);
                if (e != PlanStep::none && canFuse(*m, std::get<Energy>(passes[e]))) {
                    step.kind = PlanStep::Kind::MomentumEnergy;
                    step.second = e;
                    step.before = between;
                }
            }
            // continuity_density, then momentum (the passes between run first when they commute with continuity:
            // an equation of state reads only density, which continuity does not write); not when an energy pass
            // follows the momentum (that pair shares its own walk).
            if (at<ContinuityDensity>(passes, k)) {
                const std::size_t mk = reachAcross<Momentum>(passes, k, between);
                if (mk != PlanStep::none && !at<Energy>(passes, mk + 1)) {
                    step.kind = PlanStep::Kind::ContinuityMomentum;
                    step.second = mk;
                    step.before = between;
                    // A density diffusion after it adds to the density rate continuity wrote: the same walk.
                    step.diffusion = diffusionAfter(passes, mk, after);
                    if (step.diffusion != PlanStep::none) step.after = after;
                }
            }
        }
        for (std::size_t j : {step.first, step.second, step.diffusion})
            if (j != PlanStep::none) planned[j] = true;
        for (const auto* list : {&step.before, &step.after})
            for (std::size_t j : *list)
                planned[j] = true;
        plan.steps.push_back(step);
    }
    // No stored list when the one walk is the only pair pass (besides it only equations of state, which read no
    // neighbours), on the fast kernel, and the search is sorted cells.
    if (fuse && sortedCells) {
        std::size_t walks = 0, others = 0;
        bool fast = false;
        auto perParticle = [&](std::size_t j) { return at<EquationOfState>(passes, j) != nullptr; };
        for (const auto& s : plan.steps) {
            if (s.kind == PlanStep::Kind::ContinuityMomentum) {
                ++walks;
                fast = fastContinuityMomentum(std::get<ContinuityDensity>(passes[s.first]),
                                              std::get<Momentum>(passes[s.second]), kernel, hsym);
                for (const auto* list : {&s.before, &s.after})
                    others += static_cast<std::size_t>(
                        std::ranges::count_if(*list, [&](std::size_t j) { return !perParticle(j); }));
            } else if (!(s.kind == PlanStep::Kind::Single && perParticle(s.first))) {
                ++others;
            }
        }
        plan.listFree = walks == 1 && others == 0 && fast;
    }
    return plan;
}

std::vector<std::string> PipelinePlan::describe(const std::vector<Pass>& passes, KernelType kernel,
                                                HSymmetrisation hsym) const {
    auto names = [&](const std::vector<std::size_t>& list) {
        std::vector<std::string_view> n;
        for (std::size_t j : list)
            n.push_back(passName(passes[j]));
        return join(n);
    };
    std::vector<std::string> lines;
    for (const auto& s : steps) {
        const std::string first(passName(passes[s.first]));
        std::string line = s.before.empty() ? "" : "pass: " + names(s.before) + " (before the walk), then ";
        switch (s.kind) {
        case PlanStep::Kind::Single:
            line += "pass: " + first;
            break;
        case PlanStep::Kind::MomentumEnergy:
            line += "walk: momentum + energy (one walk over the pairs)";
            break;
        case PlanStep::Kind::ContinuityMomentum: {
            line += "walk: continuity_density + momentum";
            if (s.diffusion != PlanStep::none) line += " + density_diffusion";
            const bool fast = fastContinuityMomentum(std::get<ContinuityDensity>(passes[s.first]),
                                                     std::get<Momentum>(passes[s.second]), kernel, hsym);
            line += fast ? " (vectorised row kernel" : " (generic pair loop";
            line += listFree ? ", rows straight from the sorted cells, no stored list)" : ")";
            break;
        }
        }
        if (!s.after.empty()) line += ", then pass: " + names(s.after) + " (after the walk)";
        lines.push_back(line);
    }
    return lines;
}

} // namespace sph
