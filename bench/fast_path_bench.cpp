// BM_FastPath/<scene>: issue 18's check that no shipped scene falls off the fast path unnoticed. For every shipped
// scene (the catalogue, as `sph list` shows it), its whole step as shipped (as BM_Scene: pairs/s is
// Simulation::pairCount per evaluation over the step's wall time) against the best fused kernel, the Wendland C2
// continuity + momentum row kernel with artificial viscosity (physics/water/continuity_momentum.hpp), timed alone over
// a stored list of a lattice of the same dimension and particle count whose rows have the scene's mean length (the
// kernel's rate depends on the row length: a 1-D row of 6 fills one register, a 3-D row of 110 fourteen).
// Counters: scene-pairs/s, fused-pairs/s, `share` = their ratio (the target: at least 0.5), row (the mean row length).
// bench/fast_path_check.sh runs them all and lists the scenes below half.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "physics/water/continuity_momentum.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;

/// A lattice of about n particles (side^Dim) of spacing 1, at rest but for a small deterministic velocity field,
/// water-like (rho0 = 1000, Tait, c0 = 10), Wendland C2 with support radius R: the setup of the reference kernel.
template <int Dim>
SimulationSetup<Dim> lattice(std::size_t n, double R) {
    const int side = std::max(2, static_cast<int>(std::lround(std::pow(double(n), 1.0 / Dim))));
    std::size_t count = 1;
    for (int d = 0; d < Dim; ++d)
        count *= static_cast<std::size_t>(side);
    SimulationSetup<Dim> s;
    s.scene = "fast-path lattice";
    s.particles = Particles<Dim>(count);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    for (std::size_t q = 0; q < count; ++q) {
        std::size_t rest = q;
        for (int d = 0; d < Dim; ++d) {
            const double x = double(rest % static_cast<std::size_t>(side)) + 0.5;
            rest /= static_cast<std::size_t>(side);
            p.data(field::position, d)[q] = x;
            p.data(field::velocity, d)[q] = 0.01 * std::sin(0.7 * x + d); // some compression and shear
        }
        p.data(field::mass)[q] = 1000.0;
        p.data(field::smoothing_length)[q] = 0.5 * R; // Wendland C2: support 2h
        p.data(field::density)[q] = 1000.0;
    }
    s.kernel = KernelType::WendlandC2;
    s.search = SearchType::SortedCells;
    EquationOfState eos;
    eos.type = EosType::Tait;
    eos.gamma = 7.0;
    eos.rho0 = 1000.0;
    eos.c0 = 10.0;
    Momentum momentum;
    momentum.artificialViscosity = ArtificialViscosity{0.1, 0.0, 0.1};
    s.passes.push_back(ContinuityDensity{});
    s.passes.push_back(eos);
    s.passes.push_back(momentum);
    s.integrator = IntegratorType::LeapFrog;
    s.timestep.mode = TimeStepMode::Fixed;
    s.timestep.dt = 1e-4;
    return s;
}

/// The lattice after one step (pressure and sound speed filled) and its full list, with rows of mean length `row`
/// (the support radius found by three corrections of R ~ row^(1/Dim)).
template <int Dim>
struct FusedBed {
    Particles<Dim> p{0};
    Box<Dim> box = Box<Dim>::unbounded();
    NeighbourList list;
    Momentum momentum;

    FusedBed(std::size_t n, double row) {
        double R = std::pow(row, 1.0 / Dim);
        for (int k = 0; k < 4; ++k) {
            auto setup = lattice<Dim>(n, R);
            momentum = std::get<Momentum>(setup.passes[2]);
            Simulation<Dim> sim(std::move(setup));
            sim.step();
            p = sim.particles();
            AlignedVector<double> radius(p.size(), R);
            NeighbourSearch<Dim> search(SearchType::SortedCells);
            search.build(PointSet<Dim, double>::of(p, radius), box);
            search.neighbours(list, ListKind::Full);
            const double mean = double(list.pairCount()) / double(p.size());
            if (std::abs(mean / row - 1) < 0.03) break;
            R *= std::pow(row / mean, 1.0 / Dim);
        }
    }
    PassContext<Dim, double> context() {
        return {p, list, box, KernelType::WendlandC2, HSymmetrisation::ArithmeticMean};
    }
};

/// Pairs per second of the fused kernel over the bed on the threads OpenMP has now: the median of 5 runs of at least
/// 50 ms.
template <int Dim>
double fusedRateNow(FusedBed<Dim>& bed) {
    const ContinuityDensity continuity{};
    const auto ctx = bed.context();
    runContinuityAndMomentum(continuity, bed.momentum, ctx, true); // warm-up
    std::vector<double> rates;
    for (int r = 0; r < 5; ++r) {
        const auto t0 = std::chrono::steady_clock::now();
        double seconds = 0;
        std::size_t runs = 0;
        while (seconds < 0.05) {
            runContinuityAndMomentum(continuity, bed.momentum, ctx, true);
            ++runs;
            seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        }
        rates.push_back(double(bed.list.pairCount()) * double(runs) / seconds);
    }
    std::sort(rates.begin(), rates.end());
    return rates[2];
}

/// The fused kernel's best rate over the bed: on one thread or on all (a small lattice's kernel can be faster on one).
template <int Dim>
double fusedRate(FusedBed<Dim>& bed) {
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const double one = fusedRateNow(bed);
    omp_set_num_threads(threads);
    return std::max(one, fusedRateNow(bed));
}

template <int Dim>
void fastPath(benchmark::State& state, const Scene& scene) {
    auto setup = buildSetup<Dim>(scene);
    const std::size_t moving = setup.particles.size() - setup.boundaryCount;
    Simulation<Dim> sim(std::move(setup));
    for (int k = 0; k < 2; ++k)
        sim.step(); // warm-up, as BM_Scene
    // The row of the scene as shipped, after the warm-up: the timed loop may step a scene far past its end time
    // (shock_tube_lecture_free_ends' free ends fly apart there, and its last rows were empty: a row of 0.0).
    const double row = double(sim.pairCount()) / double(std::max<std::size_t>(moving, 1));
    double pairs = 0;
    for (auto _ : state) {
        const auto e = sim.evaluations();
        sim.step();
        pairs += double(sim.pairCount()) * double(sim.evaluations() - e);
    }
    FusedBed<Dim> bed(sim.particles().size(), std::max(row, 2.0));
    const double fused = fusedRate(bed);
    state.counters["scene-pairs/s"] = benchmark::Counter(pairs, benchmark::Counter::kIsRate);
    state.counters["fused-pairs/s"] = fused;
    state.counters["row"] = row;
    state.counters["fused-row"] = double(bed.list.pairCount()) / double(bed.p.size());
    state.counters["particles"] = double(sim.particles().size());
    state.counters["threads"] = sim.stepThreads();
    // The share is the script's division: Google Benchmark turns scene-pairs/s into a rate only when it reports.
}

const int registered = [] {
    const std::filesystem::path dirs[] = {std::filesystem::path(SPH_SOURCE_DIR) / "scenes"};
    for (const auto& entry : findScenes(dirs))
        benchmark::RegisterBenchmark(("BM_FastPath/" + entry.name).c_str(),
                                     [file = entry.file](benchmark::State& state) {
                                         try {
                                             const Scene scene = loadScene(file, {});
                                             if (scene.dimension == 1)
                                                 fastPath<1>(state, scene);
                                             else if (scene.dimension == 2)
                                                 fastPath<2>(state, scene);
                                             else
                                                 fastPath<3>(state, scene);
                                         } catch (const std::exception& e) { // a failure-gallery scene that fails
                                             state.SkipWithError(e.what());
                                         }
                                     })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->MinTime(0.3);
    return 0;
}();

} // namespace
