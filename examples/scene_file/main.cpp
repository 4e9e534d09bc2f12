// Consumer example 1: load a scene file, build the simulation it describes, run it to its end and write the first
// and last states to an HDF5 file (with its XDMF sidecar).
//   run_scene SCENE.toml OUT.h5 [key=value ...]        (the overrides are `sph run --set`'s)
// Exit code 0 when the run reaches the end with its mass conserved, 1 on a failure, 2 on bad input.
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "engine/run.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"

template <int Dim>
int run(const sph::Scene& scene, const char* out) {
    sph::Simulation<Dim> sim(sph::buildSetup<Dim>(scene));
    sph::SnapshotWriter<Dim, double> writer(
        out, sph::RunInfo{scene.name, std::string(sph::kernelName(sim.setup().kernel)), {}, {}});
    writer.write(sim.particles(), sim.time(), sim.stepCount());
    const sph::Totals before = sim.totals();
    const std::int64_t steps = sph::runUntil(
        sim, scene.endTime, [](const sph::Simulation<Dim>&) {}, scene.maxSteps);
    sim.synchronise(); // derived fields (density, pressure) at the positions written
    writer.write(sim.particles(), sim.time(), sim.stepCount());
    const sph::Totals after = sim.totals();
    std::printf("%s: %zu particles, %lld steps to t = %g; mass %.15g -> %.15g, energy %.10g -> %.10g; wrote %s\n",
                scene.name.c_str(), sim.particles().size(), static_cast<long long>(steps), sim.time(), before.mass,
                after.mass, before.energy(), after.energy(), out);
    // Every pass conserves mass exactly (summation density moves no mass): any change is a bug.
    return after.mass == before.mass ? 0 : 1;
}

int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: %s SCENE.toml OUT.h5 [key=value ...]\n", argv[0]);
        return 2;
    }
    sph::Scene scene;
    try {
        scene = sph::loadScene(argv[1], std::vector<std::string>(argv + 3, argv + argc));
    } catch (const std::exception& e) {
        std::fprintf(stderr, "bad scene: %s\n", e.what());
        return 2;
    }
    try {
        switch (scene.dimension) {
        case 1:
            return run<1>(scene, argv[2]);
        case 2:
            return run<2>(scene, argv[2]);
        default:
            return run<3>(scene, argv[2]);
        }
    } catch (const std::exception& e) {
        std::fprintf(stderr, "run failed: %s\n", e.what());
        return 1;
    }
}
