// Colliding rubber rings (Gray, Monaghan & Swift 2001, sec. 6.1): two elastic rings, inner radius 0.03 and outer
// 0.04, E = 1e7, nu = 0.4, rho = 1, approaching at +-180 m/s (a few percent of the sound speed). The collision puts
// the rings' outer parts in strong tension; without artificial stress the tensile instability tears them (particles
// clump and the rings fragment); with it they bounce off whole. Stability suite item 2 of the accuracy issue.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/simulation.hpp"

using namespace sph;

namespace {

constexpr double kInner = 0.03, kOuter = 0.04, kE = 1e7, kNu = 0.4, kRho = 1, kSpeed = 180;

struct RingsResult {
    double minDistance;  // smallest pair distance over the run, / dp
    double leftVelocity; // x velocity of the left ring's centre of mass at the end (starts at +kSpeed)
};

RingsResult collide(bool artificialStress, double dp, double tEnd) {
    const double K = kE / (3 * (1 - 2 * kNu)), G = kE / (2 * (1 + kNu)), c0 = std::sqrt(K / kRho);
    const double centre = kOuter + 1.5 * dp; // a gap of 3 dp between the rings
    std::vector<std::array<double, 3>> pts;  // x, y, vx
    const int m = static_cast<int>(std::ceil(kOuter / dp)) + 1;
    for (int side : {-1, 1})
        for (int a = -m; a <= m; ++a)
            for (int b = -m; b <= m; ++b) {
                const double x = (a + 0.5) * dp, y = (b + 0.5) * dp, r = std::hypot(x, y);
                if (r > kInner && r < kOuter) pts.push_back({side * centre + x, y, -side * kSpeed});
            }
    SimulationSetup<2> s;
    s.particles = Particles<2>(pts.size());
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    for (std::size_t i = 0; i < pts.size(); ++i) {
        p.data("position", 0)[i] = pts[i][0];
        p.data("position", 1)[i] = pts[i][1];
        p.data("velocity", 0)[i] = pts[i][2];
        p.data("mass")[i] = kRho * dp * dp;
        p.data("smoothing_length")[i] = 1.3 * dp;
        p.data("density")[i] = kRho;
    }
    StressMomentum mom;
    mom.deviatoric = true;
    mom.artificialViscosity = ArtificialViscosity{1.0, 1.0, 0.1};
    if (artificialStress) mom.artificialStress = ArtificialStress{0.3, 4, dp};
    // Continuity density: summation would read the free surfaces' deficiency as tension.
    s.passes = {ContinuityDensity{ContinuityForm::RhoWeighted}, EquationOfState{EosType::Tait, 1.0, kRho, c0},
                ElasticStress{G, false}, mom};
    s.timestep.mode = TimeStepMode::Adaptive;
    s.timestep.cfl = 0.3;
    Simulation<2> sim(std::move(s));
    auto minPair = [&] {
        const auto& q = sim.particles();
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < q.size(); ++i)
            for (std::size_t j = i + 1; j < q.size(); ++j) {
                const double dx = q.data("position", 0)[i] - q.data("position", 0)[j];
                const double dy = q.data("position", 1)[i] - q.data("position", 1)[j];
                best = std::min(best, dx * dx + dy * dy);
            }
        return std::sqrt(best) / dp;
    };
    double worst = minPair();
    while (sim.time() < tEnd) {
        sim.step(tEnd - sim.time());
        if (sim.stepCount() % 50 == 0) {
            worst = std::min(worst, minPair());
        }
    }
    const auto& q = sim.particles();
    const auto leftRing = static_cast<std::int64_t>(pts.size() / 2); // the first half of the ids
    double mv = 0, mm = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
        if (q.ids()[i] < leftRing) mv += q.data("mass")[i] * q.data("velocity", 0)[i], mm += q.data("mass")[i];
    return {std::min(worst, minPair()), mv / mm};
}

TEST(RubberRings, RingsFragmentWithoutArtificialStressAndBounceWithIt) {
    // dp = 0.002 (5 particles across a ring, 2 x 1100 particles), to t = 4e-4 s: contact at ~1e-5 s, the rebound
    // completes by ~3.6e-4 s. Measured: without artificial stress the minimum pair distance falls to 0.019 dp
    // (particles pair up and the rings tear, from t ~ 6e-5 s on) and the left ring ends at -12 m/s, barely
    // separating, its kinetic energy spent tearing; with it the distance stays above 0.575 dp and the ring leaves at
    // -134 m/s, 74 % of its approach speed. Bounds: "clumped" below 0.1 dp, "whole" above 0.4 dp; "bounced" faster
    // than half the approach speed.
    // One thread: at 2 x 1100 particles a second one gains nothing (6.1 s against 6.6 s measured), and the 2 x 2200
    // steps, each with dozens of parallel regions, took 183 s on an oversubscribed machine. The results do not
    // depend on the thread count (Determinism.*).
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const auto plain = collide(false, 0.002, 4e-4);
    const auto cured = collide(true, 0.002, 4e-4);
    omp_set_num_threads(threads);
    EXPECT_LT(plain.minDistance, 0.1);
    EXPECT_GT(plain.leftVelocity, -0.5 * kSpeed);
    EXPECT_GT(cured.minDistance, 0.4);
    EXPECT_LT(cured.leftVelocity, -0.5 * kSpeed);
}

} // namespace
