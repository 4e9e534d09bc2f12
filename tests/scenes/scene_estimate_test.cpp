// The scene estimate (scenes/scene_estimate.hpp) against the simulation built from the same scene: on every shipped
// scene the particle counts and the live fields are exact, and the neighbour pairs of the initial state agree within
// what the estimate approximates; the expected steps of a fixed step, the snapshot size on disk and the largest
// spacing that fits a budget.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"
#include "scenes/scene_estimate.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

std::vector<fs::path> shippedScenes() {
    return shippedSceneFiles();
}

struct Built {
    std::size_t particles = 0, fixed = 0, pairs = 0, snapshotBytes = 0;
    std::vector<std::string> fields;
};

// Builds the scene's simulation and writes its initial snapshot (when `dir` is given).
template <int Dim>
Built build(const Scene& scene, const fs::path& dir) {
    Simulation<Dim> sim(buildSetup<Dim>(scene));
    Built b{sim.particles().size(), sim.setup().boundaryCount, sim.pairCount(), 0, sim.liveFields()};
    if (!dir.empty()) {
        {
            SnapshotWriter<Dim, double> w(dir / "run.h5", RunInfo{scene.name, "k", {}, {}}, false);
            w.write(sim.particles(), 0.0, 0, scene.output.fields);
        }
        b.snapshotBytes = fs::file_size(dir / "run.snapshots" / "000000.h5");
    }
    return b;
}

Built build(const Scene& scene, const fs::path& dir = {}) {
    switch (scene.dimension) {
    case 1:
        return build<1>(scene, dir);
    case 2:
        return build<2>(scene, dir);
    default:
        return build<3>(scene, dir);
    }
}

} // namespace

TEST(SceneEstimate, ParticlesFieldsAndPairsOfEveryShippedScene) {
    for (const auto& file : shippedScenes()) {
        SCOPED_TRACE(file.filename().string());
        const Scene scene = loadScene(file);
        const SceneEstimate e = estimateScene(scene, 2);
        const Built b = build(scene);
        EXPECT_EQ(e.particles, b.particles);
        EXPECT_EQ(e.fixed, b.fixed);
        EXPECT_EQ(std::set<std::string>(e.fields.begin(), e.fields.end()),
                  std::set<std::string>(b.fields.begin(), b.fields.end()));
        const double ratio = e.pairs / static_cast<double>(b.pairs);
        std::printf("%-28s particles %8zu  pairs estimated %10.0f built %10zu  ratio %.4f\n",
                    file.stem().string().c_str(), b.particles, e.pairs, b.pairs, ratio);
        // gradh_density sets h in the first evaluation (the estimate takes the scene's h): 1.16 measured.
        if (file.stem() == "sedov_3d_gradh") continue;
        // Lattice points exactly at the support radius count half in the estimate; round-off decides them in the run
        // (a shell of up to 30 of ~100 neighbours). Measured: 0.95 (dam_break_3d) to 1.06 (taylor_green_tvf_kgc,
        // whose relaxation moves the points).
        EXPECT_NEAR(ratio, 1.0, 0.08);
    }
}

TEST(SceneEstimate, SnapshotSizeOnDisk) {
    // One snapshot of the 3-D dam break (72 694 particles) and of a 2-D tank (622, with its 3-D XDMF geometry): the
    // fields times the particles, plus HDF5's overhead, within 2 %.
    for (const char* name : {"dam_break_3d", "hydrostatic_tank_2d"}) {
        SCOPED_TRACE(name);
        const Scene scene = loadScene(sceneFile(name));
        const fs::path dir = fs::temp_directory_path() / ("sph_estimate_" + std::to_string(::getpid()) + name);
        const Built b = build(scene, dir);
        fs::remove_all(dir);
        const SceneEstimate e = estimateScene(scene, 2);
        EXPECT_NEAR(static_cast<double>(e.snapshotBytes) / static_cast<double>(b.snapshotBytes), 1.0, 0.02)
            << e.snapshotBytes << " estimated, " << b.snapshotBytes << " written";
    }
}

TEST(SceneEstimate, StepsAndSnapshots) {
    // Fixed dt: the steps land on every output time; max_steps stops the run (and its snapshots) early.
    const Scene liu = loadScene(sceneFile("shock_tube_liu")); // dt 0.005 to t = 0.2, output every 0.05
    const SceneEstimate e = estimateScene(liu, 1);
    EXPECT_TRUE(e.dtFixed);
    EXPECT_EQ(e.steps, 40);
    EXPECT_EQ(e.snapshots, 5);
    const std::string sets[] = {"scene.max_steps=12"};
    const SceneEstimate cut = estimateScene(loadScene(sceneFile("shock_tube_liu"), sets), 1);
    EXPECT_EQ(cut.steps, 12);
    EXPECT_EQ(cut.snapshots, 3); // t = 0, 0.05, and the last state at t = 0.06
}

TEST(SceneEstimate, LargestSpacingThatFits) {
    // The a/40 dam break's estimated memory as the budget of the a/60 one: the spacing found is a/40, within the
    // cell counts' rounding (1 %), and its estimate fits.
    const std::string coarse[] = {"particles.0.spacing=0.00142875", "particles.1.spacing=0.00142875"};
    const std::string fine[] = {"particles.0.spacing=0.0009525", "particles.1.spacing=0.0009525"};
    const Scene a = loadScene(sceneFile("dam_break_3d"), coarse), b = loadScene(sceneFile("dam_break_3d"), fine);
    const double budget = static_cast<double>(estimateScene(a, 2).memory.peak());
    const double fit = largestSpacingThatFits(b, 2, budget, false);
    EXPECT_NEAR(fit / 0.00142875, 1.0, 0.01);
    // Output: the same with the output's estimate.
    const double disk = static_cast<double>(estimateScene(a, 2).outputBytes);
    EXPECT_NEAR(largestSpacingThatFits(b, 2, disk, true) / 0.00142875, 1.0, 0.01);
    // A budget below what any run needs: none fits.
    EXPECT_EQ(largestSpacingThatFits(b, 2, 1000, false), 0.0);
}
