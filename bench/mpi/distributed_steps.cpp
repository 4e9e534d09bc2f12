// Time per step of a shipped scene, distributed (DistributedSimulation on the ranks of mpirun) or in one process
// (Simulation), for the strong-scaling notes of docs/distributed.md. Not a test: a measurement.
//   mpirun -np P sph_mpi_bench SCENE STEPS [--shared] [--output DIR] [key=value ...]
// Prints, on rank 0, the median of 3 rounds of STEPS steps each (after one warm-up round), in ms per step. With
// --output, then the median of 3 snapshots of every field written to DIR (no fsync): in one process (--shared) by
// SnapshotWriter; distributed, by the ranks together (DistributedSnapshotWriter) and, as before it, gathered on rank 0
// and written by rank 0's SnapshotWriter.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "distributed/distributed_output.hpp"
#include "distributed/distributed_simulation.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"

namespace {

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
}

// The median of 3 runs of write(k), k = 0, 1, 2, in ms (every rank waits for the slowest).
template <class Write>
double writeMs(Write&& write) {
    std::vector<double> ms;
    for (int k = 0; k < 3; ++k) {
        MPI_Barrier(MPI_COMM_WORLD);
        const auto t0 = std::chrono::steady_clock::now();
        write(k);
        MPI_Barrier(MPI_COMM_WORLD);
        ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    return median(ms);
}

template <int Dim>
void timeOutput(const sph::Simulation<Dim>& sim, const std::filesystem::path& dir) {
    sph::SnapshotWriter<Dim, double> writer(dir / "one_process.h5", {"bench", "", {}, {}}, false);
    const double ms = writeMs([&](int) { writer.write(sim.particles(), sim.time(), 0); });
    std::printf("a snapshot of %zu particles: %.4g ms in one process\n", sim.particles().size(), ms);
}

template <int Dim>
void timeOutput(const sph::DistributedSimulation<Dim>& sim, const std::filesystem::path& dir) {
    sph::DistributedSnapshotWriter<Dim> together(dir / "together.h5", {"bench", "", {}, {}}, MPI_COMM_WORLD, false);
    const double shared = writeMs([&](int) { together.write(sim); });
    std::optional<sph::SnapshotWriter<Dim, double>> root;
    if (sim.rank() == 0) root.emplace(dir / "gathered.h5", sph::RunInfo{"bench", "", {}, {}}, false);
    std::size_t n = 0;
    const double gathered = writeMs([&](int) {
        const sph::Particles<Dim> whole = sim.gather(0);
        n = whole.size();
        if (root) root->write(whole, sim.time(), 0);
    });
    std::uint64_t share = 0;
    const double sharing = writeMs([&](int) { share = sph::shareById(sim).rows.size(); });
    MPI_Allreduce(MPI_IN_PLACE, &share, 1, MPI_UINT64_T, MPI_MAX, MPI_COMM_WORLD);
    if (sim.rank() == 0)
        std::printf("a snapshot of %zu particles: %.4g ms written by the %d rank(s) together (largest share %llu "
                    "particles; %.4g ms of it to send the shares), %.4g ms gathered on rank 0 and written there\n",
                    n, shared, sim.ranks(), static_cast<unsigned long long>(share), sim.ranks() > 1 ? sharing : 0.0,
                    gathered);
}

template <int Dim>
std::vector<double> rounds(const sph::Scene& scene, int steps, bool shared, const std::string& output) {
    sph::SimulationSetup<Dim> setup = sph::buildSetup<Dim>(scene);
    setup.reorderEvery = 0; // as the distributed run keeps its stores
    std::vector<double> ms;
    auto time = [&](auto& sim) {
        for (int r = 0; r < 4; ++r) {
            MPI_Barrier(MPI_COMM_WORLD);
            const auto t0 = std::chrono::steady_clock::now();
            for (int k = 0; k < steps; ++k)
                sim.step();
            MPI_Barrier(MPI_COMM_WORLD);
            const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            if (r > 0) ms.push_back(1e3 * s / steps);
        }
    };
    if (shared) {
        sph::Simulation<Dim> sim(std::move(setup));
        time(sim);
        std::printf("%.0f bytes per particle\n", double(sim.memoryBytes()) / double(sim.particles().size()));
        if (!output.empty()) timeOutput(sim, output);
    } else {
        sph::DistributedSimulation<Dim> sim(std::move(setup), MPI_COMM_WORLD);
        time(sim);
        const auto t = sim.traffic();
        const double bytes = double(sim.memoryBytes());
        const double n = double(sim.gather(0).size()); // collective; rank 0's count
        int rank = 0;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        if (rank == 0)
            std::printf(
                "halo particles (all ranks) %lld, rebuilds %lld, migrated %lld, repartitions %lld, %.0f bytes per "
                "particle\n",
                static_cast<long long>(t.haloParticles), static_cast<long long>(t.rebuilds),
                static_cast<long long>(t.migrated), static_cast<long long>(t.rebalances), bytes / n);
        // The parts of a step (DistributedTimes), per step over every round (the warm-up's too), rank by rank.
        const sph::DistributedTimes& parts = sim.times();
        const double mine[5] = {parts.steps, parts.exchanges, parts.frames, parts.rebuilds, parts.reductions};
        std::vector<double> all(5 * static_cast<std::size_t>(sim.ranks()));
        MPI_Gather(mine, 5, MPI_DOUBLE, all.data(), 5, MPI_DOUBLE, 0, MPI_COMM_WORLD);
        const double per = 1e3 / (4.0 * steps);
        for (int q = 0; rank == 0 && q < sim.ranks(); ++q) {
            const double* v = all.data() + 5 * q;
            std::printf(
                "rank %d, ms per step: %.4g in step(): exchanges %.4g, search frames %.4g, rebuilds (migration, "
                "halos, cuts) %.4g, time-step and energy reductions %.4g, the rest (search, walks, "
                "integrator, waiting at the step's agreement) %.4g\n",
                q, v[0] * per, v[1] * per, v[2] * per, v[3] * per, v[4] * per,
                (v[0] - v[1] - v[2] - v[3] - v[4]) * per);
        }
        if (!output.empty()) timeOutput(sim, output);
    }
    return ms;
}

} // namespace

int main(int argc, char** argv) {
    MPI_Init(&argc, &argv);
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    int rc = 0;
    try {
        if (argc < 3)
            throw sph::InvalidArgument("usage: sph_mpi_bench SCENE STEPS [--shared] [--output DIR] [key=value ...]");
        bool shared = false;
        std::string output;
        std::vector<std::string> sets;
        for (int k = 3; k < argc; ++k)
            if (std::strcmp(argv[k], "--shared") == 0)
                shared = true;
            else if (std::strcmp(argv[k], "--output") == 0 && k + 1 < argc)
                output = argv[++k];
            else
                sets.emplace_back(argv[k]);
        const std::filesystem::path dirs[] = {std::filesystem::path(SPH_SOURCE_DIR) / "scenes"};
        const auto found = sph::findScene(dirs, argv[1]);
        if (!found) throw sph::InvalidArgument(std::string("no shipped scene named ") + argv[1]);
        const sph::Scene scene = sph::loadScene(found->file, sets);
        const int steps = std::stoi(argv[2]);
        std::vector<double> ms = scene.dimension == 1   ? rounds<1>(scene, steps, shared, output)
                                 : scene.dimension == 2 ? rounds<2>(scene, steps, shared, output)
                                                        : rounds<3>(scene, steps, shared, output);
        std::sort(ms.begin(), ms.end());
        if (rank == 0)
            std::printf("%s %s ranks=%d: %.4g ms per step (median of %zu rounds of %d steps)\n", argv[1],
                        shared ? "one process" : "distributed", ranks, ms[ms.size() / 2], ms.size(), steps);
    } catch (const std::exception& e) {
        if (rank == 0) std::fprintf(stderr, "sph_mpi_bench: %s\n", e.what());
        rc = 2;
    }
    MPI_Finalize();
    return rc;
}
