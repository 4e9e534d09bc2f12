// BM_Scene/<name>: a shipped scene file (scenes/<name>.toml), unchanged but for its size where stated and the number of
// steps (one step per iteration after two warm-up steps), through the same loadScene / buildSetup / Simulation as
// `sph run`: what a user runs is what this measures. Reports particle-steps/s (every particle, fixed walls included),
// pairs/s (Simulation::pairCount per evaluation: the ordered pairs of the rows the walks compute) and the
// neighbours per particle. With SPH_BENCH_SMALL=1 (CI's smoke run) the large scenes run coarser.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;

bool small() {
    const char* s = std::getenv("SPH_BENCH_SMALL");
    return s && std::string(s) == "1";
}

template <int Dim>
void runScene(benchmark::State& state, const Scene& scene, bool everyThread) {
    auto setup = buildSetup<Dim>(scene);
    if (everyThread) setup.serialBelowPairs = 0; // the small-scene rule off: every thread on every step
    Simulation<Dim> sim(std::move(setup));
    for (int k = 0; k < 2; ++k)
        sim.step(); // warm-up: buffers reach their size, pages are touched
    double pairs = 0;
    for (auto _ : state) {
        const auto e = sim.evaluations();
        sim.step();
        pairs += double(sim.pairCount()) * double(sim.evaluations() - e);
    }
    const double n = double(sim.particles().size()), steps = double(state.iterations());
    state.counters["particle-steps/s"] = benchmark::Counter(n * steps, benchmark::Counter::kIsRate);
    state.counters["pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
    state.counters["pairs/step"] = pairs / steps;
    state.counters["nb/particle"] = double(sim.pairCount()) / n;
    state.counters["particles"] = n;
    state.counters["threads"] = sim.stepThreads();
}

void sceneBenchmark(benchmark::State& state, const std::string& name, std::vector<std::string> sets,
                    bool everyThread = false) {
    const Scene scene = loadScene(sceneFile(name), sets);
    switch (scene.dimension) {
    case 1:
        return runScene<1>(state, scene, everyThread);
    case 2:
        return runScene<2>(state, scene, everyThread);
    default:
        return runScene<3>(state, scene, everyThread);
    }
}

std::vector<std::string> spacing(int blocks, const std::string& value) {
    std::vector<std::string> sets;
    for (int b = 0; b < blocks; ++b)
        sets.push_back("particles." + std::to_string(b) + ".spacing=" + value);
    return sets;
}

// The scenes of the performance table (docs/performance.md), each as shipped unless a size is named.
const int registered = [] {
    const bool s = small();
    struct Case {
        std::string label, scene;
        std::vector<std::string> sets;
    };
    std::vector<Case> cases = {
        {"dam_break_2d", "dam_break_2d", {}},
        // a / 60 (432,000 water + 482,706 wall particles); a / 20 (as shipped) in the smoke run
        {s ? "dam_break_3d" : "dam_break_3d_a60", "dam_break_3d",
         s ? std::vector<std::string>{} : spacing(2, "0.0009525")},
        {"hydrostatic_tank_3d", "hydrostatic_tank_3d", {}},
        {"hydrostatic_tank_2d", "hydrostatic_tank_2d", {}},
        {"poiseuille_2d", "poiseuille_2d", {}},
        {"shock_tube_liu", "shock_tube_liu", {}},
        {"taylor_green", "taylor_green", {}},
        {"cavity_re100", "cavity_re100", {}},
        {"sod_gradh", "sod_gradh", {}},
        // 100^3 (the gas benchmark of other codes); 16^3 in the smoke run
        {s ? "sedov_3d_16" : "sedov_3d_100",
         "sedov_3d",
         {"particles.0.spacing=" + std::to_string(s ? 1.0 / 16 : 0.01),
          "particles.0.energy_deposit.radius=" + std::to_string(s ? 1.92 / 16 : 0.0192)}},
    };
    for (auto& c : cases)
        benchmark::RegisterBenchmark(("BM_Scene/" + c.label).c_str(),
                                     [c](benchmark::State& state) { sceneBenchmark(state, c.scene, c.sets); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    // The evidence for SimulationSetup::serialBelowPairs: small scenes with the rule (BM_Scene above, or with
    // --threads 1) against every thread on every step (BM_SceneEveryThread). Sizes by their pairs per evaluation.
    const std::vector<Case> small = {
        {"shock_tube_liu", "shock_tube_liu", {}},
        {"sod_gradh", "sod_gradh", {}},
        {"hydrostatic_tank_2d", "hydrostatic_tank_2d", {}},
        {"poiseuille_2d", "poiseuille_2d", {}},
        {"dam_break_2d", "dam_break_2d", {}},
        {"taylor_green", "taylor_green", {}},
    };
    for (auto& c : small) {
        benchmark::RegisterBenchmark(("BM_SceneEveryThread/" + c.label).c_str(),
                                     [c](benchmark::State& state) { sceneBenchmark(state, c.scene, c.sets, true); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
    }
    // The per-step fixed cost (issue 18's "small scenes without overhead"): hydrostatic_tank_2d at n x n water
    // particles, n = 5 .. 40 (the domain widened for the coarse walls). The step time against the pairs per evaluation
    // is a line; its intercept (the time of a step with no pair work: parallel regions, health scans, the plan,
    // allocation) is the fixed cost, its slope the cost per pair. docs/performance.md ("Small scenes") fits it.
    for (const int n : {5, 10, 20, 40})
        benchmark::RegisterBenchmark(("BM_StepCost/hydrostatic_tank_2d/" + std::to_string(n)).c_str(),
                                     [n](benchmark::State& state) {
                                         auto sets = spacing(2, std::to_string(1.0 / n));
                                         sets.insert(sets.end(), {"domain.lo=[-1.0, -1.0]", "domain.hi=[2.0, 2.0]"});
                                         sceneBenchmark(state, "hydrostatic_tank_2d", sets);
                                         state.counters["us/step"] = benchmark::Counter(
                                             1e-6 * double(state.iterations()),
                                             benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
                                     })
            ->Unit(benchmark::kMicrosecond)
            ->UseRealTime();
    return 0;
}();

} // namespace
