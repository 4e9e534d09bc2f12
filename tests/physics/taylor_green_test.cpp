// The Taylor-Green vortex (scenes/taylor_green.toml) against the analytic decaying vortex, Re = 100, t = 1:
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
// The cure, particle shifting (delta+-SPH, physics/particle_shifting.hpp), keeps the arrangement isotropic; measured
// at t = 1 (sph run taylor_green --set particles.0.spacing=1/n --set passes.3.spacing=1/n, then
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

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <variant>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"

using namespace sph;

namespace {

const std::filesystem::path kScene = std::filesystem::path(SPH_SOURCE_DIR) / "scenes" / "taylor_green.toml";
constexpr double kNu = 0.01, kU = 1.0;
const double kB = -8 * std::numbers::pi * std::numbers::pi * kNu;

struct Errors {
    double energyRatio; // E(t) / E(0)
    double energy;      // |E(t)/E(0) - e^{2bt}| / e^{2bt}
    double l1;          // mean |v - v_exact| / (U e^{bt})
};

double kineticEnergy(const Particles<2>& p) {
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double u = p.component("velocity", 0)[i], v = p.component("velocity", 1)[i];
        e += 0.5 * p.scalar("mass")[i] * (u * u + v * v);
    }
    return e;
}

Errors errorsAt(const Simulation<2>& sim, double e0) {
    const auto& p = sim.particles();
    const double t = sim.time(), amp = kU * std::exp(kB * t), k = 2 * std::numbers::pi;
    double l1 = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.component("position", 0)[i], y = p.component("position", 1)[i];
        const double du = p.component("velocity", 0)[i] + amp * std::cos(k * x) * std::sin(k * y);
        const double dv = p.component("velocity", 1)[i] - amp * std::sin(k * x) * std::cos(k * y);
        l1 += std::hypot(du, dv);
    }
    const double ratio = kineticEnergy(p) / e0, decay = std::exp(2 * kB * t);
    return {ratio, std::abs(ratio - decay) / decay, l1 / double(p.size()) / amp};
}

SimulationSetup<2> setupAt(int n, bool shifting) {
    const std::string dx = std::to_string(1.0 / n);
    const std::vector<std::string> sets{"particles.0.spacing=" + dx, "passes.3.spacing=" + dx};
    auto setup = buildSetup<2>(loadScene(kScene, sets));
    if (!shifting)
        std::erase_if(setup.passes, [](const Pass& p) { return std::holds_alternative<ParticleShifting>(p); });
    return setup;
}

Errors runTo(SimulationSetup<2> setup, double end) {
    Simulation<2> sim(std::move(setup));
    const double e0 = kineticEnergy(sim.particles());
    while (sim.time() < end - 1e-12)
        sim.step(end - sim.time());
    return errorsAt(sim, e0);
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
    return runTo(buildSetup<2>(loadScene(std::filesystem::path(SPH_SOURCE_DIR) / "scenes" / scene, sets)), end);
}

} // namespace

TEST(TaylorGreen, TransportVelocityFollowsTheDecayFromARelaxedStartNotFromALattice) {
    // The transport velocity (taylor_green_tvf.toml) at 25^2 to t = 0.5. From the lattice the flow stretches the
    // arrangement at the hyperbolic points and breaks it down by t ~ 0.1 (README, Accurate water: an independent
    // replica of PySPH's equations does the same); from a 0.2 dx jitter relaxed before the run ([relaxation],
    // engine/particle_relaxation.hpp) it follows the decay. Measured: lattice energy error 0.53, L1 0.25; relaxed
    // 0.176 and 0.099. With the corrected gradient, h = 1.5 dx and Morris's viscosity without its guard as well
    // (taylor_green_tvf_kgc.toml): 0.0156 and 0.0317 (with the guard, viscous_eta = 0.1: 0.022 and 0.033). Bounds:
    // the lattice's breakdown halfway to the relaxed values, the relaxed runs' measured values with a 30 % margin (as
    // above).
    const Errors lattice = runScene("taylor_green_tvf.toml", 25, 0.5);
    const Errors relaxed =
        runScene("taylor_green_tvf.toml", 25, 0.5, {"particles.0.jitter=0.2", "particles.0.relax=true"});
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
