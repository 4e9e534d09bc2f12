// BM_GasSod: the whole standard Sod tube (tests/support/gas_tube.hpp: 8n + n equal-mass particles, walls) run to
// t = 0.2 in the modern scheme (gradh_density, viscosity_switch, gas_force; README.md, Gas dynamics schemes), the
// issue's speed figure: compute time of the run (construction excluded), steps and particle-steps/s.
// Run: OMP_NUM_THREADS=2 OMP_WAIT_POLICY=PASSIVE ./build/sph_bench --benchmark_filter=BM_GasSod
#include <benchmark/benchmark.h>

#include <memory>

#include "tests/support/gas_tube.hpp"

namespace {

using namespace sph;

// range(0) = n, the particles on the right (the tube holds 9n); range(1) = 1 for the conductivity, 2 for the
// pressure-energy form, 3 for the sorted-cell search rebuilt every step (the tube's search before the Verlet list),
// 4 for the Cullen & Dehnen switch, 5 for Godunov SPH (second order), 0 for none of these.
void BM_GasSod(benchmark::State& state) {
    test::GasScheme scheme;
    scheme.eta = 1.0;
    scheme.viscositySwitch = true;
    if (state.range(1) == 1) scheme.conductivity = 1.0;
    if (state.range(1) == 2) scheme.pressureEnergy = true;
    if (state.range(1) == 4) scheme.switchForm = SwitchForm::CullenDehnen;
    if (state.range(1) == 5) scheme.godunov = 2;
    const int n = static_cast<int>(state.range(0));
    std::int64_t steps = 0, particles = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto setup = test::sodGas(n, scheme);
        if (state.range(1) == 3) setup.search = SearchType::SortedCells;
        auto sim = std::make_unique<Simulation<1>>(std::move(setup));
        state.ResumeTiming();
        test::runTo(*sim, 0.2);
        steps = sim->stepCount();
        particles = static_cast<std::int64_t>(sim->particles().size());
    }
    state.counters["steps"] = static_cast<double>(steps);
    state.counters["particle_steps_per_s"] =
        benchmark::Counter(static_cast<double>(steps * particles), benchmark::Counter::kIsIterationInvariantRate);
}

} // namespace

BENCHMARK(BM_GasSod)
    ->ArgsProduct({{80, 160, 320}, {0}})
    ->Args({320, 1})
    ->Args({320, 2})
    ->Args({320, 3})
    ->Args({320, 4})
    ->Args({320, 5})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1)
    ->Repetitions(3)
    ->ReportAggregatesOnly(true);
