// Particle shifting (physics/particle_shifting.hpp): the drift follows the particle concentration down its
// gradient. On a regular periodic lattice the concentration is uniform and there is no drift; a particle pushed
// off its site is drawn back towards it (the drift opposes the displacement), the anti-clumping behaviour the
// Taylor-Green test relies on.
#include <gtest/gtest.h>

#include <cmath>

#include "../support/lattice.hpp"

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
    EXPECT_LT(du, 0.0);                                              // back towards the site
    EXPECT_LT(std::abs(moved.data("shifting_velocity", 1)[k]), 1e-13); // the displacement has no y part
}

} // namespace
