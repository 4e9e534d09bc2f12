// BM_SnapshotSequence: the cost of snapshot output (issue 18, "output that costs what it writes"). One writer writes a
// sequence of snapshots of a 3-D store holding the live fields of the sedov_3d scene (taken from the scene itself,
// built at its own 32^3 resolution); each snapshot is timed alone. Counters, in seconds: first_s and last_s, the
// first and the last snapshot; median_s, the median of the sequence; head_s and tail_s, the medians of its first and
// its last tenth (at least one snapshot each), which show a cost growing with the snapshot count, were there one.
// The benchmark's time is the mean per snapshot. On a virtual disk with burst throughput, a long sequence can end
// at the disk's lower sustained rate: what is then measured with atomic = 1 is mostly the fsync's wait for the disk.
// range(0) = particles, range(1) = snapshots in the sequence, range(2) = 1 for atomic (the default), 0 for not.
// The files go to a scratch directory under TMPDIR (default /tmp), removed after each repetition. The 10^5-particle
// sequence (1.4 GB in all) fits a tmpfs: TMPDIR=/dev/shm then shows the writer's own cost, without the disk.
// Run: OMP_NUM_THREADS=2 OMP_WAIT_POLICY=PASSIVE ./build/sph_bench --benchmark_filter=BM_SnapshotSequence
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "engine/simulation.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

namespace {

using namespace sph;
namespace fs = std::filesystem;

// The names and kinds of the fields a sedov_3d run writes (every live field of the simulation's store).
const std::vector<std::pair<std::string, FieldKind>>& sedovFields() {
    static const auto fields = [] {
        const Scene scene = loadScene(sceneFile("sedov_3d.toml"));
        const Simulation<3> sim(buildSetup<3>(scene));
        std::vector<std::pair<std::string, FieldKind>> out;
        for (const std::string& name : sim.particles().fieldNames())
            out.emplace_back(name, sim.particles().kind(name));
        return out;
    }();
    return fields;
}

// n particles with the sedov_3d fields, every value distinct (no compression or sparse-file effects).
Particles<3> sedovStore(std::size_t n) {
    Particles<3> p(n);
    for (const auto& [name, kind] : sedovFields())
        if (!p.hasField(name)) p.addField(name, kind);
    double v = 0;
    for (const std::string& name : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(name), 3); ++c)
            for (double& x : p.component(name, c))
                x = (v += 1e-3);
    return p;
}

void BM_SnapshotSequence(benchmark::State& state) {
    const auto n = static_cast<std::size_t>(state.range(0));
    const auto count = static_cast<std::size_t>(state.range(1));
    const bool atomic = state.range(2) != 0;
    const Particles<3> p = sedovStore(n);
    const fs::path dir = fs::temp_directory_path() / ("sph_bench_snapshots_" + std::to_string(::getpid()));
    std::vector<double> seconds(count);
    for (auto _ : state) {
        fs::remove_all(dir);
        {
            SnapshotWriter<3, double> writer(dir / "run.h5", RunInfo{"sedov_3d", "cubic_spline", {}, {}}, atomic);
            for (std::size_t k = 0; k < count; ++k) {
                const auto t0 = std::chrono::steady_clock::now();
                writer.write(p, 0.001 * static_cast<double>(k), static_cast<std::int64_t>(k));
                seconds[k] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            }
        }
        double total = 0;
        for (double s : seconds)
            total += s;
        state.SetIterationTime(total / static_cast<double>(count)); // the mean time per snapshot
        fs::remove_all(dir);
    }
    const auto median = [&](std::size_t begin, std::size_t end) {
        std::vector<double> part(seconds.begin() + static_cast<std::ptrdiff_t>(begin),
                                 seconds.begin() + static_cast<std::ptrdiff_t>(end));
        std::nth_element(part.begin(), part.begin() + static_cast<std::ptrdiff_t>(part.size() / 2), part.end());
        return part[part.size() / 2];
    };
    const std::size_t tenth = std::max<std::size_t>(1, count / 10);
    state.counters["first_s"] = seconds.front();
    state.counters["last_s"] = seconds.back();
    state.counters["median_s"] = median(0, count);
    state.counters["head_s"] = median(0, tenth);
    state.counters["tail_s"] = median(count - tenth, count);
    state.counters["fields"] = static_cast<double>(p.fieldNames().size());
    std::size_t components = 0;
    for (const std::string& name : p.fieldNames())
        components += static_cast<std::size_t>(componentCount(p.kind(name), 3));
    state.counters["MB_per_snapshot"] = static_cast<double>(n * (components + 1) * 8) / 1e6; // + the int64 ids
}

void snapshotSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    if (small && small[0] == '1')
        b->Args({10000, 5, 1});
    else
        b->Args({1000000, 10, 1})->Args({1000000, 100, 1})->Args({1000000, 10, 0})->Args({100000, 100, 1});
    b->ArgNames({"particles", "snapshots", "atomic"})
        ->Unit(benchmark::kMillisecond)
        ->UseManualTime()
        ->Iterations(1)
        ->Repetitions(3)
        ->ReportAggregatesOnly(true);
}

BENCHMARK(BM_SnapshotSequence)->Apply(snapshotSizes);

} // namespace
