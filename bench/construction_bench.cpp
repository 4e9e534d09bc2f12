// BM_Generate/<scene>/<block>: one block of a shipped scene generated into a store (positions in lattice order, then
// mass, density (hydrostatic where the block asks), velocity, h), as buildSetup does: the lattice and container
// generators' particles/s, the target being 1e7 on 2 threads. BM_BuildSetup/<scene>: the whole buildSetup
// (every block, the store allocated and zeroed). BM_FirstEvaluation/<scene>: the Simulation's construction (fields,
// checks, the first search and evaluation). The 3-D dam break at a / 60 (0.9 million particles) and a / 100 (4.1
// million); with SPH_BENCH_SMALL=1 (CI's smoke run) at a / 20.
//   OMP_NUM_THREADS=2 build/sph_bench --benchmark_filter='BM_Generate|BM_BuildSetup|BM_FirstEvaluation'
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene_spec.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;
using namespace sph::scene_detail;

bool small() {
    const char* s = std::getenv("SPH_BENCH_SMALL");
    return s && std::string(s) == "1";
}

Scene damBreak(const std::string& spacing) {
    const std::vector<std::string> sets = {"particles.0.spacing=" + spacing, "particles.1.spacing=" + spacing};
    return loadScene(sceneFile("dam_break_3d"), sets);
}

void generateBlock(benchmark::State& state, const Scene& scene, std::size_t k) {
    const Spec spec = parseSpec(scene.table, scene.name);
    const Block& b = spec.blocks[k];
    Particles<3> p(static_cast<std::size_t>(b.total));
    for (const char* f : {"mass", "density", "smoothing_length"})
        p.addField(f, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    for (auto _ : state) {
        generate<3>(b, k, p, 0, false, spec.gravity, spec.fluid);
        benchmark::DoNotOptimize(p.data(field::position, 0));
    }
    state.counters["particles/s"] =
        benchmark::Counter(double(b.total) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["particles"] = double(b.total);
}

void buildSetupBench(benchmark::State& state, const Scene& scene) {
    std::size_t n = 0;
    for (auto _ : state) {
        auto setup = buildSetup<3>(scene);
        n = setup.particles.size();
        benchmark::DoNotOptimize(setup.particles.data(field::position, 0));
    }
    state.counters["particles/s"] =
        benchmark::Counter(double(n) * double(state.iterations()), benchmark::Counter::kIsRate);
}

void firstEvaluationBench(benchmark::State& state, const Scene& scene) {
    std::size_t n = 0;
    for (auto _ : state) {
        state.PauseTiming();
        auto setup = buildSetup<3>(scene);
        state.ResumeTiming();
        Simulation<3> sim(std::move(setup));
        n = sim.particles().size();
    }
    state.counters["particles/s"] =
        benchmark::Counter(double(n) * double(state.iterations()), benchmark::Counter::kIsRate);
}

const int registered = [] {
    struct Size {
        const char* label;
        const char* spacing;
    };
    const std::vector<Size> sizes = small() ? std::vector<Size>{{"a20", "0.0028575"}}
                                            : std::vector<Size>{{"a60", "0.0009525"}, {"a100", "0.00057150"}};
    for (const Size& z : sizes) {
        const std::string tag = std::string("dam_break_3d_") + z.label;
        const Scene scene = damBreak(z.spacing);
        for (std::size_t k : {0u, 1u})
            benchmark::RegisterBenchmark(("BM_Generate/" + tag + (k == 0 ? "/water" : "/tank")).c_str(),
                                         [scene, k](benchmark::State& s) { generateBlock(s, scene, k); })
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
        benchmark::RegisterBenchmark(("BM_BuildSetup/" + tag).c_str(),
                                     [scene](benchmark::State& s) { buildSetupBench(s, scene); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        benchmark::RegisterBenchmark(("BM_FirstEvaluation/" + tag).c_str(),
                                     [scene](benchmark::State& s) { firstEvaluationBench(s, scene); })
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime()
            ->Iterations(1);
    }
    return 0;
}();

} // namespace
