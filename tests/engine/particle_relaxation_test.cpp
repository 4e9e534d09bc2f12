// Particle packing before a run (engine/particle_relaxation.hpp): the gradient descent dx_i = -beta h^2 grad C_i of
// the kernel sum C_i = sum_j V_j W_ij. A regular lattice is a fixed point (grad C = 0 there by symmetry); a jittered
// lattice relaxes to a disordered arrangement whose kernel sum is far more uniform; fixed particles never move; the
// result does not depend on the thread count; and a scene block with relax = true gets its velocity field set at the
// relaxed positions.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "engine/particle_relaxation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/lattice.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

constexpr int kN = 30;
constexpr double kDx = 1.0 / kN;

Box<2> periodicSquare() {
    return Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
}

RelaxationReport relax(Particles<2>& p, std::vector<char> movable, const Box<2>& box,
                       const RelaxationSettings& settings = {}) {
    return relaxParticles<2>(p, movable, box, KernelType::QuinticSpline, HSymmetrisation::ArithmeticMean, settings);
}

TEST(ParticleRelaxation, ARegularLatticeIsAFixedPoint) {
    auto p = test::lattice2d(kN, kN, kDx, 1.0, 1.0);
    const auto before = p;
    RelaxationSettings s;
    s.steps = 20;
    s.tolerance = 0; // run all 20 iterations
    const auto r = relax(p, std::vector<char>(p.size(), 1), periodicSquare(), s);
    EXPECT_EQ(r.steps, 20);
    EXPECT_LT(r.initialError, 1e-4);  // the quintic spline's kernel sum on the lattice at h = dx: 1 to within ~1e-5
    EXPECT_LT(r.largestShift, 1e-12); // grad C is zero up to round-off (sums of ~30 terms of size ~1/h^3)
    for (std::size_t i = 0; i < p.size(); ++i)
        EXPECT_NEAR(p.data("position", 0)[i], before.data("position", 0)[i], 1e-13);
}

TEST(ParticleRelaxation, AJitteredLatticeGetsAUniformKernelSum) {
    auto p = test::lattice2d(kN, kN, kDx, 1.0, 1.0, 0.2);
    const auto r = relax(p, std::vector<char>(p.size(), 1), periodicSquare());
    std::printf("jitter 0.2 dx, %d iterations: rms(C - 1) %.3g -> %.3g, largest shift %.3g h\n", r.steps,
                r.initialError, r.finalError, r.largestShift);
    // Measured: 0.062 -> 9.5e-4 (65x) in the 500 default iterations (0.064 -> 9.4e-4 at 50 x 50). The descent stalls in
    // a disordered (glass-like) minimum rather than on the lattice, so it is not a convergence to zero; 20x is the
    // bound.
    EXPECT_GT(r.initialError, 0.02);
    EXPECT_LT(r.finalError, r.initialError / 20);
    EXPECT_GT(r.largestShift, 0.05); // it did move them
    EXPECT_LT(r.largestShift, 1.0);  // by less than a spacing: the arrangement is packed, not reshuffled
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < 2; ++d) {
            EXPECT_GE(p.data("position", d)[i], 0.0);
            EXPECT_LT(p.data("position", d)[i], 1.0); // wrapped on the periodic axes
        }
}

TEST(ParticleRelaxation, FixedParticlesStayAndMoversStayInABoundedBox) {
    // A bounded box whose outer 4 layers are fixed (a wall of the quintic's support 3 h), the inside relaxed.
    auto p = test::lattice2d(kN, kN, kDx, 1.0, 1.0, 0.2);
    const auto before = p;
    std::vector<char> movable(p.size(), 0);
    for (int a = 4; a < kN - 4; ++a)
        for (int c = 4; c < kN - 4; ++c)
            movable[static_cast<std::size_t>(a * kN + c)] = 1; // lattice2d's order: a (x) outer, c (y) inner
    const Box<2> box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {false, false});
    RelaxationSettings s;
    s.steps = 100;
    const auto r = relax(p, movable, box, s);
    EXPECT_LT(r.finalError, r.initialError);
    std::size_t moved = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < 2; ++d) {
            const double x = p.data("position", d)[i];
            if (!movable[i]) {
                EXPECT_EQ(x, before.data("position", d)[i]) << "fixed particle " << i << " moved";
            }
            moved += x != before.data("position", d)[i];
            EXPECT_GE(x, 0.0);
            EXPECT_LE(x, 1.0);
        }
    EXPECT_GT(moved, p.size() / 3);
}

TEST(ParticleRelaxation, DoesNotDependOnTheThreadCount) {
    auto one = test::lattice2d(kN, kN, kDx, 1.0, 1.0, 0.2), two = one;
    RelaxationSettings s;
    s.steps = 50;
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    relax(one, std::vector<char>(one.size(), 1), periodicSquare(), s);
    omp_set_num_threads(2);
    relax(two, std::vector<char>(two.size(), 1), periodicSquare(), s);
    omp_set_num_threads(threads);
    for (std::size_t i = 0; i < one.size(); ++i)
        for (int d = 0; d < 2; ++d)
            ASSERT_EQ(one.data("position", d)[i], two.data("position", d)[i]) << "particle " << i;
}

TEST(ParticleRelaxation, ARelaxedSceneBlockGetsItsVelocityFieldAtTheNewPositions) {
    const auto scene = sceneFile("taylor_green_tvf_lattice.toml");
    const std::vector<std::string> jittered{"particles.0.jitter=0.2", "particles.0.relax=false",
                                            "particles.0.spacing=0.05"};
    std::vector<std::string> relaxed = jittered;
    relaxed[1] = "particles.0.relax=true";
    const auto a = buildSetup<2>(loadScene(scene, jittered));
    const auto b = buildSetup<2>(loadScene(scene, relaxed));
    EXPECT_FALSE(a.relaxation.has_value());
    ASSERT_TRUE(b.relaxation.has_value());
    EXPECT_LT(b.relaxation->finalError, b.relaxation->initialError / 10);
    ASSERT_EQ(a.particles.size(), b.particles.size());
    double largest = 0;
    const double k = 2 * std::numbers::pi;
    for (std::size_t i = 0; i < b.particles.size(); ++i) {
        const double x = b.particles.data("position", 0)[i], y = b.particles.data("position", 1)[i];
        largest = std::max(largest,
                           std::hypot(x - a.particles.data("position", 0)[i], y - a.particles.data("position", 1)[i]));
        // u = -U cos(kx) sin(ky), v = U sin(kx) cos(ky) at the relaxed position (U = 1)
        EXPECT_NEAR(b.particles.data("velocity", 0)[i], -std::cos(k * x) * std::sin(k * y), 1e-12) << i;
        EXPECT_NEAR(b.particles.data("velocity", 1)[i], std::sin(k * x) * std::cos(k * y), 1e-12) << i;
    }
    EXPECT_GT(largest, 0.05 * 0.05); // the relaxation moved particles by more than 5 % of a spacing
}

} // namespace
