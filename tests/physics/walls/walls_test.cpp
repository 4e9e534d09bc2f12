// Walls and free surfaces: water at rest in a tank (scenes/walls/hydrostatic_tank_2d.toml), the channel flows of
// Morris, Fox & Zhu (1997) started from rest against their series solutions (scenes/walls/poiseuille_2d.toml,
// couette_2d.toml), delta-SPH's density diffusion on a hydrostatic state, Monaghan's repulsive wall, and the wall
// guard.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

fs::path scenePath(const char* name) {
    return sceneFile(name);
}

void runTo(Simulation<2>& sim, double t) {
    while (sim.time() < t - 1e-12)
        sim.step(t - sim.time());
}

// The fluid particles (the first fluidCount of the store) as (y, u) pairs.
struct Column {
    std::vector<double> y, u;
};
Column fluidProfile(const Simulation<2>& sim) {
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    Column c;
    for (std::size_t i = 0; i < fluid; ++i) {
        c.y.push_back(p.data(field::position, 1)[i]);
        c.u.push_back(p.data(field::velocity, 0)[i]);
    }
    return c;
}

double relativeL2(const Column& c, double (*exact)(double, double), double t) {
    double num = 0, den = 0;
    for (std::size_t k = 0; k < c.y.size(); ++k) {
        const double e = exact(c.y[k], t);
        num += (c.u[k] - e) * (c.u[k] - e);
        den += e * e;
    }
    return std::sqrt(num / den);
}

// Morris, Fox & Zhu (1997) eq. 22 and 21, the plates at y = 0 and y = L.
constexpr double kL = 1e-3, kNu = 1e-6, kF = 1e-4, kV0 = 1.25e-5;
double poiseuille(double y, double t) {
    double u = kF / (2 * kNu) * y * (kL - y);
    for (int n = 0; n < 200; ++n) {
        const double k = 2 * n + 1;
        u -= 4 * kF * kL * kL / (kNu * std::pow(std::numbers::pi, 3) * k * k * k) *
             std::sin(k * std::numbers::pi * y / kL) *
             std::exp(-k * k * std::numbers::pi * std::numbers::pi * kNu * t / (kL * kL));
    }
    return u;
}
double couette(double y, double t) {
    double u = kV0 * y / kL;
    for (int n = 1; n < 400; ++n)
        u += 2 * kV0 / (n * std::numbers::pi) * (n % 2 ? -1.0 : 1.0) * std::sin(n * std::numbers::pi * y / kL) *
             std::exp(-n * n * std::numbers::pi * std::numbers::pi * kNu * t / (kL * kL));
    return u;
}

} // namespace

TEST(HydrostaticTank, PressureFollowsRhoGDepthAndNothingLeaks) {
    // 20 x 20 particles of water 1 m deep behind dummy walls, released from the hydrostatic density: after 1 s (22
    // acoustic crossings 2 H / c0) the pressure error, the motion and the surface are what is left of the start-up
    // waves and of the discretisation. Measured (OMP_NUM_THREADS=2): mean |p - rho0 g (H - y)| = 0.56 % of rho0 g H,
    // max 1.3 % (at the free surface and the corners), |v| <= 0.009 m/s = 0.3 % of sqrt(g H); over 10 s the mean stays
    // below 0.5 % and the speed decays (README, Walls). Bounds: about twice those.
    Simulation<2> sim(buildSetup<2>(loadScene(scenePath("hydrostatic_tank_2d.toml"))));
    runTo(sim, 1.0);
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    ASSERT_EQ(fluid, 400u);
    const double rho0 = 1000, g = 9.81, H = 1.0, dx = 0.05;
    double meanErr = 0, maxErr = 0, vmax = 0, top = -1, topLow = 2;
    for (std::size_t i = 0; i < fluid; ++i) {
        const double x = p.data(field::position, 0)[i], y = p.data(field::position, 1)[i];
        const double err = std::abs(p.data(field::pressure)[i] - rho0 * g * (H - y)) / (rho0 * g * H);
        meanErr += err / static_cast<double>(fluid);
        maxErr = std::max(maxErr, err);
        vmax = std::max(vmax, std::hypot(p.data(field::velocity, 0)[i], p.data(field::velocity, 1)[i]));
        // Nothing left the tank's inside [0, 1] x [0, inf).
        EXPECT_GE(x, 0.0);
        EXPECT_LE(x, 1.0);
        EXPECT_GE(y, 0.0);
        if (y > H - dx) top = std::max(top, y), topLow = std::min(topLow, y); // the surface row
    }
    EXPECT_LT(meanErr, 0.01);
    EXPECT_LT(maxErr, 0.03);
    EXPECT_LT(vmax, 0.02);
    // A flat surface: the top row (at H - dx/2 = 0.975 initially) spread over less than a tenth of a spacing.
    EXPECT_LT(top - topLow, 0.1 * dx);
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(HydrostaticTank, DeltaSphFourtakasKeepsThePressureWithinHalfAPercentForTenSeconds) {
    // Issue 8's target: with delta-SPH in the Fourtakas form (the shipped scene: delta = 0.1, dummy walls, 20 x 20
    // particles), the pressure after 10 s (220 acoustic crossings) is within 0.5 % of rho0 g (H - y), as a mean over
    // the fluid (the bound is the issue's). Measured: mean 0.36 %, max 0.79 % (the surface row) at t = 10 s; 0.40 %
    // / 1.25 % at 5 s. ~20 s of the suite's time: the one long-run check of the walls.
    Simulation<2> sim(buildSetup<2>(loadScene(scenePath("hydrostatic_tank_2d.toml"))));
    runTo(sim, 10.0);
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    const double rho0 = 1000, g = 9.81, H = 1.0;
    double meanErr = 0;
    for (std::size_t i = 0; i < fluid; ++i) {
        const double y = p.data(field::position, 1)[i];
        meanErr += std::abs(p.data(field::pressure)[i] - rho0 * g * (H - y)) / (rho0 * g * H) / double(fluid);
    }
    EXPECT_LT(meanErr, 0.005);
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(HydrostaticTank, ThreeDimensionalTankIsHydrostaticToo) {
    // hydrostatic_tank_3d.toml at 8^3 water particles (dx = 1/8; the scene ships 10^3), t = 0.5 s (11 acoustic
    // crossings). Measured: mean pressure error 1.1 % of rho0 g H, max 2.6 %, |v| <= 0.034 m/s (at 10^3 and t = 1 s:
    // 0.63 %, 1.4 %). Bounds: about twice those; and nothing leaves the tank.
    const std::vector<std::string> sets{"particles.0.spacing=0.125", "particles.1.spacing=0.125",
                                        "particles.1.hi=[1.0, 1.25, 1.0]"};
    Simulation<3> sim(buildSetup<3>(loadScene(scenePath("hydrostatic_tank_3d.toml"), sets)));
    while (sim.time() < 0.5 - 1e-12)
        sim.step(0.5 - sim.time());
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    ASSERT_EQ(fluid, 512u);
    double meanErr = 0, maxErr = 0, vmax = 0;
    for (std::size_t i = 0; i < fluid; ++i) {
        const double y = p.data(field::position, 1)[i];
        const double err = std::abs(p.data(field::pressure)[i] - 1000 * 9.81 * (1 - y)) / (1000 * 9.81);
        meanErr += err / static_cast<double>(fluid);
        maxErr = std::max(maxErr, err);
        double v2 = 0;
        for (int d = 0; d < 3; ++d) {
            const double x = p.data(field::position, d)[i];
            v2 += p.data(field::velocity, d)[i] * p.data(field::velocity, d)[i];
            EXPECT_GE(x, 0.0);
            if (d != 1) {
                EXPECT_LE(x, 1.0);
            }
        }
        vmax = std::max(vmax, std::sqrt(v2));
    }
    EXPECT_LT(meanErr, 0.025);
    EXPECT_LT(maxErr, 0.05);
    EXPECT_LT(vmax, 0.07);
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(ChannelFlow, PoiseuilleFromRestFollowsTheSeries) {
    // 40 rows across the channel (8 columns, periodic), quintic h = dx, dummy no-slip walls, Morris viscosity without
    // its guard (viscous_eta = 0). Measured: L2 error 0.105 % at t = 0.1 s, 0.089 % from t = 0.2 s (the steady
    // state). With Morris's guard (viscous_eta = 0.1) it was 0.35 % rising to 0.73 %, the peak velocity 0.6 % high:
    // the guard's 0.6 % weaker viscosity (MomentumPass.MorrisLaplacianOfAQuadraticShearIsExactWithoutTheGuard). The
    // issue's bound: 1 %.
    const std::vector<std::string> sets{"particles.0.spacing=2.5e-5", "particles.1.spacing=2.5e-5",
                                        "particles.0.hi=[2e-4, 1e-3]", "particles.1.hi=[2e-4, 1e-3]",
                                        "domain.hi=[2e-4, 1.5e-3]"};
    Simulation<2> sim(buildSetup<2>(loadScene(scenePath("poiseuille_2d.toml"), sets)));
    for (double t : {0.1, 0.2, 0.3, 0.5}) {
        runTo(sim, t);
        const double err = relativeL2(fluidProfile(sim), poiseuille, t);
        std::printf("Poiseuille, 40 rows: L2 error %.3f %% at t = %.1f s\n", 100 * err, t);
        EXPECT_LT(err, 0.01) << "t = " << t;
    }
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(ChannelFlow, CouetteFromRestFollowsTheSeries) {
    // 20 rows as shipped (the upper plate a moving dummy wall, viscous_eta = 0). Measured: L2 error 0.32 % at
    // t = 0.05 s, 0.16 % at 0.1 s, 0.045 % at 0.3 s, 0.02 % in the steady state (with Morris's guard 0.1: 0.56, 0.41,
    // 0.13, 0.02 %; the steady linear profile has no Laplacian for the guard to weaken).
    Simulation<2> sim(buildSetup<2>(loadScene(scenePath("couette_2d.toml"))));
    for (double t : {0.05, 0.1, 0.3, 1.0}) {
        runTo(sim, t);
        const double err = relativeL2(fluidProfile(sim), couette, t);
        std::printf("Couette, 20 rows: L2 error %.3f %% at t = %.2f s\n", 100 * err, t);
        EXPECT_LT(err, 0.01) << "t = " << t;
    }
}

TEST(DensityDiffusion, FourtakasLeavesAHydrostaticStateAlone) {
    // At t = 0 the fluid is at rest with the hydrostatic density: the continuity term vanishes, so the density rate
    // is the diffusion alone. Molteni & Colagrossi's term diffuses the hydrostatic gradient itself (the free surface
    // and the floor truncate the Laplacian); the Fourtakas form subtracts it exactly: round-off only.
    auto rateWith = [](const char* form) {
        const std::vector<std::string> sets{std::string("passes.4.form=") + form};
        Simulation<2> sim(buildSetup<2>(loadScene(scenePath("hydrostatic_tank_2d.toml"), sets)));
        const auto& p = sim.particles();
        double worst = 0;
        for (std::size_t i = 0; i < p.size() - sim.setup().boundaryCount; ++i)
            worst = std::max(worst, std::abs(p.data(field::density_rate)[i]));
        return worst;
    };
    const double molteni = rateWith("molteni"), fourtakas = rateWith("fourtakas");
    // The hydrostatic density gradient is rho0 g / c0^2 = 5 kg/m^4; truncated at the surface, the Laplacian term
    // delta c0 h x (gradient / h) is of order 0.1 x 44 x 5 = 22 kg/m^3/s.
    EXPECT_GT(molteni, 1.0);
    EXPECT_LT(fourtakas, 1e-8 * molteni);
}

TEST(RepulsiveWall, ABallisticParticleBouncesBackToItsHeight) {
    // One particle dropped from y0 = 0.1 onto a row of wall points at y = 0 (spacing 0.01, r0 = 0.01) under g:
    // the Lennard-Jones force is conservative, so it stops short of the wall (where D/12 (r0/r)^12 ~ g y0: r ~ 0.93
    // r0) and climbs back to y0 (velocity Verlet at dt = 4e-5, 25 steps through the contact).
    // Off the symmetry line it would trade some of the fall for sideways motion between the points.
    SimulationSetup<2> s;
    s.particles = Particles<2>(1);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.data("position", 0)[0] = 0.0; // right above a wall point: the bounce stays vertical
    p.data("position", 1)[0] = 0.1;
    p.data("mass")[0] = 1;
    p.data("smoothing_length")[0] = 0.01;
    p.data("density")[0] = 1;
    RepulsiveWall wall;
    wall.strength = 5 * 9.81 * 0.1; // Liu & Liu: 5 g H
    wall.range = 0.01;
    auto points = std::make_shared<std::vector<std::array<double, 3>>>();
    for (int k = -20; k <= 20; ++k)
        points->push_back({0.01 * k, 0.0, 0.0});
    wall.points = points;
    // A single particle feels no pressure force (its only neighbour is itself): momentum gives g alone.
    s.passes = {EquationOfState{EosType::Isothermal, 1.0, 1.0, 1.0},
                Momentum{PressureForm::Symmetric, std::nullopt, 0.0, {0, -9.81, 0}}, wall};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = 4e-5;
    Simulation<2> sim(std::move(s));
    double lowest = 1, highestAfter = 0;
    bool bounced = false;
    while (sim.time() < 0.3) { // the fall takes sqrt(2 y0 / g) = 0.14 s; back up by 0.29 s
        sim.step();
        const double y = sim.particles().data(field::position, 1)[0];
        const double v = sim.particles().data(field::velocity, 1)[0];
        lowest = std::min(lowest, y);
        if (v > 0) bounced = true;
        if (bounced) highestAfter = std::max(highestAfter, y);
    }
    EXPECT_TRUE(bounced);
    EXPECT_GT(lowest, 0.005);
    EXPECT_LT(lowest, 0.01);
    EXPECT_NEAR(highestAfter, 0.1, 1e-3 * 0.1);
}

TEST(WallGuard, StopsAndCountsACrossingOrFailsOnIt) {
    // No wall pass at all: a particle moving at -1 toward the wall face x = 0 from x = 0.05 crosses it in a step of
    // 0.1; the guard puts it on the face, removes its velocity into the wall and counts it. Told to fail, it stops
    // the run naming the particle and the wall.
    auto make = [](bool fail) {
        SimulationSetup<2> s;
        s.particles = Particles<2>(1);
        auto& p = s.particles;
        for (const char* f : {"mass", "smoothing_length"})
            p.addField(f, FieldKind::Scalar);
        p.addField("velocity", FieldKind::Vector);
        p.data("position", 0)[0] = 0.05;
        p.data("position", 1)[0] = 0.5;
        p.data("velocity", 0)[0] = -1;
        p.data("velocity", 1)[0] = 0.25;
        p.data("mass")[0] = 1;
        p.data("smoothing_length")[0] = 0.01;
        s.timestep.dt = 0.1;
        s.walls.lo[0] = 0;
        s.walls.failOnCrossing = fail;
        s.health.energyJump = 0; // the guard takes the particle's kinetic energy into the wall
        return s;
    };
    Simulation<2> sim(make(false));
    sim.step();
    EXPECT_EQ(sim.wallCrossings(), 1);
    EXPECT_EQ(sim.particles().data(field::position, 0)[0], 0.0);
    EXPECT_EQ(sim.particles().data(field::velocity, 0)[0], 0.0);
    EXPECT_EQ(sim.particles().data(field::velocity, 1)[0], 0.25); // along the wall: untouched
    sim.step();
    EXPECT_EQ(sim.wallCrossings(), 1); // resting on the face is not a crossing
    Simulation<2> strict(make(true));
    try {
        strict.step();
        FAIL() << "expected HealthCheckFailed";
    } catch (const HealthCheckFailed& e) {
        EXPECT_EQ(e.cause(), HealthCheckFailed::Cause::WallCrossing);
        EXPECT_NE(std::string(e.what()).find("particle id 0 crossed the wall at position[0] = 0"), std::string::npos)
            << e.what();
    }
}

TEST(WallScenes, ContainerLaysTheKernelSupportOfWallParticles) {
    // The tank of hydrostatic_tank_2d.toml: 20 x 24 cells inside, walls on x_lo, x_hi, y_lo (open top), quintic h = dx:
    // ceil(3 h / dx) = 3 layers. (20 + 6) x (24 + 3) - 20 x 24 = 222 wall particles, on the lattice of the fluid.
    const auto setup = buildSetup<2>(loadScene(scenePath("hydrostatic_tank_2d.toml")));
    EXPECT_EQ(setup.boundaryCount, 222u);
    EXPECT_EQ(setup.particles.size(), 622u);
    EXPECT_EQ(setup.walls.lo[0], 0.0);
    EXPECT_EQ(setup.walls.hi[0], 1.0);
    EXPECT_EQ(setup.walls.lo[1], 0.0);
    EXPECT_TRUE(std::isinf(setup.walls.hi[1]));
    const auto& p = setup.particles;
    for (std::size_t i = 400; i < p.size(); ++i) {
        const double x = p.data(field::position, 0)[i], y = p.data(field::position, 1)[i];
        EXPECT_TRUE(x < 0 || x > 1 || y < 0) << i;
        EXPECT_NEAR(std::remainder(x - 0.025, 0.05), 0.0, 1e-9); // on the fluid's lattice
        EXPECT_NEAR(std::remainder(y - 0.025, 0.05), 0.0, 1e-9);
    }
    // The hydrostatic fluid: rho = rho0 (1 + rho0 g (H - y) / B)^(1/7), B = c0^2 rho0 / 7, c0 = 10 sqrt(2 g H).
    const double c0 = 10 * std::sqrt(2 * 9.81 * 1.0), B = c0 * c0 * 1000 / 7;
    for (std::size_t i = 0; i < 400; ++i) {
        const double y = p.data(field::position, 1)[i];
        EXPECT_NEAR(p.data(field::density)[i], 1000 * std::pow(1 + 1000 * 9.81 * (1 - y) / B, 1.0 / 7), 1e-9);
    }
}

TEST(WallScenes, BadWallSetupsAreRefusedWithTheFix) {
    const std::string base = R"(
[scene]
dimension = 2
end_time = 1.0
[time_step]
dt = 1e-4
[[particles]]
lo = [0.0, 0.0]
hi = [1.0, 1.0]
spacing = 0.1
density = 1000.0
smoothing_length_factor = 1.0
)";
    const std::string eos = "[[passes]]\ntype = \"equation_of_state\"\neos = \"tait\"\nrho0 = 1000.0\n";
    const std::string tank =
        "[[particles]]\ngenerator = \"container\"\nlo = [0.0, 0.0]\nhi = [1.0, 1.2]\nspacing = 0.1\ndensity = 1000.0\n"
        "smoothing_length_factor = 1.0\n";
    auto message = [](const std::string& text) {
        try {
            (void)buildSetup<2>(parseScene(text, "bad"));
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("(no error)");
    };
    auto expectMessage = [&](const std::string& text, const std::string& part) {
        const std::string m = message(text);
        EXPECT_NE(m.find(part), std::string::npos) << m;
    };
    // A dummy wall without the pass that sets its pressure.
    expectMessage(base + tank + eos + "c0 = 10.0\n",
                  "particles[1].boundary = \"dummy\": dummy wall particles take their pressure from the wall_pressure "
                  "pass; add a pass with type = \"wall_pressure\"");
    // The wall pass without walls.
    expectMessage(base + eos + "c0 = 10.0\n[[passes]]\ntype = \"wall_pressure\"\n",
                  "passes[1] (wall_pressure): no particle block has boundary = \"dummy\"");
    // c0 = "auto" with nothing to scale from.
    expectMessage(base + eos + "c0 = \"auto\"\n", "passes[0].c0 = \"auto\": no speed to scale it from");
    expectMessage(base + eos + "c0 = \"fast\"\n", "passes[0].c0 = \"fast\": must be a number or \"auto\"");
    // Diffusion before the continuity equation it adds to.
    expectMessage(base + eos + "c0 = 10.0\n[[passes]]\ntype = \"density_diffusion\"\n",
                  "passes[1] (density_diffusion): it adds to the continuity equation's density_rate; put a "
                  "continuity_density pass before it");
    // A container that the spacing does not divide, and a face that does not exist.
    std::string odd = tank;
    odd.replace(odd.find("hi = [1.0, 1.2]"), 15, "hi = [1.05, 1.2]");
    expectMessage(base + odd + eos + "c0 = 10.0\n[[passes]]\ntype = \"wall_pressure\"\n",
                  "particles[1].spacing = 0.1: must divide the container's inside into whole cells (axis 0");
    // A smoothing length so large that the default layer count overflows (found by the scene fuzzer): a range error.
    std::string huge = tank;
    huge.replace(huge.find("smoothing_length_factor = 1.0"), 29, "smoothing_length_factor = 1e124");
    expectMessage(base + huge + eos + "c0 = 10.0\n[[passes]]\ntype = \"wall_pressure\"\n",
                  "particles[1].layers: must be in [1, 64] (default ceil(kappa h / spacing) = 65");
    std::string face = tank + "walls = [\"x_lo\", \"y_low\"]\n";
    expectMessage(base + face + eos + "c0 = 10.0\n[[passes]]\ntype = \"wall_pressure\"\n",
                  "'y_low' is not a face; allowed: x_lo, x_hi, y_lo, y_hi; did you mean 'y_lo'?");
}

TEST(WallScenes, UnionOfBoxesFillsEachCellOnce) {
    // An L-shaped body of water in 3-D: a 10 x 5 x 10 slab and a 5 x 5 x 10 tower on it (spacing 0.1): 500 + 250
    // lattice points, none twice (the boxes share the face y = 0.5), on one lattice.
    const std::string text = R"(
[scene]
dimension = 3
end_time = 1.0
[time_step]
dt = 1e-4
[[particles]]
boxes = [{ lo = [0.0, 0.0, 0.0], hi = [1.0, 0.5, 1.0] }, { lo = [0.0, 0.5, 0.0], hi = [0.5, 1.0, 1.0] }]
spacing = 0.1
density = 1000.0
smoothing_length_factor = 1.0
[[passes]]
type = "summation_density"
)";
    const auto setup = buildSetup<3>(parseScene(text, "l_shape"));
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 750u);
    std::vector<std::array<long, 3>> cells;
    for (std::size_t i = 0; i < p.size(); ++i) {
        std::array<long, 3> c{};
        for (int d = 0; d < 3; ++d) {
            const double x = p.data(field::position, d)[i];
            c[static_cast<std::size_t>(d)] = std::lround((x - 0.05) / 0.1);
            EXPECT_NEAR(x, 0.05 + 0.1 * static_cast<double>(c[static_cast<std::size_t>(d)]), 1e-12);
        }
        EXPECT_TRUE(c[1] < 5 || c[0] < 5) << "outside the L at " << i;
        cells.push_back(c);
    }
    std::sort(cells.begin(), cells.end());
    EXPECT_EQ(std::adjacent_find(cells.begin(), cells.end()), cells.end());
}
