#include "engine/pipeline_plan.hpp"

#include <algorithm>
#include <type_traits>

#include "core/text.hpp"

#include "physics/fused_walks.hpp"

namespace sph {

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

// The first pass of type P after `m` whose passes between commute with it (they then run after the walk).
template <class P>
std::size_t trailingAfter(const std::vector<Pass>& passes, std::size_t m, std::vector<std::size_t>& between) {
    between.clear();
    for (std::size_t j = m + 1; j < passes.size(); ++j) {
        if (std::holds_alternative<P>(passes[j])) {
            for (std::size_t b : between)
                if (!commute(passes[b], passes[j])) return PlanStep::none;
            return j;
        }
        between.push_back(j);
    }
    return PlanStep::none;
}

// Whether the walk of this step can take its rows from the sorted cells (physics/walk.hpp, rowsFromCells).
bool rowsFromCells(const std::vector<Pass>& passes, const PlanStep& s, KernelType kernel, HSymmetrisation hsym) {
    bool cells = false;
    visitWalk(s.walk, [&]<class W>(std::type_identity<W>) {
        if constexpr (kWalksCells<W>) {
            const WalkParts<W> parts(passes, s.first, s.second, s.trailing);
            cells = W::rowsFromCells(parts.first, parts.second, kernel, hsym);
        }
    });
    return cells;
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
        if (fuse)
            forEachWalk([&]<class W>(std::type_identity<W>) { // the first walk that takes pass k
                if (step.fused() || !std::holds_alternative<typename W::First>(passes[k])) return;
                const std::size_t second = reachAcross<typename W::Second>(passes, k, between);
                if (second == PlanStep::none || !W::accepts(passes, k, second)) return;
                step.walk = walkIndex<W>();
                step.second = second;
                step.before = between;
                if constexpr (!std::is_same_v<typename W::Trailing, NoTrailing>) {
                    step.trailing = trailingAfter<typename W::Trailing>(passes, second, after);
                    if (step.trailing != PlanStep::none) step.after = after;
                }
            });
        for (std::size_t j : {step.first, step.second, step.trailing})
            if (j != PlanStep::none) planned[j] = true;
        for (const auto* list : {&step.before, &step.after})
            for (std::size_t j : *list)
                planned[j] = true;
        plan.steps.push_back(step);
    }
    // No stored list when the one walk takes its rows from the sorted cells and every other pass reads no neighbours.
    if (fuse && sortedCells) {
        std::size_t walks = 0, others = 0;
        bool cells = false;
        for (const auto& s : plan.steps) {
            for (const auto* list : {&s.before, &s.after})
                others += static_cast<std::size_t>(
                    std::ranges::count_if(*list, [&](std::size_t j) { return readsNeighbours(passes[j]); }));
            if (s.fused()) {
                ++walks;
                cells = rowsFromCells(passes, s, kernel, hsym);
            } else if (readsNeighbours(passes[s.first])) {
                ++others;
            }
        }
        plan.listFree = walks == 1 && others == 0 && cells;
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
        std::string line = s.before.empty() ? "" : "pass: " + names(s.before) + " (before the walk), then ";
        if (!s.fused()) {
            line += "pass: " + std::string(passName(passes[s.first]));
        } else {
            line += "walk: ";
            for (std::size_t j : {s.first, s.second, s.trailing})
                if (j != PlanStep::none) line += (j == s.first ? "" : " + ") + std::string(passName(passes[j]));
            visitWalk(s.walk, [&]<class W>(std::type_identity<W>) {
                const WalkParts<W> parts(passes, s.first, s.second, s.trailing);
                line += " (" + std::string(W::detail(parts.first, parts.second, kernel, hsym));
            });
            line += listFree ? ", rows straight from the sorted cells, no stored list)" : ")";
        }
        if (!s.after.empty()) line += ", then pass: " + names(s.after) + " (after the walk)";
        lines.push_back(line);
    }
    return lines;
}

} // namespace sph
