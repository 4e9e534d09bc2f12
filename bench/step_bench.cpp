// BM_Step_<Problem>: one full step (search, every pass, integrator) of a gas, reporting particle-steps/s and pair
// interactions/s (pairs of the full neighbour list x pair passes per evaluation).
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bench/dam_break_3d.hpp"
#include "bench/float_walk.hpp"
#include "engine/simulation.hpp"
#include "physics/water/continuity_momentum.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;

/// A 1-D tube of n equal-mass particles (the Liu & Liu states, spacing scaled to n).
SimulationSetup<1> tube(std::size_t n) {
    SimulationSetup<1> s;
    s.particles = Particles<1>(n);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
        p.addField(f, FieldKind::Scalar);
    const double dx = 1.2 / double(n);
    for (std::size_t i = 0; i < n; ++i) {
        const double x = -0.6 + (double(i) + 0.5) * dx;
        p.data("position")[i] = x;
        p.data("mass")[i] = dx;
        p.data("smoothing_length")[i] = 2 * dx;
        p.data("density")[i] = 1;
        p.data("internal_energy")[i] = x < 0 ? 2.5 : 1.795;
    }
    return s;
}

/// A periodic 3-D lattice of gas at rest with a small random velocity field, h = 1.3 dx (about 60 neighbours).
SimulationSetup<3> lattice3d(std::size_t n) {
    SimulationSetup<3> s;
    const int m = std::max(2, static_cast<int>(std::lround(std::cbrt(double(n)))));
    const std::size_t count = std::size_t(m) * m * m;
    s.particles = Particles<3>(count);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    const double dx = 1.0 / m;
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-0.01, 0.01);
    std::size_t i = 0;
    for (int a = 0; a < m; ++a)
        for (int b = 0; b < m; ++b)
            for (int c = 0; c < m; ++c, ++i) {
                const int idx[3] = {c, b, a};
                for (int d = 0; d < 3; ++d) {
                    p.data("position", d)[i] = (idx[d] + 0.5) * dx;
                    p.data("velocity", d)[i] = u(rng);
                }
                p.data("mass")[i] = dx * dx * dx;
                p.data("smoothing_length")[i] = 1.3 * dx;
                p.data("density")[i] = 1;
                p.data("internal_energy")[i] = 1;
            }
    s.box = Box<3>::make({0, 0, 0}, {1, 1, 1}, {true, true, true});
    return s;
}

/// A stable fixed step: CFL number 0.05 for the sound speed of e = 2.5 (c = 1.18) at the smallest h.
template <int Dim>
void finish(SimulationSetup<Dim>& s) {
    double hmin = 1e300;
    for (double h : s.particles.scalar("smoothing_length"))
        hmin = std::min(hmin, h);
    ArtificialViscosity av{1.0, 1.0, 0.1};
    s.passes = {SummationDensity{}, EquationOfState{EosType::IdealGas, 1.4},
                Momentum{PressureForm::Symmetric, av, 0.0, {0, 0, 0}},
                Energy{PressureForm::Symmetric, av, 0.0, std::nullopt}};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = 0.05 * hmin / 1.2;
}

/// Times sim.step(). A run that reaches endTime (an evolving scene) starts again from the setup, untimed.
template <int Dim>
void timeSteps(benchmark::State& state, const SimulationSetup<Dim>& setup,
               double endTime = std::numeric_limits<double>::infinity()) {
    auto start = [&] {
        auto s = std::make_unique<Simulation<Dim>>(setup);
        for (int k = 0; k < 2; ++k)
            s->step(); // warm-up: buffers reach their size, pages are touched
        return s;
    };
    auto sim = start();
    double pairs = 0; // neighbour pairs x evaluations, step by step (the list changes as the flow evolves)
    for (auto _ : state) {
        if (sim->time() >= endTime) {
            state.PauseTiming();
            sim = start();
            state.ResumeTiming();
        }
        const auto e = sim->evaluations();
        sim->step();
        pairs += double(sim->pairCount()) * double(sim->evaluations() - e);
    }
    const double steps = double(state.iterations());
    state.counters["particle-steps/s"] =
        benchmark::Counter(double(sim->particles().size()) * steps, benchmark::Counter::kIsRate);
    // Three pair passes (density, momentum, energy) per evaluation.
    state.counters["pair-interactions/s"] = benchmark::Counter(3.0 * pairs, benchmark::Counter::kIsRate);
    state.counters["nb/particle"] = double(sim->pairCount()) / double(sim->particles().size());
    state.counters["threads"] = omp_get_max_threads();
}

template <int Dim>
void runSteps(benchmark::State& state, SimulationSetup<Dim> setup, bool fuse = true) {
    finish(setup);
    setup.fusePasses = fuse;
    timeSteps(state, setup);
}

/// The built-in Sedov-Taylor scene (scenes/gas/sedov_3d.toml) on an n^3 lattice, n = round(cbrt(N)), the energy into
/// the 32 central particles as in the scene: every pass, the search (multilevel_cells unless `search` names another)
/// and the adaptive leap-frog of the file.
SimulationSetup<3> sedov3d(std::size_t count, const char* search = nullptr) {
    const int n = std::max(4, static_cast<int>(std::lround(std::cbrt(double(count)))));
    std::vector<std::string> sets{"particles.0.spacing=" + std::to_string(1.0 / n),
                                  "particles.0.energy_deposit.radius=" + std::to_string(1.92 / n)};
    if (search) sets.push_back(std::string("search.type=") + search);
    return buildSetup<3>(loadScene(sceneFile("sedov_3d"), sets));
}

void BM_Step_Tube1D(benchmark::State& state) {
    runSteps<1>(state, tube(static_cast<std::size_t>(state.range(0))));
}
// One step of the Sedov blast, the gas scene by which sph's whole-step speed is compared with other SPH codes.
void BM_Step_Sedov3D(benchmark::State& state) {
    timeSteps<3>(state, sedov3d(static_cast<std::size_t>(state.range(0))), 0.05); // the scene's end_time
}
// The same on the k-d tree, the scene's search before the multi-level cells (issue 18).
void BM_Step_Sedov3D_KdTree(benchmark::State& state) {
    timeSteps<3>(state, sedov3d(static_cast<std::size_t>(state.range(0)), "kd_tree"), 0.05);
}
void BM_Step_Lattice3D(benchmark::State& state) {
    runSteps<3>(state, lattice3d(static_cast<std::size_t>(state.range(0))));
}
// The same with momentum and energy in separate loops over the pairs (the engine fuses them by default).
void BM_Step_Tube1D_Unfused(benchmark::State& state) {
    runSteps<1>(state, tube(static_cast<std::size_t>(state.range(0))), false);
}
void BM_Step_Lattice3D_Unfused(benchmark::State& state) {
    runSteps<3>(state, lattice3d(static_cast<std::size_t>(state.range(0))), false);
}

// One step of the 3-D dam break (bench/dam_break_3d.hpp), the water scene by which whole-step speed is measured from
// here on; N = state.range(0) fluid particles (plus about 0.65 N to 1.4 N wall particles). Besides the rates, the
// memory: the simulation's own count (Simulation::memoryBytes(): store, neighbour list, search radii) and the peak
// resident set of the process while this benchmark ran (VmHWM, reset at its start), both per particle (fluid + wall).
void BM_Step_DamBreak3D(benchmark::State& state) {
    bench::resetPeakRss();
    auto setup = bench::damBreak3d(static_cast<std::size_t>(state.range(0)));
    const double walls = double(setup.boundaryCount);
    Simulation<3> sim(std::move(setup));
    for (int k = 0; k < 2; ++k)
        sim.step(); // warm-up: buffers reach their size, pages are touched
    double pairs = 0;
    for (auto _ : state) {
        const auto e = sim.evaluations();
        sim.step();
        pairs += double(sim.pairCount()) * double(sim.evaluations() - e);
    }
    const double n = double(sim.particles().size()), fluid = n - walls;
    const double steps = double(state.iterations());
    state.counters["particle-steps/s"] = benchmark::Counter(n * steps, benchmark::Counter::kIsRate);
    state.counters["fluid-steps/s"] = benchmark::Counter(fluid * steps, benchmark::Counter::kIsRate);
    // Two pair passes (continuity, momentum) per evaluation, each ordered pair of the fluid rows
    // (Simulation::pairCount: the wall rows are not computed) once per pass.
    state.counters["pair-interactions/s"] = benchmark::Counter(2.0 * pairs, benchmark::Counter::kIsRate);
    state.counters["nb/fluid particle"] = double(sim.pairCount()) / fluid;
    state.counters["particles"] = n;
    state.counters["B/particle(sim)"] = double(sim.memoryBytes()) / n;
    state.counters["B/particle(VmHWM)"] = bench::peakRssBytes() / n;
    state.counters["threads"] = omp_get_max_threads();
}

// BM_DamBreak3D_ContinuityMomentumFluid/N and ...FluidFloat/N: the continuity + momentum walk of the dam break alone,
// on the state after two steps of BM_Step_DamBreak3D over its stored full list (the search not timed), and the
// issue's measure of it: fluid-pair-interactions/s, the ordered pairs of the fluid rows (each once for both passes)
// per second. Double: the engine's own call (runContinuityAndMomentum: whatever rows it computes, wall rows included
// where it computes them). Float: the fast row kernel over the fluid rows of float copies of the fields.
void fluidPairCounters(benchmark::State& state, const bench::DamBed& s) {
    const double fluidPairs = double(s.list.offsets[s.fluid] - s.list.offsets[0]);
    state.counters["fluid-pair-interactions/s"] =
        benchmark::Counter(fluidPairs * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["fluid-pairs/all-pairs"] = fluidPairs / double(s.list.pairCount());
    state.counters["threads"] = omp_get_max_threads();
}

void BM_DamBreak3D_ContinuityMomentumFluid(benchmark::State& state) {
    const bench::DamBed& s = bench::steppedDamBed(static_cast<std::size_t>(state.range(0)));
    Particles<3> p = s.p; // the rates are written into a copy
    const PassContext<3, double> ctx{p, s.list, s.box, s.kernel, HSymmetrisation::ArithmeticMean, s.fluid};
    runContinuityAndMomentum(s.continuity, s.momentum, ctx); // warm-up
    for (auto _ : state)
        runContinuityAndMomentum(s.continuity, s.momentum, ctx);
    fluidPairCounters(state, s);
}

void BM_DamBreak3D_ContinuityMomentumFluidFloat(benchmark::State& state) {
    const bench::DamBed& s = bench::steppedDamBed(static_cast<std::size_t>(state.range(0)));
    bench::FloatContinuityMomentum walk(s.p, s.momentum);
    walk.run(s.list, s.fluid);
    for (auto _ : state)
        walk.run(s.list, s.fluid);
    fluidPairCounters(state, s);
}

// The fluid-row walks: 1e5 and 1e6 fluid particles (2000 with SPH_BENCH_SMALL=1).
void fluidWalkSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    if (small && small[0] == '1')
        b->Arg(2000);
    else
        b->Arg(100000)->Arg(1000000);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

void stepSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    if (small && small[0] == '1')
        b->Arg(2000);
    else
        b->Arg(10000)->Arg(100000)->Arg(1000000);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Step_Tube1D)->Apply(stepSizes);
BENCHMARK(BM_Step_Lattice3D)->Apply(stepSizes);
BENCHMARK(BM_Step_Tube1D_Unfused)->Apply(stepSizes);
BENCHMARK(BM_Step_Lattice3D_Unfused)->Apply(stepSizes);
// SPH_BENCH_DAMBREAK_N=<fluid particles> replaces the sizes (e.g. 10000000, the 24 GiB demonstration in README.md).
BENCHMARK(BM_Step_DamBreak3D)->Apply([](benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    const char* size = std::getenv("SPH_BENCH_DAMBREAK_N");
    if (size && std::atoll(size) > 0)
        b->Arg(std::atoll(size));
    else if (small && small[0] == '1')
        b->Arg(2000);
    else
        b->Arg(100000)->Arg(1000000);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
});
BENCHMARK(BM_DamBreak3D_ContinuityMomentumFluid)->Apply(fluidWalkSizes);
BENCHMARK(BM_DamBreak3D_ContinuityMomentumFluidFloat)->Apply(fluidWalkSizes);
// 32^3 (the scene as shipped) and 1e6.
void sedovSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    if (small && small[0] == '1')
        b->Arg(2000);
    else
        b->Arg(32768)->Arg(1000000);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}
BENCHMARK(BM_Step_Sedov3D)->Apply(sedovSizes);
BENCHMARK(BM_Step_Sedov3D_KdTree)->Apply(sedovSizes);

} // namespace
