// Integrators converge at their design order in dt on a smooth problem (a periodic acoustic wave): the error of
// the positions at t = T against a reference run (RK4 at a step 16x smaller) must fall by 2^p per halving of dt.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "tests/support/acoustic_wave.hpp"

using namespace sph;

namespace {

constexpr double kEnd = 0.32;

std::vector<double> positionsAt(double dt, IntegratorType integrator) {
    Simulation<1> sim(test::acousticWave(dt, integrator));
    const int steps = static_cast<int>(std::lround(kEnd / dt));
    for (int k = 0; k < steps; ++k)
        sim.step();
    // Order the positions by particle id (the store is spatially re-sorted from time to time).
    std::vector<double> x(sim.particles().size());
    for (std::size_t i = 0; i < x.size(); ++i)
        x[static_cast<std::size_t>(sim.particles().ids()[i])] = sim.particles().data("position")[i];
    return x;
}

double maxDifference(const std::vector<double>& a, const std::vector<double>& b) {
    const Box<1> box = Box<1>::make({0.0}, {1.0}, {true});
    double m = 0;
    for (std::size_t i = 0; i < a.size(); ++i)
        m = std::max(m, std::abs(box.minimumImage(a[i] - b[i], 0)));
    return m;
}

/// Observed order log2(e(dt) / e(dt/2)) for dt and dt/2, with dt/4 also checked for consistency.
void expectOrder(IntegratorType t, double dt, double order, double tolerance) {
    const auto reference = positionsAt(dt / 64, IntegratorType::RK4);
    const double e1 = maxDifference(positionsAt(dt, t), reference);
    const double e2 = maxDifference(positionsAt(dt / 2, t), reference);
    const double e4 = maxDifference(positionsAt(dt / 4, t), reference);
    const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e4);
    std::printf("%s: errors %.3e %.3e %.3e, observed orders %.2f %.2f\n", std::string(integratorName(t)).c_str(), e1,
                e2, e4, p1, p2);
    EXPECT_NEAR(p1, order, tolerance) << integratorName(t);
    EXPECT_NEAR(p2, order, tolerance) << integratorName(t);
}

} // namespace

// The tolerance 0.3 on the order: the error constant still carries O(dt^(p+1)) terms at these steps; the observed
// orders printed above sit well inside it (see the notes in the README's verification section).
TEST(Convergence, LeapFrogIsSecondOrder) {
    expectOrder(IntegratorType::LeapFrog, 0.008, 2.0, 0.3);
}
TEST(Convergence, VelocityVerletIsSecondOrder) {
    expectOrder(IntegratorType::VelocityVerlet, 0.008, 2.0, 0.3);
}
TEST(Convergence, PredictorCorrectorIsSecondOrder) {
    expectOrder(IntegratorType::PredictorCorrector, 0.008, 2.0, 0.3);
}
TEST(Convergence, RK4IsFourthOrder) {
    expectOrder(IntegratorType::RK4, 0.016, 4.0, 0.3);
}

TEST(Convergence, AdaptiveRungeKuttaMeetsItsToleranceAndAdaptsTheStep) {
    // Bogacki-Shampine 3(2) keeps the estimated local error of every step below rtol |y| + atol. Over this short
    // run (about one sound crossing, positions of order 1) the global position error must then stay below rtol
    // itself, shrink when rtol does, and the controller must take more steps for the tighter tolerance.
    // (Measured: 1.3e-8 in 32 steps at rtol 1e-5, 1.3e-9 in 91 steps at 1e-7.)
    const auto reference = positionsAt(0.016 / 64, IntegratorType::RK4);
    auto run = [&](double rtol, std::int64_t& steps) {
        auto setup = test::acousticWave(0.01, IntegratorType::AdaptiveRK);
        setup.adaptive = {rtol, rtol * 1e-3};
        Simulation<1> sim(std::move(setup));
        while (sim.time() < kEnd - 1e-15)
            sim.step(kEnd - sim.time());
        steps = sim.stepCount();
        std::vector<double> x(sim.particles().size());
        for (std::size_t i = 0; i < x.size(); ++i)
            x[static_cast<std::size_t>(sim.particles().ids()[i])] = sim.particles().data("position")[i];
        return maxDifference(x, reference);
    };
    std::int64_t loose = 0, tight = 0;
    const double eLoose = run(1e-5, loose), eTight = run(1e-7, tight);
    std::printf("adaptive_rk: rtol 1e-5 -> error %.3e in %lld steps; rtol 1e-7 -> %.3e in %lld steps\n", eLoose,
                static_cast<long long>(loose), eTight, static_cast<long long>(tight));
    EXPECT_LT(eLoose, 1e-5);
    EXPECT_LT(eTight, 1e-7);
    EXPECT_LT(eTight, eLoose);
    EXPECT_GT(tight, loose);
}
