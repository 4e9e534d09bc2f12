// Scene files: the built-in scenes parse and build, overrides, and every kind of bad input names its key.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"
#include "tests/support/scene_files.hpp"

namespace fs = std::filesystem;
using sph::Scene;

namespace {

const fs::path kScenes = fs::path(SPH_SOURCE_DIR) / "scenes";

std::vector<fs::path> builtinScenes() {
    return shippedSceneFiles();
}

std::size_t particleCount(const Scene& s) {
    switch (s.dimension) {
    case 1:
        return sph::buildSetup<1>(s).particles.size();
    case 2:
        return sph::buildSetup<2>(s).particles.size();
    default:
        return sph::buildSetup<3>(s).particles.size();
    }
}

// A small valid 1-D scene; tests break one thing at a time.
const char* kMinimal = R"(
[scene]
dimension = 1
end_time = 0.1
[time_step]
dt = 0.01
[[particles]]
lo = [0.0]
hi = [1.0]
spacing = 0.1
density = 2.0
internal_energy = 1.0
smoothing_length_factor = 1.5
[[passes]]
type = "summation_density"
[[passes]]
type = "equation_of_state"
gamma = 1.4
[[passes]]
type = "momentum"
artificial_viscosity = { alpha = 1.0, beta = 1.0 }
)";

Scene minimal(std::vector<std::string> overrides = {}) {
    return sph::parseScene(kMinimal, "minimal", overrides);
}

// Parses text (or the minimal scene with overrides) expecting InvalidArgument; returns the message.
std::string errorOf(const std::string& text, std::vector<std::string> overrides = {}) {
    try {
        const Scene s = sph::parseScene(text, "test", overrides);
        (void)particleCount(s);
    } catch (const sph::InvalidArgument& e) {
        return e.what();
    }
    ADD_FAILURE() << "expected sph::InvalidArgument for:\n" << text;
    return "";
}
std::string overrideError(std::vector<std::string> overrides) {
    return errorOf(kMinimal, std::move(overrides));
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
    const std::size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    return text.replace(at, from.size(), to);
}

#define EXPECT_CONTAINS(text, part) EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

} // namespace

TEST(Scene, EveryBuiltinSceneParsesAndBuilds) {
    const auto files = builtinScenes();
    std::set<std::string> names;
    for (const auto& f : files)
        names.insert(f.stem().string());
    EXPECT_TRUE(names.count("shock_tube_liu") && names.count("sod_shock_tube") && names.count("gas_lattice_3d"));
    for (const auto& f : files) {
        SCOPED_TRACE(f.string());
        const Scene s = sph::loadScene(f);
        EXPECT_EQ(s.name, f.stem().string()) << "built-in scenes are named after their file";
        EXPECT_FALSE(s.description.empty());
        EXPECT_GT(particleCount(s), 0u);
    }
}

TEST(Scene, LiuShockTubeHasTheParticlesOfTheBook) {
    const Scene s = sph::loadScene(sceneFile("shock_tube_liu"));
    EXPECT_EQ(s.dimension, 1);
    EXPECT_EQ(s.endTime, 0.2);
    EXPECT_EQ(s.output.interval, 0.05);
    ASSERT_TRUE(s.verification.riemann.has_value());
    EXPECT_EQ(s.verification.riemann->right.rho, 0.25);
    EXPECT_EQ(s.verification.riemann->right.p, 0.1795);
    const auto setup = sph::buildSetup<1>(s);
    const auto& p = setup.particles;
    // 400 moving particles, then the fixed walls: 17 beyond x = -0.6 and 5 beyond x = 0.6 (2h of support).
    ASSERT_EQ(p.size(), 422u);
    ASSERT_EQ(setup.boundaryCount, 22u);
    for (std::size_t k = 0; k < 17; ++k)
        EXPECT_NEAR(p.positions()[0][400 + k], -0.6 - (17.0 - k) * 0.001875, 1e-15);
    for (std::size_t k = 0; k < 5; ++k)
        EXPECT_NEAR(p.positions()[0][417 + k], 0.6 + (k + 1.0) * 0.0075, 1e-15);
    const auto x = p.positions()[0];
    const double dxl = 0.001875, dxr = 0.0075;
    // Left: x_k = -0.6 + k dx (k = 0..319); right: x_k = (k + 1) dx (k = 0..79).
    EXPECT_NEAR(x[0], -0.6, 1e-15);
    EXPECT_NEAR(x[319], -0.6 + 319 * dxl, 1e-15);
    EXPECT_NEAR(x[319], -dxl, 1e-15) << "the last left particle sits one spacing before the interface";
    EXPECT_NEAR(x[320], dxr, 1e-15) << "the first right particle sits one spacing after it";
    EXPECT_NEAR(x[399], 0.6, 1e-15);
    for (std::size_t i = 1; i < 400; ++i)
        ASSERT_GT(x[i], x[i - 1]);
    for (std::size_t i = 0; i < 400; ++i) {
        const bool left = i < 320;
        ASSERT_EQ(p.scalar("mass")[i], 0.001875);
        ASSERT_EQ(p.scalar("density")[i], left ? 1.0 : 0.25);
        ASSERT_EQ(p.scalar("internal_energy")[i], left ? 2.5 : 1.795);
        ASSERT_EQ(p.scalar("smoothing_length")[i], 0.015);
        ASSERT_EQ(p.component("velocity", 0)[i], 0.0);
    }
    ASSERT_EQ(setup.passes.size(), 4u);
    EXPECT_TRUE(std::holds_alternative<sph::SummationDensity>(setup.passes[0]));
    const auto& eos = std::get<sph::EquationOfState>(setup.passes[1]);
    EXPECT_EQ(eos.type, sph::EosType::IdealGas);
    EXPECT_EQ(eos.gamma, 1.4);
    const auto& mom = std::get<sph::Momentum>(setup.passes[2]);
    ASSERT_TRUE(mom.artificialViscosity.has_value());
    EXPECT_EQ(mom.artificialViscosity->alpha, 1.0);
    EXPECT_EQ(mom.artificialViscosity->beta, 1.0);
    EXPECT_TRUE(std::holds_alternative<sph::Energy>(setup.passes[3]));
    EXPECT_EQ(setup.kernel, sph::KernelType::CubicSpline);
    EXPECT_EQ(setup.integrator, sph::IntegratorType::LeapFrog);
    EXPECT_EQ(setup.timestep.mode, sph::TimeStepMode::Fixed);
    EXPECT_EQ(setup.timestep.dt, 0.005);
    EXPECT_FALSE(setup.box.bounded(0)) << "no [domain]: unbounded";
    EXPECT_EQ(setup.scene, "shock_tube_liu");
}

TEST(Scene, SodTubeIsEqualMassAndConvertsPressures) {
    const auto setup = sph::buildSetup<1>(sph::loadScene(sceneFile("sod_shock_tube")));
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 356u + 44u + 8u + 6u);
    ASSERT_EQ(setup.boundaryCount, 14u);
    for (std::size_t i = 0; i < p.size(); ++i) {
        const bool left = i < 356 || (i >= 400 && i < 408);
        ASSERT_NEAR(p.scalar("mass")[i], 0.001875, 1e-17) << "default mass = density * spacing";
        // e = p / ((gamma - 1) rho): 1 / 0.4 = 2.5 and 0.1 / (0.4 * 0.125) = 2
        ASSERT_NEAR(p.scalar("internal_energy")[i], left ? 2.5 : 2.0, 1e-14);
        ASSERT_NEAR(p.scalar("smoothing_length")[i], left ? 0.00375 : 0.03, 1e-17);
    }
}

TEST(Scene, GasLatticeIsAPeriodicCubeWithASoundWave) {
    const auto setup = sph::buildSetup<3>(sph::loadScene(sceneFile("gas_lattice_3d")));
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 8000u);
    for (int d = 0; d < 3; ++d)
        EXPECT_TRUE(setup.box.periodic[d]);
    const auto x = p.positions();
    const auto v = p.vector("velocity");
    double vmax = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        for (int d = 0; d < 3; ++d)
            ASSERT_TRUE(x[d][i] > 0 && x[d][i] < 1);
        ASSERT_NEAR(v[0][i], 0.01 * std::sin(2 * M_PI * x[0][i]), 1e-15);
        ASSERT_EQ(v[1][i], 0.0);
        vmax = std::max(vmax, std::abs(v[0][i]));
    }
    EXPECT_GT(vmax, 0.009);
}

TEST(Scene, DefaultsAndGeneratedValues) {
    const Scene s = minimal();
    EXPECT_EQ(s.name, "minimal") << "default name: the file stem";
    EXPECT_EQ(s.maxSteps, 0);
    EXPECT_EQ(s.output.file, "run.h5");
    EXPECT_TRUE(s.output.fields.empty());
    EXPECT_FALSE(s.verification.riemann.has_value());
    EXPECT_EQ(s.distributed.rebalanceImbalance, 1.2) << "[distributed], read by a run on several ranks";
    EXPECT_EQ(s.distributed.haloMargin, 0.5);
    const auto setup = sph::buildSetup<1>(s);
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 10u);
    EXPECT_NEAR(p.positions()[0][0], 0.05, 1e-15) << "offset 0.5: cell-centred";
    EXPECT_NEAR(p.positions()[0][9], 0.95, 1e-15);
    EXPECT_NEAR(p.scalar("mass")[0], 0.2, 1e-15) << "density * spacing^dimension";
    EXPECT_NEAR(p.scalar("smoothing_length")[0], 0.15, 1e-15);
    EXPECT_EQ(setup.search, sph::SearchType::SortedCells);
    EXPECT_EQ(setup.hsym, sph::HSymmetrisation::ArithmeticMean);
    EXPECT_EQ(setup.reorderEvery, 10);
    const auto& av = *std::get<sph::Momentum>(setup.passes[2]).artificialViscosity;
    EXPECT_EQ(av.eta, 0.1);
    EXPECT_THROW(sph::buildSetup<2>(s), sph::InvalidArgument) << "a 1-D scene";
}

TEST(Scene, LatticeIn2DAndRandomBlocksAreReproducibleAndInside) {
    const std::string text = R"(
[scene]
dimension = 2
max_steps = 5
[time_step]
mode = "adaptive"
[domain]
lo = [0.0, 0.0]
hi = [2.0, 1.0]
periodic = [true, false]
[[particles]]
lo = [0.0, 0.0]
hi = [1.0, 1.0]
spacing = 0.25
jitter = 0.2
density = 1.0
smoothing_length = 0.3
velocity = [1.0, -1.0]
[[particles]]
generator = "random"
lo = [1.0, 0.0]
hi = [2.0, 1.0]
count = 50
seed = 7
density = 1.0
smoothing_length_factor = 1.0
[[passes]]
type = "summation_density"
)";
    const Scene s = sph::parseScene(text, "two");
    EXPECT_TRUE(std::isinf(s.endTime)) << "max_steps alone: no end time";
    const auto a = sph::buildSetup<2>(s);
    const auto b = sph::buildSetup<2>(s);
    ASSERT_EQ(a.particles.size(), 16u + 50u);
    const auto xa = a.particles.positions(), xb = b.particles.positions();
    for (std::size_t i = 0; i < a.particles.size(); ++i)
        for (int d = 0; d < 2; ++d)
            ASSERT_EQ(xa[d][i], xb[d][i]) << "the seed fixes every position";
    // Lattice with jitter: within 0.2 spacing of the cell centres; random: inside its block.
    for (std::size_t i = 0; i < 16; ++i) {
        const double cx = 0.125 + 0.25 * double(i % 4), cy = 0.125 + 0.25 * double(i / 4);
        EXPECT_LE(std::abs(xa[0][i] - cx), 0.05 + 1e-15);
        EXPECT_LE(std::abs(xa[1][i] - cy), 0.05 + 1e-15);
        EXPECT_EQ(a.particles.component("velocity", 1)[i], -1.0);
    }
    for (std::size_t i = 16; i < 66; ++i) {
        EXPECT_TRUE(xa[0][i] >= 1 && xa[0][i] < 2 && xa[1][i] >= 0 && xa[1][i] < 1);
        EXPECT_NEAR(a.particles.scalar("mass")[i], 1.0 / 50, 1e-15) << "density * volume / count";
        EXPECT_NEAR(a.particles.scalar("smoothing_length")[i], std::sqrt(1.0 / 50), 1e-15) << "mean spacing";
    }
    EXPECT_FALSE(a.particles.hasField("internal_energy")) << "no energy given and no ideal gas";
    const auto other = sph::buildSetup<2>(sph::parseScene(text, "two", std::vector<std::string>{"particles.1.seed=8"}));
    EXPECT_NE(other.particles.positions()[0][20], xa[0][20]);
    EXPECT_TRUE(a.box.periodic[0] && !a.box.periodic[1]);
}

TEST(Scene, OverridesChangeValues) {
    const std::vector<std::string> o = {"time_step.dt=0.001",
                                        "passes.2.artificial_viscosity.alpha=0.5",
                                        "particles.0.spacing=0.05",
                                        "kernel.type=wendland_c2", // bare word; creates the [kernel] table
                                        "scene.name=\"renamed\"",
                                        R"(scene.description="tab\there \"q\" back\\slash")",
                                        "output.fields=[\"density\", \"pressure\"]",
                                        "passes.2.body_force=[-9.81]",
                                        "particles.0.velocity=[0.0]",
                                        "particles.0.velocity.0=3",      // an array element
                                        "distributed.halo_margin=0.25"}; // creates the [distributed] table
    const Scene s = minimal(o);
    EXPECT_EQ(s.name, "renamed");
    EXPECT_EQ(s.distributed.haloMargin, 0.25);
    EXPECT_EQ(s.distributed.rebalanceImbalance, 1.2);
    EXPECT_EQ(s.output.fields, (std::vector<std::string>{"density", "pressure"}));
    const auto setup = sph::buildSetup<1>(s);
    EXPECT_EQ(setup.timestep.dt, 0.001);
    EXPECT_EQ(std::get<sph::Momentum>(setup.passes[2]).artificialViscosity->alpha, 0.5);
    EXPECT_EQ(std::get<sph::Momentum>(setup.passes[2]).bodyForce[0], -9.81);
    EXPECT_EQ(setup.particles.size(), 20u);
    EXPECT_EQ(setup.particles.component("velocity", 0)[0], 3.0);
    EXPECT_EQ(setup.kernel, sph::KernelType::WendlandC2);
    // The merged table is the scene: written out and read back, it builds the same run.
    const Scene again = sph::parseScene(sph::sceneToml(s), "again");
    const auto setup2 = sph::buildSetup<1>(again);
    EXPECT_EQ(again.name, "renamed");
    EXPECT_EQ(s.description, "tab\there \"q\" back\\slash");
    EXPECT_EQ(again.description, s.description);
    ASSERT_EQ(setup2.particles.size(), setup.particles.size());
    for (std::size_t i = 0; i < setup.particles.size(); ++i)
        ASSERT_EQ(setup2.particles.positions()[0][i], setup.particles.positions()[0][i]);
    EXPECT_EQ(setup2.timestep.dt, 0.001);
}

TEST(Scene, BadOverridesNameTheKey) {
    EXPECT_CONTAINS(overrideError({"time_step.dtt=1"}), "time_step.dtt");
    EXPECT_CONTAINS(overrideError({"time_step.dtt=1"}), "did you mean 'dt'?");
    EXPECT_CONTAINS(overrideError({"time_step.dt=abc"}), "time_step.dt = \"abc\": expected a number");
    EXPECT_CONTAINS(overrideError({"passes.9.type=energy"}), "index 9 is out of range");
    EXPECT_CONTAINS(overrideError({"passes.x.type=energy"}), "expected an index");
    EXPECT_CONTAINS(overrideError({"particles.0.spacing.x=1"}), "not a table");
    EXPECT_CONTAINS(overrideError({"time_step.dt"}), "expected key=value");
    EXPECT_CONTAINS(overrideError({"passes.0.gamma=1.4"}), "unknown key 'gamma' in passes[0]");
    EXPECT_CONTAINS(overrideError({"kernal.type=gaussian"}), "did you mean 'kernel'?");
    EXPECT_CONTAINS(overrideError({"verification.riemann.left.density=1"}),
                    "missing required key 'verification.riemann.left.pressure'");
}

TEST(Scene, UnknownKeysAreErrorsWithASuggestion) {
    const std::string top = errorOf(std::string(kMinimal) + "[kernal]\ntype = \"gaussian\"\n");
    EXPECT_CONTAINS(top, "unknown key 'kernal' at the top level; did you mean 'kernel'?");
    EXPECT_CONTAINS(top, "allowed keys: scene, kernel");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "dimension = 1", "dimension = 1\ndimention = 2")),
                    "unknown key 'dimention' in [scene]; did you mean 'dimension'?");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "spacing = 0.1", "spacing = 0.1\nspacng = 0.1")),
                    "in particles[0]; did you mean 'spacing'?");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "alpha = 1.0", "alpah = 1.0")),
                    "unknown key 'alpah' in passes[2].artificial_viscosity; did you mean 'alpha'?");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "gamma = 1.4", "gamma = 1.4\nrho0 = 1.0")),
                    "unknown key 'rho0' in passes[1] (type = \"equation_of_state\", eos = \"ideal_gas\")");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "type = \"summation_density\"", "type = \"sumation_density\"")),
                    "passes[0].type = \"sumation_density\": must be one of");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "type = \"summation_density\"", "type = \"sumation_density\"")),
                    "did you mean 'summation_density'?");
    EXPECT_CONTAINS(overrideError({"kernel.type=cubic"}), "kernel.type = \"cubic\": must be one of cubic_spline");
    EXPECT_CONTAINS(overrideError({"search.type=kdtree"}), "did you mean 'kd_tree'?");
    EXPECT_CONTAINS(overrideError({"integrator.type=leapfrog"}), "did you mean 'leap_frog'?");
}

TEST(Scene, MissingRequiredKeys) {
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "dimension = 1", "")), "missing required key 'scene.dimension'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "end_time = 0.1", "")), "missing required key 'scene.end_time'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "density = 2.0", "")), "missing required key 'particles[0].density'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "smoothing_length_factor = 1.5", "")),
                    "missing required key 'particles[0].smoothing_length'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "dt = 0.01", "")), "missing required key 'time_step.dt'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "spacing = 0.1", "")), "missing required key 'particles[0].spacing'");
    EXPECT_CONTAINS(errorOf(replaced(kMinimal, "[[passes]]\ntype = \"summation_density\"", "[[passes]]")),
                    "missing required key 'passes[0].type'");
    EXPECT_CONTAINS(errorOf("[scene]\ndimension = 1\nend_time = 1.0\n[time_step]\ndt = 0.1\n[[passes]]\n"
                            "type = \"summation_density\"\n"),
                    "missing required [[particles]] block");
    EXPECT_CONTAINS(errorOf(std::string(kMinimal) + "[verification]\nriemann = { left = { density = 1.0, pressure "
                                                    "= 1.0 } }\n"),
                    "missing required key 'verification.riemann.right'");
    const std::string syntax = errorOf("[scene]\ndimension = 1\nend_time = = 1\n");
    EXPECT_CONTAINS(syntax, "test:3:");
    EXPECT_CONTAINS(syntax, "TOML syntax error");
    EXPECT_CONTAINS(overrideError({"particles.0.velocity.0=3"}), "does not exist");
}

TEST(Scene, OutOfRangeValuesNameKeyAndValue) {
    EXPECT_CONTAINS(overrideError({"passes.2.artificial_viscosity.alpha=-1"}),
                    "passes[2].artificial_viscosity.alpha = -1: must be >= 0");
    EXPECT_CONTAINS(overrideError({"scene.dimension=4"}), "scene.dimension = 4: must be 1, 2 or 3");
    EXPECT_CONTAINS(overrideError({"passes.1.gamma=1.0"}), "passes[1].gamma = 1.0: the ideal gas needs gamma > 1");
    EXPECT_CONTAINS(overrideError({"particles.0.spacing=-0.1"}), "particles[0].spacing = -0.1: must be > 0");
    EXPECT_CONTAINS(overrideError({"particles.0.spacing=5.0"}), "is larger than the block");
    EXPECT_CONTAINS(overrideError({"particles.0.lo=[0.0, 0.0]"}), "expected an array of 1 number");
    EXPECT_CONTAINS(overrideError({"particles.0.hi=[-1.0]"}), "particles[0].hi = [ -1.0 ]: must exceed");
    EXPECT_CONTAINS(overrideError({"particles.0.jitter=0.7"}), "particles[0].jitter = 0.7: must be in [0, 0.5)");
    EXPECT_CONTAINS(overrideError({"particles.0.pressure=1.0"}), "either internal_energy or pressure");
    EXPECT_CONTAINS(overrideError({"particles.0.smoothing_length=0.1"}), "not both");
    EXPECT_CONTAINS(overrideError({"time_step.dt=0"}), "time_step.dt = 0: must be > 0");
    EXPECT_CONTAINS(overrideError({"time_step.dt_max=-1"}), "time_step.dt_max = -1: must exceed");
    EXPECT_CONTAINS(overrideError({"time_step.mode=adaptiv"}), "did you mean 'adaptive'?");
    EXPECT_CONTAINS(overrideError({"output.every=10", "output.interval=0.1"}), "set only one of output.every");
    EXPECT_CONTAINS(overrideError({"output.file=\"/tmp/x.h5\""}), "output.file = \"/tmp/x.h5\": must be a relative");
    EXPECT_CONTAINS(overrideError({"scene.max_steps=1.5"}), "scene.max_steps = 1.5: expected an integer");
    EXPECT_CONTAINS(overrideError({"domain.lo=[0.5]", "domain.hi=[1.0]"}), "lies outside the [domain]");
    EXPECT_CONTAINS(overrideError({"domain.lo=[2.0]", "domain.hi=[1.0]"}), "domain.hi = [ 1.0 ]: must exceed");
    EXPECT_CONTAINS(overrideError({"passes.0.type=equation_of_state", "passes.0.eos=tate"}),
                    "passes[0].eos = \"tate\": must be one of ideal_gas, tait, isothermal; did you mean 'tait'?");
    // A pressure needs an ideal-gas equation of state to become an internal energy.
    const std::string noGas =
        replaced(replaced(kMinimal, "internal_energy = 1.0", "pressure = 1.0"), "gamma = 1.4", "eos = \"isothermal\"");
    EXPECT_CONTAINS(errorOf(noGas), "particles[0].pressure = 1.0: converting a pressure");
    // Vacuum-generating Riemann states are rejected by the exact solver.
    EXPECT_CONTAINS(errorOf(std::string(kMinimal) +
                            "[verification]\nriemann = { left = { density = 1.0, velocity = "
                            "-10.0, pressure = 0.1 }, right = { density = 1.0, velocity = 10.0, "
                            "pressure = 0.1 } }\n"),
                    "verification.riemann: the exact solver rejects");
}

TEST(Scene, LoadSceneNamesTheFile) {
    try {
        sph::loadScene(sceneFile("shock_tube_liu"), std::vector<std::string>{"time_step.dt=-1"});
        FAIL() << "expected a throw";
    } catch (const sph::InvalidArgument& e) {
        EXPECT_CONTAINS(e.what(), "shock_tube_liu.toml: time_step.dt = -1: must be > 0");
    }
    EXPECT_THROW(sph::loadScene(kScenes / "no_such_scene.toml"), sph::InvalidArgument);
}

// Every ```toml example of scenes/README.md is valid: completed with the required sections it lacks, it parses
// and builds in some dimension.
TEST(Scene, ReadmeExamplesAreValid) {
    std::ifstream in(kScenes / "README.md");
    ASSERT_TRUE(in) << "scenes/README.md";
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    std::vector<std::string> blocks;
    for (std::size_t at = text.find("```toml\n"); at != std::string::npos; at = text.find("```toml\n", at)) {
        at += 8;
        const std::size_t end = text.find("```", at);
        ASSERT_NE(end, std::string::npos);
        blocks.push_back(text.substr(at, end - at));
        at = end + 3;
    }
    EXPECT_GE(blocks.size(), 12u);
    for (const std::string& block : blocks) {
        const toml::table fragment = toml::parse(block);
        std::string lastError;
        bool ok = false;
        for (int dim = 1; dim <= 3 && !ok; ++dim) {
            const std::string zeros = dim == 1 ? "[0.0]" : dim == 2 ? "[0.0, 0.0]" : "[0.0, 0.0, 0.0]";
            const std::string ones = dim == 1 ? "[1.0]" : dim == 2 ? "[1.0, 1.0]" : "[1.0, 1.0, 1.0]";
            std::string scene = block;
            if (!fragment.contains("scene"))
                scene += "\n[scene]\ndimension = " + std::to_string(dim) + "\nend_time = 1.0\n";
            if (!fragment.contains("time_step")) scene += "\n[time_step]\ndt = 0.1\n";
            if (!fragment.contains("particles"))
                scene += "\n[[particles]]\nlo = " + zeros + "\nhi = " + ones +
                         "\nspacing = 0.25\ndensity = 1.0\nsmoothing_length = 0.3\n";
            if (!fragment.contains("passes"))
                scene += "\n[[passes]]\ntype = \"summation_density\"\n[[passes]]\ntype = \"equation_of_state\"\n";
            try {
                const Scene s = sph::parseScene(scene, "readme");
                (void)particleCount(s);
                ok = true;
            } catch (const sph::InvalidArgument& e) {
                lastError = e.what();
            }
        }
        EXPECT_TRUE(ok) << block << "\nlast error: " << lastError;
    }
}

TEST(Scene, CorrectionAndSolidPassesParseWithTheirChecks) {
    const std::string solid =
        replaced(kMinimal, "[[passes]]\ntype = \"momentum\"\nartificial_viscosity = { alpha = 1.0, beta = 1.0 }",
                 "[[passes]]\ntype = \"gradient_correction\"\nform = \"cspm\"\n"
                 "[[passes]]\ntype = \"elastic_stress\"\nshear_modulus = 2.0\ncorrected_gradient = true\n"
                 "[[passes]]\ntype = \"xsph\"\nepsilon = 0.25\n"
                 "[[passes]]\ntype = \"stress_momentum\"\ncorrected_gradient = true\n"
                 "artificial_stress = { epsilon = 0.2, spacing = 0.1 }");
    const auto setup = sph::buildSetup<1>(sph::parseScene(solid, "solid"));
    ASSERT_EQ(setup.passes.size(), 6u);
    const auto& gc = std::get<sph::GradientCorrection>(setup.passes[2]);
    EXPECT_EQ(gc.form, sph::GradientCorrectionForm::Cspm);
    const auto& el = std::get<sph::ElasticStress>(setup.passes[3]);
    EXPECT_EQ(el.shearModulus, 2.0);
    EXPECT_TRUE(el.correctedGradient);
    EXPECT_EQ(std::get<sph::Xsph>(setup.passes[4]).epsilon, 0.25);
    const auto& sm = std::get<sph::StressMomentum>(setup.passes[5]);
    EXPECT_TRUE(sm.deviatoric); // an elastic_stress pass exists, so the momentum includes S
    ASSERT_TRUE(sm.artificialStress);
    EXPECT_EQ(sm.artificialStress->epsilon, 0.2);
    EXPECT_EQ(sm.artificialStress->exponent, 4.0);
    EXPECT_EQ(sm.artificialStress->spacing, 0.1);

    EXPECT_CONTAINS(errorOf(replaced(solid, "shear_modulus = 2.0\n", "")), "passes[3].shear_modulus");
    EXPECT_CONTAINS(errorOf(replaced(solid, "shear_modulus = 2.0", "shear_modulus = -1")),
                    "passes[3].shear_modulus = -1: must be > 0");
    EXPECT_CONTAINS(errorOf(replaced(solid, "spacing = 0.1", "spasing = 0.1")), "did you mean 'spacing'");
    EXPECT_CONTAINS(errorOf(replaced(solid, "{ epsilon = 0.2, spacing = 0.1 }", "{ epsilon = 0.2 }")),
                    "passes[5].artificial_stress.spacing");
    EXPECT_CONTAINS(errorOf(replaced(solid, "epsilon = 0.25", "epsilon = 1.5")),
                    "passes[4].epsilon = 1.5: must be in [0, 1]");
    EXPECT_CONTAINS(errorOf(replaced(solid, "form = \"cspm\"", "form = \"cspn\"")), "did you mean 'cspm'");
}
