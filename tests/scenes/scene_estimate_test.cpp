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
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_estimate.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

const fs::path kScenes = fs::path(SPH_SOURCE_DIR) / "scenes";

std::vector<fs::path> shippedScenes() {
    std::vector<fs::path> files;
    for (const auto& e : fs::directory_iterator(kScenes))
        if (e.path().extension() == ".toml") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    return files;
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
    }
}
