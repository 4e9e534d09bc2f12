// Time per step of a shipped scene, distributed (DistributedSimulation on the ranks of mpirun) or in one process
// (Simulation), for the strong-scaling notes of docs/distributed.md. Not a test: a measurement.
//   mpirun -np P sph_mpi_bench SCENE STEPS [--shared] [key=value ...]
// Prints, on rank 0, the median of 3 rounds of STEPS steps each (after one warm-up round), in ms per step.
#include <mpi.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "distributed/distributed_simulation.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"

namespace {

template <int Dim>
std::vector<double> rounds(const sph::Scene& scene, int steps, bool shared) {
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
    } else {
        sph::DistributedSimulation<Dim> sim(std::move(setup), MPI_COMM_WORLD);
        time(sim);
        const auto t = sim.traffic();
        const double bytes = double(sim.memoryBytes());
        const double n = double(sim.gather(0).size()); // collective; rank 0's count
        int rank = 0;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        if (rank == 0)
            std::printf("halo particles (all ranks) %lld, migrated %lld, repartitions %lld, %.0f bytes per particle\n",
                        static_cast<long long>(t.haloParticles), static_cast<long long>(t.migrated),
                        static_cast<long long>(t.rebalances), bytes / n);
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
        if (argc < 3) throw sph::InvalidArgument("usage: sph_mpi_bench SCENE STEPS [--shared] [key=value ...]");
        bool shared = false;
        std::vector<std::string> sets;
        for (int k = 3; k < argc; ++k)
            if (std::strcmp(argv[k], "--shared") == 0)
                shared = true;
            else
                sets.emplace_back(argv[k]);
        const std::filesystem::path dirs[] = {std::filesystem::path(SPH_SOURCE_DIR) / "scenes"};
        const auto found = sph::findScene(dirs, argv[1]);
        if (!found) throw sph::InvalidArgument(std::string("no shipped scene named ") + argv[1]);
        const sph::Scene scene = sph::loadScene(found->file, sets);
        const int steps = std::stoi(argv[2]);
        std::vector<double> ms = scene.dimension == 1   ? rounds<1>(scene, steps, shared)
                                 : scene.dimension == 2 ? rounds<2>(scene, steps, shared)
                                                        : rounds<3>(scene, steps, shared);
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
