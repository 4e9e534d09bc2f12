// The 3-D Sedov-Taylor blast (scenes/gas/sedov_3d.toml) against the similarity solution (tests/support/sedov.hpp):
// R(t) = xi0 (E t^2 / rho0)^(1/5), xi0 = 1.15167 for gamma = 5/3, density jump (gamma+1)/(gamma-1) = 4 at the shock.
//
// The measured shock radius. SPH smears the front over a few h (h = 1.2 dx, 0.05 at 24^3, against R = 0.35), so a
// density-based radius carries a bias of the order of h: the radius of the density peak lies inside R, the
// half-height of the front outside it (measured, tools/sedov_radius.py: peak -6.0%, -5.4%, -2.3% and half-height
// +6.5%, +4.4%, +2.5% at 24^3, 32^3, 64^3, t = 0.05). Mass is not smeared: the shock has swept up all the gas within
// R, (4/3) pi R^3 rho0. So the radius is measured from the mass of the particles the shock has set moving,
//   R_m = (3 M_fast / (4 pi rho0 (1 - f)))^(1/3),   M_fast = the mass with radial velocity > v2 / 2,
// v2 = 2/(gamma+1) dR/dt the post-shock velocity (dR/dt = 2 R_m / (5 t), iterated to a fixed point, so the exact R
// is not used), and f = 0.015 the fraction of the swept mass that moves slower than v2 / 2 in the similarity
// solution itself (the hot, evacuated centre; computed by slowMassFraction). Half the velocity jump is the middle of
// the smeared front in the mass coordinate. Measured at t = 0.05 (and 0.025): 24^3 +0.10% (-1.08%), 32^3 -1.24%
// (-0.28%), 64^3 -0.03% (-0.33%): within the 2% at every resolution, 64^3 (262 144 particles) the accurate
// one. The density peak is smeared below 4: peak / 4 = 0.49, 0.56, 0.70 at 24^3, 32^3, 64^3 (0.42, 0.49, 0.64 at
// t = 0.025).
//
// The test runs 24^3 (13 824 particles, ~100 steps, a few seconds): R within 2% at t = 0.025 and 0.05 (the issue's
// bound; measured -1.08% and +0.10%), the density peak between 0.8 x its measured 0.49 and the jump 4 it can never
// exceed (SPH only smears it), and the total energy conserved to 3e-3 (measured 9e-4 at 32^3, 5e-4 at 64^3: the
// leap-frog steps through the blast's first steps, where dt changes fastest).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"
#include "tests/support/sedov.hpp"

using namespace sph;

namespace {

const std::filesystem::path kScene = sceneFile("sedov_3d.toml");
constexpr double kGamma = 5.0 / 3.0, kE = 1.0, kRho0 = 1.0;

const test::SedovSimilarity& similarity() {
    static const test::SedovSimilarity s = test::sedovSimilarity(kGamma);
    return s;
}

// Radius and radial velocity of particle i about the centre (0, 0, 0), minimum image in the periodic unit cube.
void polar(const Particles<3>& p, std::size_t i, double& r, double& vr) {
    double x[3], r2 = 0, xv = 0;
    for (int d = 0; d < 3; ++d) {
        x[d] = p.component("position", d)[i];
        x[d] -= std::round(x[d]);
        r2 += x[d] * x[d];
        xv += x[d] * p.component("velocity", d)[i];
    }
    r = std::sqrt(r2);
    vr = r > 0 ? xv / r : 0;
}

// R_m of the header: the radius of the swept mass, from the particles faster than half the post-shock velocity.
double shockRadius(const Particles<3>& p, double t) {
    const double f = similarity().slowMassFraction(0.5);
    double radius = similarity().xi0 * std::pow(kE * t * t / kRho0, 0.2); // starting guess only
    for (int iteration = 0; iteration < 20; ++iteration) {
        const double v2 = 2 / (kGamma + 1) * 0.4 * radius / t;
        double fast = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            double r, vr;
            polar(p, i, r, vr);
            if (vr > 0.5 * v2) fast += p.scalar("mass")[i];
        }
        radius = std::cbrt(3 * fast / (4 * std::numbers::pi * kRho0 * (1 - f)));
    }
    return radius;
}

// The largest mass-weighted mean density over 60 radial shells out to 1.5 R (as tools/sedov_radius.py).
double peakDensity(const Particles<3>& p, double exactRadius) {
    constexpr int kShells = 60;
    std::vector<double> mass(kShells), weighted(kShells);
    for (std::size_t i = 0; i < p.size(); ++i) {
        double r, vr;
        polar(p, i, r, vr);
        const int k = static_cast<int>(r / (1.5 * exactRadius) * kShells);
        if (k >= kShells) continue;
        mass[static_cast<std::size_t>(k)] += p.scalar("mass")[i];
        weighted[static_cast<std::size_t>(k)] += p.scalar("mass")[i] * p.scalar("density")[i];
    }
    double peak = 0;
    for (int k = 0; k < kShells; ++k)
        if (mass[static_cast<std::size_t>(k)] > 0)
            peak = std::max(peak, weighted[static_cast<std::size_t>(k)] / mass[static_cast<std::size_t>(k)]);
    return peak;
}

SimulationSetup<3> setupAt(int n) {
    // radius 1.9 dx: the 32 particles nearest the centre, as in the scene
    const std::vector<std::string> sets{"particles.0.spacing=" + std::to_string(1.0 / n),
                                        "particles.0.energy_deposit.radius=" + std::to_string(1.92 / n)};
    return buildSetup<3>(loadScene(kScene, sets));
}

} // namespace

TEST(Sedov, SimilaritySolutionGivesXi0) {
    // gamma = 1.4: E = alpha rho0 R^5 / t^2 with alpha = 0.851072 (Kamm & Timmes 2007), xi0 = alpha^(-1/5).
    EXPECT_NEAR(test::sedovSimilarity(1.4).xi0, std::pow(0.851072, -0.2), 1e-5);
    // gamma = 5/3: the xi0 ~ 1.15 of the issue; converged in the step count (the energy integral is a trapezoid
    // rule, second order: 4.2e-7 between 20 000 and 40 000 steps).
    const double xi0 = similarity().xi0;
    EXPECT_NEAR(xi0, 1.15, 0.005);
    EXPECT_NEAR(test::sedovSimilarity(kGamma, 40000).xi0, xi0, 1e-6);
    // The shock state: the strong-shock jump 4, phi = 3/4; the centre is evacuated.
    EXPECT_DOUBLE_EQ(similarity().density.front(), 4.0);
    EXPECT_LT(similarity().density.back(), 1e-12);
    EXPECT_NEAR(similarity().slowMassFraction(0.5), 0.015, 0.001);
}

TEST(Sedov, EnergyDepositAddsExactlyE) {
    const auto setup = buildSetup<3>(loadScene(kScene));
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 32768u);
    double total = 0;
    int hot = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double e = p.scalar("internal_energy")[i];
        total += p.scalar("mass")[i] * (e - 1e-6);
        hot += e > 1e-6 ? 1 : 0;
    }
    EXPECT_NEAR(total, kE, 1e-12);
    EXPECT_EQ(hot, 32) << "radius 0.06 = 1.92 dx reaches the 8 + 24 particles nearest the centre";
}

TEST(Sedov, ShockRadiusFollowsTheSimilaritySolution) {
    Simulation<3> sim(setupAt(24));
    const double e0 = sim.totals().energy();
    for (const double t : {0.025, 0.05}) {
        while (sim.time() < t - 1e-12)
            sim.step(t - sim.time());
        sim.synchronise();
        const double exact = similarity().xi0 * std::pow(kE * t * t / kRho0, 0.2);
        const double radius = shockRadius(sim.particles(), t);
        const double peak = peakDensity(sim.particles(), exact) / ((kGamma + 1) / (kGamma - 1) * kRho0);
        std::printf("t = %.3f: R = %.5f, exact %.5f (%+.2f%%), density peak / 4 = %.3f, %lld steps\n", t, radius, exact,
                    100 * (radius / exact - 1), peak, static_cast<long long>(sim.stepCount()));
        EXPECT_NEAR(radius / exact, 1.0, 0.02);
        if (t == 0.05) {
            EXPECT_GT(peak, 0.8 * 0.49);
            EXPECT_LT(peak, 1.0);
        }
    }
    EXPECT_NEAR(sim.totals().energy() / e0, 1.0, 3e-3);
}

TEST(Sedov, DepositThatReachesNoParticleIsRejected) {
    // radius 0.01 < the distance 0.027 of the nearest particles to the centre
    const std::vector<std::string> sets{"particles.0.energy_deposit.radius=0.01"};
    try {
        (void)buildSetup<3>(loadScene(kScene, sets));
        FAIL() << "expected an error";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("particles[0].energy_deposit.radius = 0.01"), std::string::npos)
            << e.what();
    }
}
