// BM_WaterScheme: the cost of one step of each weakly compressible scheme beside plain WCSPH, on the Taylor-Green
// vortex of scenes/water/taylor_green_shifting.toml (50 x 50 periodic, quintic spline h = dx, Morris viscosity; issue
// 8): 0 plain (summation density, Tait, momentum), 1 + particle_shifting (delta+-SPH), 2 transport velocity (Tait gamma
// = 1 and the transport_velocity pass with p_b = rho0 c0^2, Adami et al. 2013), 3
// scenes/water/taylor_green_tvf_kgc.toml (the best Lagrangian scheme: transport velocity, corrected gradient, h = 1.5
// dx, from a relaxed start), 4 scenes/water/taylor_green.toml (Eulerian WCSPH: fixed nodes, continuity density, the
// eulerian pass, h = dx). Reports the time of 50 steps (the construction, the relaxation and the first evaluation
// excluded) and particle-steps/s; the accuracy of each is in README.md (Accurate water). Run: OMP_NUM_THREADS=2
// OMP_WAIT_POLICY=PASSIVE ./build/sph_bench --benchmark_filter=BM_WaterScheme
#include <benchmark/benchmark.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;

constexpr const char* kLabels[] = {"plain", "particle_shifting", "transport_velocity", "tvf_kgc_relaxed", "eulerian"};

std::string sceneText(int scheme) {
    const char* file = scheme == 3   ? "taylor_green_tvf_kgc.toml"
                       : scheme == 4 ? "taylor_green.toml"
                                     : "taylor_green_shifting.toml";
    std::ifstream in(sceneFile(file));
    std::stringstream buffer;
    buffer << in.rdbuf();
    std::string text = buffer.str();
    if (scheme >= 3) return text;
    const std::string shifting = "[[passes]]\ntype = \"particle_shifting\"";
    const auto cut = text.find(shifting);
    if (cut == std::string::npos)
        throw std::runtime_error("scenes/water/taylor_green_shifting.toml has no particle_shifting pass");
    if (scheme == 0) return text.substr(0, cut);
    if (scheme == 1) return text;
    std::string tvf = text.substr(0, cut) + "[[passes]]\ntype = \"transport_velocity\"\n";
    tvf.replace(tvf.find("gamma = 7.0"), 11, "gamma = 1.0");
    return tvf;
}

void BM_WaterScheme(benchmark::State& state) {
    const int scheme = static_cast<int>(state.range(0));
    const int steps = 50;
    std::size_t particles = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto sim = std::make_unique<Simulation<2>>(buildSetup<2>(parseScene(sceneText(scheme), "taylor_green")));
        particles = sim->particles().size();
        state.ResumeTiming();
        for (int k = 0; k < steps; ++k)
            sim->step();
    }
    state.SetLabel(kLabels[scheme]);
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(static_cast<double>(steps * particles), benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_WaterScheme)
    ->DenseRange(0, 4)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
