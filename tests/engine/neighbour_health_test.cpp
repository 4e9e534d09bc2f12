// Health checks of the neighbour count (HealthChecks::neighbourExplosion, neighbourCollapse): a particle whose
// neighbour count explodes, and a mean count that collapses, stop the run naming the particle or the mean, the bound
// and the likely cause; a healthy run with the same bounds goes on. A periodic 2-D lattice, h = 1.3 dx with the cubic
// spline (support 2.6 dx: about 21 neighbours each).
#include <gtest/gtest.h>

#include <string>

#include "scenes/scene.hpp"
#include "tests/support/lattice.hpp"

using namespace sph;

namespace {

SimulationSetup<2> gasLattice() {
    constexpr int n = 60;
    constexpr double dx = 1.0 / n;
    SimulationSetup<2> s;
    s.particles = test::lattice2d(n, n, dx, 1.0, 1.3);
    s.box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    EquationOfState eos;
    eos.type = EosType::Isothermal;
    s.passes = {SummationDensity{}, eos, Momentum{}};
    s.timestep.dt = 1e-4;
    return s;
}

std::string failure(Simulation<2>& sim) {
    try {
        for (int k = 0; k < 3; ++k)
            sim.step();
    } catch (const HealthCheckFailed& e) {
        EXPECT_EQ(e.cause(), HealthCheckFailed::Cause::NeighbourCount) << e.what();
        return e.what();
    }
    return "";
}

} // namespace

TEST(NeighbourHealth, AHealthyLatticeRunsOn) {
    Simulation<2> sim(gasLattice());
    EXPECT_EQ(failure(sim), "");
}

TEST(NeighbourHealth, AnExplodingNeighbourCountStopsTheRunNamingTheParticle) {
    Simulation<2> sim(gasLattice());
    // One particle's h grows to 14 dx: its support (28 dx, under half the periodic box of 60 dx) holds ~pi 28^2 =
    // 2463 particles, 116x the mean of ~21, above the default bound of 100x.
    sim.particles().data("smoothing_length")[123] = 14.0 / 60;
    sim.invalidate();
    const std::string why = failure(sim);
    EXPECT_NE(why.find("neighbours, "), std::string::npos) << why;
    EXPECT_NE(why.find("x the initial mean"), std::string::npos) << why;
    EXPECT_NE(why.find("health.neighbour_explosion = 100"), std::string::npos) << why;
    EXPECT_NE(why.find("piling up"), std::string::npos) << why;
    // Switched off, the same state runs on.
    auto setup = gasLattice();
    setup.health.neighbourExplosion = 0;
    Simulation<2> off(std::move(setup));
    off.particles().data("smoothing_length")[123] = 14.0 / 60;
    off.invalidate();
    EXPECT_EQ(failure(off), "");
}

TEST(NeighbourHealth, ACollapsingMeanCountStopsTheRun) {
    auto setup = gasLattice();
    setup.health.neighbourCollapse = 0.05; // off by default
    Simulation<2> sim(std::move(setup));
    // Every h shrinks to 0.3 dx: support 0.6 dx < dx, no particle has a neighbour (mean 0 < 0.05 x 21).
    for (double& h : sim.particles().scalar("smoothing_length"))
        h = 0.3 / 60;
    sim.invalidate();
    const std::string why = failure(sim);
    EXPECT_NE(why.find("the mean neighbour count fell to 0"), std::string::npos) << why;
    EXPECT_NE(why.find("health.neighbour_collapse = 0.05"), std::string::npos) << why;
}

TEST(NeighbourHealth, SceneKeysAreChecked) {
    const std::string base = "[scene]\ndimension = 1\nend_time = 1\n[[particles]]\ngenerator = \"lattice\"\nlo = [0]\n"
                             "hi = [1]\nspacing = 0.1\ndensity = 1\nsmoothing_length = 0.2\n"
                             "[time_step]\ndt = 0.01\n[[passes]]\ntype = \"summation_density\"\n[health]\n";
    EXPECT_NO_THROW(parseScene(base + "neighbour_explosion = 50\nneighbour_collapse = 0.01\n", "ok"));
    try {
        parseScene(base + "neighbour_explosion = 0.5\n", "bad");
        FAIL();
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("health.neighbour_explosion = 0.5: must be > 1 (0 = off)"),
                  std::string::npos)
            << e.what();
    }
}
