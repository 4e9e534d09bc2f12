// The shock tube against the exact Riemann solution (Liu & Liu 2003, sec. 6.2; Sod 1978).
//
// Bounds: the density bound 0.015 is the requirement. The u, p, e bounds were measured (the converged
// dt = 0.001 errors of leap-frog and velocity Verlet, tools in the README's verification section) and carry a
// 25% margin for compiler and platform round-off in a problem with discontinuities:
//   Liu tube (dt = 0.005 and 0.001): rho 0.0079-0.0099, u 0.0126-0.0159, p 0.0082-0.0109, e 0.0207-0.0229
//   Sod tube, 400 particles (dt = 0.0025, 0.001): rho 0.0189, u 0.0325, p 0.0204, e 0.0417
//   the lecture's tube (continuity density, 200 steps of 0.001): rho 0.0168, u 0.0160, p 0.0208, e 0.0255; the
//   continuity form keeps the initial density jump sharp, and the pressure it gives at the contact overshoots (the
//   "contact discontinuity can not be treated with traditional SPH" of the lecture): twice the summation form's
//   pressure error
// Wave positions: within 2h of the exact ones (the kernel support smears a discontinuity over about 2h).
#include <gtest/gtest.h>

#include <cstdio>

#include "scenes/scene.hpp"
#include "tests/support/profile.hpp"
#include "tests/support/scene_files.hpp"
#include "tests/support/shock_tube.hpp"

using namespace sph;

namespace {

struct Errors {
    double rho = 0, u = 0, p = 0, e = 0;
};

Errors meanErrors(Simulation<1>& sim, const ExactRiemann& exact, double lo, double hi) {
    sim.synchronise();
    const auto& p = sim.particles();
    Errors err;
    int count = 0;
    for (std::size_t i = 0; i + sim.setup().boundaryCount < p.size(); ++i) {
        const double x = p.data("position")[i];
        if (x <= lo || x >= hi) continue;
        const auto s = exact.at(x, sim.time());
        err.rho += std::abs(p.data("density")[i] - s.rho);
        err.u += std::abs(p.data("velocity")[i] - s.u);
        err.p += std::abs(p.data("pressure")[i] - s.p);
        err.e += std::abs(p.data("internal_energy")[i] - s.e);
        ++count;
    }
    err.rho /= count;
    err.u /= count;
    err.p /= count;
    err.e /= count;
    return err;
}

void run(Simulation<1>& sim, double end, double dt) {
    const int steps = static_cast<int>(std::lround(end / dt));
    for (int k = 0; k < steps; ++k)
        sim.step();
    ASSERT_NEAR(sim.time(), end, 1e-12);
}

void expectWavesInPlace(Simulation<1>& sim, const ExactRiemann& exact, double rhoRight, double h) {
    const auto rho = test::profile(sim, "density");
    const double t = sim.time();
    const double shock = test::crossingFromRight(rho, 0.5 * (exact.rhoStarRight() + rhoRight), 0.0, 0.55);
    const double contact =
        test::crossingFromRight(rho, 0.5 * (exact.rhoStarLeft() + exact.rhoStarRight()), -0.2, shock - 2 * h);
    EXPECT_NEAR(shock, exact.rightHeadSpeed() * t, 2 * h);
    EXPECT_NEAR(contact, exact.contactSpeed() * t, 2 * h);
}

const ExactRiemann kLiu({1.0, 0.0, 1.0}, {0.25, 0.0, 0.1795}, 1.4);
const ExactRiemann kSod({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);

} // namespace

void expectLiuTubeMatches(double dt) {
    Simulation<1> sim(test::liuTube(dt));
    run(sim, 0.2, dt);
    const Errors e = meanErrors(sim, kLiu, -0.4, 0.4);
    EXPECT_LE(e.rho, 0.015);
    EXPECT_LE(e.u, 0.020);
    EXPECT_LE(e.p, 0.0137);
    EXPECT_LE(e.e, 0.0287);
    expectWavesInPlace(sim, kLiu, 0.25, 0.015);
}

TEST(ShockTube, LiuTubeWith40StepsMatchesTheExactSolution) {
    expectLiuTubeMatches(0.005);
}
TEST(ShockTube, LiuTubeWith200StepsMatchesTheExactSolution) {
    expectLiuTubeMatches(0.001);
}

// The lecture's own run (scenes/lecture/shock_tube_lecture.toml): the particles, gas and viscosity of the book's
// tube, the density by the continuity equation, 200 steps of 0.001. Bounds: its measured errors (header) + 25 %.
TEST(ShockTube, LectureTubeWithContinuityDensityMatchesTheExactSolution) {
    Simulation<1> sim(buildSetup<1>(loadScene(sceneFile("shock_tube_lecture"))));
    run(sim, 0.2, 0.001);
    EXPECT_EQ(sim.stepCount(), 200);
    const Errors e = meanErrors(sim, kLiu, -0.4, 0.4);
    std::printf("lecture tube (continuity density, 200 x 0.001): mean |error| rho %.4f, u %.4f, p %.4f, e %.4f\n",
                e.rho, e.u, e.p, e.e);
    EXPECT_LE(e.rho, 0.021);
    EXPECT_LE(e.u, 0.020);
    EXPECT_LE(e.p, 0.026);
    EXPECT_LE(e.e, 0.032);
    expectWavesInPlace(sim, kLiu, 0.25, 0.015);
}

TEST(ShockTube, SodTubeMatchesTheExactSolution) {
    Simulation<1> sim(test::sodTube(0.0025));
    run(sim, 0.2, 0.0025);
    const Errors e = meanErrors(sim, kSod, -0.4, 0.4);
    EXPECT_LE(e.rho, 0.0236);
    EXPECT_LE(e.u, 0.0406);
    EXPECT_LE(e.p, 0.0255);
    EXPECT_LE(e.e, 0.0521);
    expectWavesInPlace(sim, kSod, 0.125, sim.particles().data("smoothing_length")[0]);
}

TEST(ShockTube, FreeEndsSendRarefactionsInwardsThatWallsPrevent) {
    // Documents why the tubes are closed with fixed boundary particles: with free ends the summation-density
    // deficiency at each edge launches a rarefaction that reaches x = -0.6 + c_L t = -0.36 by t = 0.2.
    Simulation<1> open(test::liuTube(0.005, IntegratorType::LeapFrog, false));
    Simulation<1> closed(test::liuTube(0.005));
    run(open, 0.2, 0.005);
    run(closed, 0.2, 0.005);
    const double openErr = meanErrors(open, kLiu, -0.4, -0.3).rho;
    const double closedErr = meanErrors(closed, kLiu, -0.4, -0.3).rho;
    EXPECT_GT(openErr, 0.02); // measured 0.034
    EXPECT_LT(closedErr, 0.005);
}
