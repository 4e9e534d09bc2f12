// The Taylor-Green vortex (scenes/water/taylor_green_shifting.toml) against the analytic decaying vortex, Re = 100, t =
// 1:
//   u = -U e^{bt} cos 2 pi x sin 2 pi y,  v = U e^{bt} sin 2 pi x cos 2 pi y,  b = -8 pi^2 nu,  E(t) = E(0) e^{2bt}.
// Errors at t = 1 (as tools/taylor_green_error.py computes them):
//   kinetic energy error |E(t)/E(0) - e^{2bt}| / e^{2bt};  L1 velocity error mean_i |v_i - v(x_i, t)| / (U e^{bt}).
//
// Where plain SPH fails: the flow stretches the particle lattice without bound at the four hyperbolic points
// (strain rate 2 pi U: a factor e^{2 pi t}); the summation density of the stretched lattice errs by per cent
// (density up to 1.02-1.05 rho0 by t = 0.1-0.15), which at c0 = 10 U is a pressure error larger than the vortex's
// own pressure (rho0 U^2 / 2), and the particles rearrange violently: the kinetic energy collapses, at every
// resolution, since the lattice's anisotropy, not dx, sets the error (L1 at t = 0.1: 0.056, 0.052, 0.051 at
// n = 25, 50, 100). Measured at t = 1 without particle shifting (the same scene, the pass removed):
//   n = 25: E(1)/E(0) = 0.021 against e^{2b} = 0.206 (kinetic energy error 0.90), L1 0.47;
//   n = 50: E(1)/E(0) = 0.0014 (error 0.99), L1 0.64;
// and, at n = 50, the same with the isothermal EOS (p = c0^2 rho: worse, the background pressure drives the
// rearrangement), continuity or normalised density, XSPH, Monaghan viscosity alpha <= 0.1, h = 1.3-3 dx with the
// quintic spline or Wendland C2/C4/C6: each breaks down between t = 0.05 and 0.3.
// The cure, particle shifting (delta+-SPH, physics/water/particle_shifting.hpp), keeps the arrangement isotropic;
// measured at t = 1 (sph run taylor_green_shifting --set particles.0.spacing=1/n --set passes.3.spacing=1/n, then
// tools/taylor_green_error.py):
//   n = 25:  E(1)/E(0) 0.2195 (kinetic energy error +0.064),  L1 0.185
//   n = 50:  E(1)/E(0) 0.2060 (-0.0006, a crossing),          L1 0.130
//   n = 100: E(1)/E(0) 0.2143 (+0.039),                        L1 0.096
// so L1 converges at order 0.5 (0.51, 0.44) and the energy error is a few per cent without a clean order (the
// shifted arrangement's noise, not the smooth error, dominates both).
// The test runs n = 25 (625 particles, ~1100 steps, about a second per run) and bounds both errors by the measured
// values with a margin of 30% (the shifted arrangement is chaotic in detail: another summation order moves the
// numbers by a few per cent, not more); the plain run must show the breakdown, with thresholds halfway between the
// two measured behaviours.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

const std::filesystem::path kScene = sceneFile("taylor_green_shifting.toml");
constexpr double kNu = 0.01, kU = 1.0;
const double kB = -8 * std::numbers::pi * std::numbers::pi * kNu;

struct Errors {
    double energyRatio; // E(t) / E(0)
    double energy;      // |E(t)/E(0) - e^{2bt}| / e^{2bt}
    double l1;          // mean |v - v_exact| / (U e^{bt})
    double maxVelocity; // |max_i |v_i| - U e^{bt}| / (U e^{bt}) (issue 8's measure)
};

double kineticEnergy(const Particles<2>& p) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double u = p.component("velocity", 0)[i], v = p.component("velocity", 1)[i];
        e += 0.5 * p.scalar("mass")[i] * (u * u + v * v);
    }
    return e;
}

// drift: a uniform velocity added to the vortex, which then is the exact vortex carried along, v(x - drift t) + drift
// (the kinetic-energy error is then that of the whole flow, not meaningful; the others are of v - drift).
Errors errorsAt(const Simulation<2>& sim, double e0, std::array<double, 2> drift = {0, 0}) {
    const auto& p = sim.particles();
    const double t = sim.time(), amp = kU * std::exp(kB * t), k = 2 * std::numbers::pi;
    double l1 = 0, vmax = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double u = p.component("velocity", 0)[i] - drift[0], w = p.component("velocity", 1)[i] - drift[1];
        vmax = std::max(vmax, std::hypot(u, w));
        const double x = p.component("position", 0)[i] - drift[0] * t, y = p.component("position", 1)[i] - drift[1] * t;
        const double du = u + amp * std::cos(k * x) * std::sin(k * y);
        const double dv = w - amp * std::sin(k * x) * std::cos(k * y);
        l1 += std::hypot(du, dv);
    }
    const double ratio = kineticEnergy(p) / e0, decay = std::exp(2 * kB * t);
    return {ratio, std::abs(ratio - decay) / decay, l1 / double(p.size()) / amp, std::abs(vmax - amp) / amp};
}

// shifting = false: the failure gallery's scenes/failures/taylor_green_wcsph.toml, the same scene without the pass.
SimulationSetup<2> setupAt(int n, bool shifting) {
    const std::string dx = std::to_string(1.0 / n);
    if (!shifting) {
        auto plain = buildSetup<2>(loadScene(sceneFile("taylor_green_wcsph"), {{"particles.0.spacing=" + dx}}));
        EXPECT_FALSE(std::ranges::any_of(plain.passes, [](const Pass& p) {
            return std::holds_alternative<ParticleShifting>(p);
        })) << "the failure gallery's plain WCSPH scene must not shift its particles";
        return plain;
    }
    const std::vector<std::string> sets{"particles.0.spacing=" + dx, "passes.3.spacing=" + dx};
    return buildSetup<2>(loadScene(kScene, sets));
}

Errors runTo(SimulationSetup<2> setup, double end, std::array<double, 2> drift = {0, 0}) {
    Simulation<2> sim(std::move(setup));
    const double e0 = kineticEnergy(sim.particles());
    while (sim.time() < end - 1e-12)
        sim.step(end - sim.time());
    return errorsAt(sim, e0, drift);
}

Errors run(int n, bool shifting, double end = 1.0) {
    return runTo(setupAt(n, shifting), end);
}

} // namespace

TEST(TaylorGreen, SceneSetsTheVortexAndItsPressure) {
    const auto setup = setupAt(25, true);
    const auto& p = setup.particles;
    ASSERT_EQ(p.size(), 625u);
    const double k = 2 * std::numbers::pi, c0 = 10;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.component("position", 0)[i], y = p.component("position", 1)[i];
        ASSERT_NEAR(p.component("velocity", 0)[i], -std::cos(k * x) * std::sin(k * y), 1e-15);
        ASSERT_NEAR(p.component("velocity", 1)[i], std::sin(k * x) * std::cos(k * y), 1e-15);
        // p = -rho0 U^2/4 (cos 4 pi x + cos 4 pi y) through rho = rho0 + p / c0^2, and m = rho dx^2
        const double pressure = -0.25 * (std::cos(2 * k * x) + std::cos(2 * k * y));
        ASSERT_NEAR(p.scalar("density")[i], 1 + pressure / (c0 * c0), 1e-15);
        ASSERT_NEAR(p.scalar("mass")[i], p.scalar("density")[i] * 0.04 * 0.04, 1e-17);
    }
}

TEST(TaylorGreen, PlainSphBreaksDownParticleShiftingFollowsTheDecay) {
    const Errors plain = run(25, false);
    const Errors shifted = run(25, true);
    std::printf("t = 1, 25^2: plain E/E0 %.4f (energy error %.3f, L1 %.3f); shifted E/E0 %.4f (energy error %.4f, "
                "L1 %.4f); exact e^2bt = %.4f\n",
                plain.energyRatio, plain.energy, plain.l1, shifted.energyRatio, shifted.energy, shifted.l1,
                std::exp(2 * kB));
    // The failure: the kinetic energy collapses to under half the exact value (measured: a tenth of it, error 0.90),
    // the velocity field is lost (L1 measured 0.47, against 0.185 with shifting).
    EXPECT_GT(plain.energy, 0.5);
    EXPECT_GT(plain.l1, 0.3);
    // The cure: measured 0.064 and 0.185 at 25^2 (0.039 and 0.096 at 100^2), bounds with a 30% margin.
    EXPECT_LT(shifted.energy, 0.064 * 1.3);
    EXPECT_LT(shifted.l1, 0.185 * 1.3);
}

TEST(TaylorGreen, BadVelocityFieldsAndShiftingAreRejected) {
    const std::string base = R"(
[scene]
dimension = 2
end_time = 1
[time_step]
mode = "adaptive"
[[passes]]
type = "summation_density"
[[passes]]
type = "equation_of_state"
eos = "tait"
c0 = 10
[[passes]]
type = "momentum"
[[particles]]
lo = [0.0, 0.0]
density = 1.0
spacing = 0.1
smoothing_length_factor = 1.0
)";
    auto message = [&](const std::string& block) {
        try {
            (void)parseScene(base + block, "tg");
        } catch (const InvalidArgument& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_NE(message("hi = [1.0, 2.0]\nvelocity_field = { amplitude = 1.0 }\n").find("square block"),
              std::string::npos);
    EXPECT_NE(message("hi = [1.0, 1.0]\nvelocity_field = { amplitude = 1.0, wavenumber = 1.5 }\n").find("whole"),
              std::string::npos);
    EXPECT_NE(message("hi = [1.0, 1.0]\nvelocity_field = { type = \"taylor\", amplitude = 1.0 }\n")
                  .find("did you mean 'taylor_green'"),
              std::string::npos);
    EXPECT_EQ(message("hi = [1.0, 1.0]\nvelocity_field = { amplitude = 1.0, pressure = true }\n"), "no error");
    // Shifting and XSPH both correct the drift: the simulation takes one.
    auto setup = setupAt(25, true);
    setup.passes.push_back(Xsph{});
    EXPECT_THROW(Simulation<2>{std::move(setup)}, InvalidArgument);
    auto bad = setupAt(25, true);
    std::get<ParticleShifting>(bad.passes.back()).speed = 0;
    EXPECT_THROW(Simulation<2>{std::move(bad)}, InvalidArgument);
}

namespace {

// A Taylor-Green scene file at n x n, run to t = end; the errors as above.
Errors runScene(const char* scene, int n, double end, std::vector<std::string> sets = {}) {
    sets.push_back("particles.0.spacing=" + std::to_string(1.0 / n));
    return runTo(buildSetup<2>(loadScene(sceneFile(scene), sets)), end);
}

} // namespace

TEST(TaylorGreen, TransportVelocityFollowsTheDecayFromARelaxedStartNotFromALattice) {
    // The transport velocity (taylor_green_tvf_lattice.toml) at 25^2 to t = 0.5. From the lattice the flow stretches
    // the arrangement at the hyperbolic points and breaks it down by t ~ 0.1 (README, Accurate water: an independent
    // replica of PySPH's equations does the same); from a 0.2 dx jitter relaxed before the run ([relaxation],
    // engine/particle_relaxation.hpp) it follows the decay. Measured: lattice energy error 0.53, L1 0.25; relaxed
    // 0.176 and 0.099. With the corrected gradient, h = 1.5 dx and Morris's viscosity without its guard as well
    // (taylor_green_tvf_kgc.toml): 0.0156 and 0.0317 (with the guard, viscous_eta = 0.1: 0.022 and 0.033). Bounds:
    // the lattice's breakdown halfway to the relaxed values, the relaxed runs' measured values with a 30 % margin (as
    // above).
    const Errors lattice = runScene("taylor_green_tvf_lattice.toml", 25, 0.5);
    const Errors relaxed =
        runScene("taylor_green_tvf_lattice.toml", 25, 0.5, {"particles.0.jitter=0.2", "particles.0.relax=true"});
    const Errors corrected = runScene("taylor_green_tvf_kgc.toml", 25, 0.5);
    std::printf("t = 0.5, 25^2: lattice energy error %.3f, L1 %.3f; relaxed %.3f, %.3f; relaxed + corrected "
                "gradient, h = 1.5 dx: %.4f, %.4f\n",
                lattice.energy, lattice.l1, relaxed.energy, relaxed.l1, corrected.energy, corrected.l1);
    EXPECT_GT(lattice.energy, 0.35);
    EXPECT_GT(lattice.l1, 0.17);
    EXPECT_LT(relaxed.energy, 0.176 * 1.3);
    EXPECT_LT(relaxed.l1, 0.099 * 1.3);
    EXPECT_LT(corrected.energy, 0.0156 * 1.3);
    EXPECT_LT(corrected.l1, 0.0317 * 1.3);
}

TEST(TaylorGreen, EulerianFrameMeetsTheMaximumVelocityTargetsAndConvergesAtSecondOrder) {
    // Eulerian weakly compressible SPH (taylor_green.toml, physics/water/eulerian.hpp): the particles stay on the
    // lattice, so no disorder noise; what is left is the kernel's smooth O((kh)^2) error (of the viscous term above
    // all), second order at fixed h / dx. Issue 8's targets at 50 x 50: the maximum speed within 0.5 % of U e^{bt} at
    // t = 0.5 and 2 % at t = 2; measured 0.059 % and 0.41 %. Measured orders over 25^2 -> 50^2 at t = 2: L1 2.01
    // (1.64e-2 -> 4.05e-3), kinetic energy 2.03 (4.89e-2 -> 1.20e-2); bounds: second order within 0.2.
    // The positions must not have moved at all, and the total mass (each node's m follows its density) is conserved.
    // The vortex alone hardly tests the convective term: its (v . grad) v is a gradient, balanced by the pressure, and
    // a run without the term still decays to 0.27 % / 0.29 % (only the orders, 2.46 and 2.30, and the pass test show
    // it). Carried through the fixed nodes by a uniform drift U0 = (0.5, 0.25) the vortex needs it: L1 against the
    // carried exact vortex at t = 1 measured 6.87e-2 (25^2) and 1.60e-2 (50^2), order 2.10 (the centred convective
    // term's phase error); bounds: second order within 0.3, and the 50^2 value with the 30 % margin.
    auto setup = [](int n, std::vector<std::string> sets = {}) {
        sets.push_back("particles.0.spacing=" + std::to_string(1.0 / n));
        return buildSetup<2>(loadScene(sceneFile("taylor_green.toml"), sets));
    };
    Simulation<2> sim(setup(50));
    const auto& p = sim.particles();
    // The positions by particle id (the store may be re-sorted).
    auto positionsById = [&] {
        std::vector<std::array<double, 2>> at(p.size());
        for (std::size_t i = 0; i < p.size(); ++i)
            at[p.ids()[i]] = {p.component("position", 0)[i], p.component("position", 1)[i]};
        return at;
    };
    const auto x0 = positionsById();
    double mass0 = 0;
    for (double m : p.scalar("mass"))
        mass0 += m;
    const double e0 = kineticEnergy(p);
    auto to = [&](double end) {
        while (sim.time() < end - 1e-12)
            sim.step(end - sim.time());
        return errorsAt(sim, e0);
    };
    const Errors half = to(0.5), two = to(2.0);
    const Errors coarse = runTo(setup(25), 2.0);
    const double orderL1 = std::log2(coarse.l1 / two.l1), orderEnergy = std::log2(coarse.energy / two.energy);
    std::printf("Eulerian 50^2: max-velocity error %.3e at t = 0.5, %.3e at t = 2 (L1 %.3e, energy %.3e); 25^2 at "
                "t = 2: L1 %.3e, energy %.3e; orders %.2f, %.2f\n",
                half.maxVelocity, two.maxVelocity, two.l1, two.energy, coarse.l1, coarse.energy, orderL1, orderEnergy);
    EXPECT_LE(half.maxVelocity, 0.005);
    EXPECT_LE(two.maxVelocity, 0.02);
    EXPECT_NEAR(orderL1, 2.0, 0.2);
    EXPECT_NEAR(orderEnergy, 2.0, 0.2);
    EXPECT_TRUE(positionsById() == x0) << "the Eulerian nodes moved";
    double mass = 0;
    for (double m : p.scalar("mass"))
        mass += m;
    EXPECT_NEAR(mass, mass0, 1e-12 * mass0);

    const std::vector<std::string> drift{"particles.0.velocity=[0.5, 0.25]"};
    const Errors carried50 = runTo(setup(50, drift), 1.0, {0.5, 0.25});
    const Errors carried25 = runTo(setup(25, drift), 1.0, {0.5, 0.25});
    const double orderCarried = std::log2(carried25.l1 / carried50.l1);
    std::printf("carried by U0 = (0.5, 0.25), t = 1: L1 %.3e (25^2), %.3e (50^2), order %.2f\n", carried25.l1,
                carried50.l1, orderCarried);
    EXPECT_NEAR(orderCarried, 2.0, 0.3);
    EXPECT_LT(carried50.l1, 1.60e-2 * 1.3);
}
