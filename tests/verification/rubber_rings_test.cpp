// Colliding rubber rings (Gray, Monaghan & Swift 2001, sec. 6.1), as the shipped scenes run them: two elastic rings,
// inner radius 0.03 and outer 0.04, E = 1e7, nu = 0.4, rho = 1, approaching at +-180 m/s (a few percent of the sound
// speed). The collision puts the rings' outer parts in strong tension; without artificial stress the tensile
// instability tears them (particles clump and the rings fragment); with it they bounce off whole. Stability suite item
// 2 of the accuracy issue.
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

constexpr double kSpeed = 180; // the rings' approach speed, as the scenes give it

struct RingsResult {
    double minDistance;  // smallest pair distance over the run, / dp
    double leftVelocity; // x velocity of the left ring's centre of mass at the end (starts at +kSpeed)
};

// Runs the shipped scene (scenes/lecture/rubber_rings.toml, or scenes/failures/rubber_rings_plain.toml without
// artificial stress) to its end time, the smallest pair distance sampled every 50 steps.
RingsResult collide(const char* scene) {
    const Scene sc = loadScene(sceneFile(scene));
    Simulation<2> sim(buildSetup<2>(sc));
    const double dp = 0.002, tEnd = sc.endTime;
    const std::size_t n = sim.particles().size();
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
    const auto leftRing = static_cast<std::int64_t>(n / 2); // the first block's ids: the left ring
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
    const auto plain = collide("rubber_rings_plain");
    const auto cured = collide("rubber_rings");
    omp_set_num_threads(threads);
    EXPECT_LT(plain.minDistance, 0.1);
    EXPECT_GT(plain.leftVelocity, -0.5 * kSpeed);
    EXPECT_GT(cured.minDistance, 0.4);
    EXPECT_LT(cured.leftVelocity, -0.5 * kSpeed);
}

} // namespace
