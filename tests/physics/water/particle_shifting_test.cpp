// Particle shifting (physics/water/particle_shifting.hpp): the drift follows the particle concentration down its
// gradient. On a regular periodic lattice the concentration is uniform and there is no drift; a particle pushed
// off its site is drawn back towards it (the drift opposes the displacement), the anti-clumping behaviour the
// Taylor-Green test relies on.
#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "../../support/lattice.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

Particles<2> shifted(double displacement) {
    const int n = 16;
    const double dx = 1.0 / n;
    SimulationSetup<2> s;
    s.particles = test::lattice2d(n, n, dx, 1.0, 1.3);
    const std::size_t k = 8 * n + 8; // an interior particle
    s.particles.data("position", 0)[k] += displacement * dx;
    s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
    ParticleShifting shift;
    shift.speed = 1.0;
    shift.spacing = dx;
    s.passes = {SummationDensity{}, EquationOfState{EosType::Tait, 7.0, 1.0, 10.0}, Momentum{}, shift};
    s.reorderEvery = 0;
    Simulation<2> sim(std::move(s));
    return sim.particles();
}

TEST(ParticleShifting, NoDriftOnARegularLatticeAndARestoringDriftForADisplacedParticle) {
    const auto regular = shifted(0);
    double worst = 0;
    for (std::size_t i = 0; i < regular.size(); ++i)
        for (int d = 0; d < 2; ++d)
            worst = std::max(worst, std::abs(regular.data("shifting_velocity", d)[i]));
    EXPECT_LT(worst, 1e-13); // U = 1: the lattice's symmetry cancels every pair term

    const auto moved = shifted(0.2); // +0.2 dx along x
    const std::size_t k = 8 * 16 + 8;
    const double du = moved.data("shifting_velocity", 0)[k];
    EXPECT_LT(du, 0.0);                                                // back towards the site
    EXPECT_LT(std::abs(moved.data("shifting_velocity", 1)[k]), 1e-13); // the displacement has no y part
}

// The hydrostatic tank (scenes/walls/hydrostatic_tank_2d.toml: 20 x 20, dummy walls, delta-SPH) with shifting after the
// momentum pass (U = sqrt(2 g H) = 4.43 m/s, dp = 0.05). Without the free-surface treatment the concentration gradient
// at the open surface pushes the top row outwards: measured, a particle leaves the domain (y > 1.5 m) at t = 0.32 s.
// With free_surface = true the shift there is only along the surface: measured at t = 1 s, the highest particle at
// 1.011 m (from 0.975, +0.7 dx), the top 20 particles within 0.012 m (0.25 dx). Bounds: the run fails before 0.5 s
// without; with, the surface stays below H + dx/2 and the top row within dx/2.
TEST(ParticleShifting, FreeSurfaceTreatmentKeepsATankSurfaceInPlace) {
    std::ifstream in(sceneFile("hydrostatic_tank_2d.toml"));
    std::stringstream text;
    text << in.rdbuf();
    auto tank = [&](bool freeSurface) {
        const std::string scene = text.str() +
                                  "\n[[passes]]\ntype = \"particle_shifting\"\nspeed = 4.43\nspacing = 0.05\n" +
                                  "free_surface = " + (freeSurface ? "true" : "false") + "\n";
        return Simulation<2>(buildSetup<2>(parseScene(scene, "tank")));
    };
    auto runTo = [](Simulation<2>& sim, double t) {
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
    };
    auto without = tank(false);
    EXPECT_THROW(runTo(without, 0.5), HealthCheckFailed);

    auto with = tank(true);
    runTo(with, 1.0);
    const auto& p = with.particles();
    std::vector<double> y(p.data("position", 1), p.data("position", 1) + (p.size() - with.setup().boundaryCount));
    std::sort(y.begin(), y.end());
    EXPECT_LT(y.back(), 1.0 + 0.025);
    EXPECT_LT(y.back() - y[y.size() - 20], 0.025);
}

} // namespace
