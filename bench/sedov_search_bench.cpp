// The neighbour searches on the state that strongly varying h makes: the Sedov blast of scenes/gas/sedov_3d.toml
// (n^3 lattice, n = 32 unless SPH_BENCH_SEDOV_N says otherwise) run to t = 0.05 (SPH_BENCH_SEDOV_T), the scene's
// end, when h spans about tenfold (compressed shell, rarefied centre). BM_SedovSearch_<Variant> times one build
// plus the full CSR list on the frozen state, as each evaluation of the scene does; ..._List the list alone. The
// state is made once per process.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "search/neighbour_search.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;

struct SedovState {
    std::array<std::vector<double>, 3> x;
    std::vector<double> radius;
    Box<3> box;
    double time = 0;
    PointSet<3, double> view() const {
        PointSet<3, double> p;
        p.n = radius.size();
        for (int d = 0; d < 3; ++d)
            p.x[d] = x[d].data();
        p.radius = radius.data();
        return p;
    }
};

/// The scene with the store as the run leaves it (radii kappa h, the search radius the engine uses).
const SedovState& sedovState() {
    static const SedovState state = [] {
        const char* env = std::getenv("SPH_BENCH_SEDOV_N");
        const int n = env ? std::max(8, std::atoi(env)) : (std::getenv("SPH_BENCH_SMALL") ? 12 : 32);
        const std::vector<std::string> sets{"particles.0.spacing=" + std::to_string(1.0 / n),
                                            "particles.0.energy_deposit.radius=" + std::to_string(1.92 / n),
                                            "search.type=multilevel_cells"};
        SimulationSetup<3> setup = buildSetup<3>(loadScene(sceneFile("sedov_3d"), sets));
        Simulation<3> sim(setup);
        const char* tEnv = std::getenv("SPH_BENCH_SEDOV_T");
        const double tEnd = tEnv ? std::atof(tEnv) : 0.05;
        while (sim.time() < tEnd)
            sim.step();
        SedovState s;
        const auto& p = sim.particles();
        const double kappa = visitKernel<3>(setup.kernel, [](auto k) { return decltype(k)::kappa; });
        for (int d = 0; d < 3; ++d)
            s.x[d].assign(p.positions()[d], p.positions()[d] + p.size());
        const double* h = p.data(field::smoothing_length);
        for (std::size_t i = 0; i < p.size(); ++i)
            s.radius.push_back(kappa * h[i]);
        s.box = setup.box;
        s.time = sim.time();
        return s;
    }();
    return state;
}

template <SearchType T, bool Build>
void BM_SedovSearch(benchmark::State& state) {
    const SedovState& s = sedovState();
    NeighbourSearch<3> search(T);
    NeighbourList list;
    search.build(s.view(), s.box);
    search.neighbours(list); // warm-up: buffers reach their steady size
    for (auto _ : state) {
        if constexpr (Build) search.build(s.view(), s.box);
        search.neighbours(list);
        benchmark::DoNotOptimize(list.indices.data());
    }
    const auto [rmin, rmax] = std::minmax_element(s.radius.begin(), s.radius.end());
    const auto iters = static_cast<double>(state.iterations());
    const auto n = static_cast<double>(s.radius.size());
    state.counters["particles"] = n;
    state.counters["pairs/s"] = benchmark::Counter(double(list.pairCount()) * iters, benchmark::Counter::kIsRate);
    state.counters["nb/particle"] = double(list.pairCount()) / n;
    state.counters["h_max/h_min"] = *rmax / *rmin;
    state.counters["t"] = s.time;
    state.counters["threads"] = omp_get_max_threads();
    if constexpr (T == SearchType::MultilevelCells) {
        MultilevelCellSearch<3> ml;
        ml.build(s.view(), s.box);
        state.counters["levels"] = double(ml.levelCount());
        state.counters["candidates/pair"] = double(ml.candidateCount()) / double(list.pairCount());
    }
}

#define SPH_SEDOV_SEARCH_BENCH(TYPE)                                                                                   \
    BENCHMARK(BM_SedovSearch<SearchType::TYPE, true>)                                                                  \
        ->Name("BM_SedovSearch_" #TYPE)                                                                                \
        ->Unit(benchmark::kMillisecond)                                                                                \
        ->UseRealTime();                                                                                               \
    BENCHMARK(BM_SedovSearch<SearchType::TYPE, false>)                                                                 \
        ->Name("BM_SedovSearch_" #TYPE "_List")                                                                        \
        ->Unit(benchmark::kMillisecond)                                                                                \
        ->UseRealTime()

SPH_SEDOV_SEARCH_BENCH(KdTree);
SPH_SEDOV_SEARCH_BENCH(SortedCells);
SPH_SEDOV_SEARCH_BENCH(MultilevelCells);

} // namespace
