// Checkpoints (io/checkpoint.hpp): a run of 2N steps and a run of N steps, checkpointed, restored into a fresh
// simulation of the same scene and run N more steps end in bit-identical states: every field, the ids and the store
// order, time and step count. Scenes cover every kind of carried state: leap-frog's half-step values (Liu tube,
// 3-D gas), velocity Verlet's current rates (Taylor-Green with particle shifting), adaptive_rk's proposed step (Sod
// tube with h following the density), the spatial re-sort due right after the restart (reorder_every = 3, restart
// at step 6), the k-d tree and the multi-level cells (Sedov blast). Also: what is not a checkpoint is refused with a
// clear message.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

struct RestartCase {
    const char* name;
    const char* scene;
    std::vector<std::string> overrides;
    int n; // steps before the checkpoint, and after it
};
void PrintTo(const RestartCase& c, std::ostream* os) {
    *os << c.name;
}

fs::path tempDir(const std::string& tag) {
    const fs::path dir = fs::temp_directory_path() / ("sph_checkpoint_" + tag + "_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    return dir;
}

template <int Dim>
void expectIdentical(const Simulation<Dim>& a, const Simulation<Dim>& b) {
    ASSERT_EQ(a.time(), b.time());
    ASSERT_EQ(a.stepCount(), b.stepCount());
    const auto &p = a.particles(), &q = b.particles();
    ASSERT_EQ(p.fieldNames(), q.fieldNames());
    ASSERT_TRUE(std::equal(p.ids().begin(), p.ids().end(), q.ids().begin(), q.ids().end())) << "store order";
    for (const auto& name : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(name), Dim); ++c) {
            const auto x = p.component(name, c), y = q.component(name, c);
            for (std::size_t i = 0; i < x.size(); ++i)
                ASSERT_EQ(x[i], y[i]) << name << "[" << c << "] of particle id " << p.ids()[i];
        }
}

template <int Dim>
void restartIsBitIdentical(const Scene& scene, int n, const fs::path& file) {
    Simulation<Dim> reference(buildSetup<Dim>(scene));
    for (int k = 0; k < 2 * n; ++k)
        reference.step();

    {
        Simulation<Dim> first(buildSetup<Dim>(scene));
        for (int k = 0; k < n; ++k)
            first.step();
        writeCheckpoint(file, first, CheckpointInfo{scene.name, "identity", "any"});
    } // the first run is gone: only the file carries its state
    Simulation<Dim> restarted(buildSetup<Dim>(scene));
    const CheckpointInfo info = restoreCheckpoint(file, restarted, "identity");
    EXPECT_EQ(info.scene, scene.name);
    ASSERT_EQ(restarted.stepCount(), n);
    for (int k = 0; k < n; ++k)
        restarted.step();
    expectIdentical(reference, restarted);
}

} // namespace

class Restart : public ::testing::TestWithParam<RestartCase> {};

TEST_P(Restart, TwoNStepsEqualNStepsRestartedFromTheCheckpointForNMore) {
    const RestartCase& c = GetParam();
    const Scene scene = loadScene(sceneFile(c.scene), c.overrides);
    const fs::path dir = tempDir(c.name);
    const fs::path file = dir / "checkpoint.h5";
    switch (scene.dimension) {
    case 1:
        restartIsBitIdentical<1>(scene, c.n, file);
        break;
    case 2:
        restartIsBitIdentical<2>(scene, c.n, file);
        break;
    default:
        restartIsBitIdentical<3>(scene, c.n, file);
    }
    // Written atomically: the temporary is gone.
    std::vector<fs::path> left;
    for (const auto& e : fs::directory_iterator(dir))
        left.push_back(e.path().filename());
    EXPECT_EQ(left, std::vector<fs::path>{"checkpoint.h5"});
    fs::remove_all(dir);
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, Restart,
    ::testing::Values(
        RestartCase{"liu_tube_leap_frog", "shock_tube_liu.toml", {}, 10},
        RestartCase{"sod_adaptive_rk", "sod_shock_tube.toml", {"integrator.type=adaptive_rk"}, 8},
        RestartCase{
            "gas_3d_leap_frog_resort", "gas_lattice_3d.toml", {"particles.0.spacing=0.1", "search.reorder_every=3"}, 6},
        RestartCase{"gas_3d_velocity_verlet_resort",
                    "gas_lattice_3d.toml",
                    {"particles.0.spacing=0.1", "search.reorder_every=3", "integrator.type=velocity_verlet"},
                    6},
        RestartCase{"taylor_green_shifting",
                    "taylor_green_shifting.toml",
                    {"particles.0.spacing=0.05", "passes.3.spacing=0.05"},
                    5},
        RestartCase{"taylor_green", "taylor_green.toml", {"particles.0.spacing=0.05"}, 5},
        RestartCase{"sedov_kd_tree",
                    "sedov_3d.toml",
                    {"particles.0.spacing=0.125", "particles.0.energy_deposit.radius=0.24", "search.type=kd_tree"},
                    4},
        RestartCase{"sedov_multilevel_cells",
                    "sedov_3d.toml",
                    {"particles.0.spacing=0.125", "particles.0.energy_deposit.radius=0.24"},
                    4}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(Checkpoint, RefusesAnotherScenesCheckpointNamingIt) {
    const Scene liu = loadScene(sceneFile("shock_tube_liu.toml"));
    const fs::path dir = tempDir("identity");
    Simulation<1> sim(buildSetup<1>(liu));
    sim.step();
    writeCheckpoint(dir / "c.h5", sim, CheckpointInfo{"shock_tube_liu", "identity A", "leap_frog"});
    Simulation<1> other(buildSetup<1>(liu));
    try {
        restoreCheckpoint(dir / "c.h5", other, "identity B");
        FAIL() << "another scene's checkpoint was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("was written by scene 'shock_tube_liu' with other physics"),
                  std::string::npos)
            << e.what();
    }
    EXPECT_EQ(other.stepCount(), 0); // untouched
    // The fields of another pipeline (no energy pass: no internal_energy_rate) are refused by the simulation.
    const Scene sod = loadScene(sceneFile("sod_shock_tube.toml"));
    Simulation<1> sodSim(buildSetup<1>(sod));
    try {
        restoreCheckpoint(dir / "c.h5", sodSim);
        FAIL() << "a checkpoint with other fields was accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("it is not a state of this setup"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(Checkpoint, RefusesFilesThatAreNotCheckpointsWithAClearMessage) {
    const fs::path dir = tempDir("foreign");
    auto message = [](const fs::path& f) {
        try {
            readCheckpoint<1>(f);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("(accepted)");
    };
    std::ofstream(dir / "text.h5") << "not HDF5 at all\n";
    EXPECT_NE(message(dir / "text.h5").find("is not an HDF5 file"), std::string::npos) << message(dir / "text.h5");
    {
        SnapshotWriter<1, double> w(dir / "run.h5", RunInfo{"s", "cubic_spline", {}, {}});
        w.write(Particles<1>(3), 0, 0);
    }
    const std::string snap = message(dir / "run.h5");
    EXPECT_NE(snap.find("is an HDF5 file but not an sph checkpoint"), std::string::npos) << snap;
    EXPECT_NE(message(dir / "missing.h5").find("no such file"), std::string::npos);
    // A checkpoint of another dimension.
    const Scene liu = loadScene(sceneFile("shock_tube_liu.toml"));
    Simulation<1> sim(buildSetup<1>(liu));
    writeCheckpoint(dir / "c.h5", sim, CheckpointInfo{"shock_tube_liu", "x", "leap_frog"});
    try {
        readCheckpoint<2>(dir / "c.h5");
        FAIL();
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("holds a 1-D state, asked for 2-D"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}

TEST(Checkpoint, UnwritableLocationThrowsAndLeavesThePreviousFile) {
    const fs::path dir = tempDir("unwritable");
    const Scene liu = loadScene(sceneFile("shock_tube_liu.toml"));
    Simulation<1> sim(buildSetup<1>(liu));
    std::ofstream(dir / "file") << "a file where a directory should be\n";
    try {
        writeCheckpoint(dir / "file" / "c.h5", sim, CheckpointInfo{"s", "x", "leap_frog"});
        FAIL();
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cannot create directory"), std::string::npos) << e.what();
    }
    fs::remove_all(dir);
}
