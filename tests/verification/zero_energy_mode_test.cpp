// The lecture's zero-energy mode (scenes/failures/zero_energy_mode.toml): on a regular lattice the SPH derivative of
// the zig-zag field v_i = +-A (the Nyquist mode) vanishes pair by pair, so nothing restores it at linear order; the
// smooth mode of the same scene is an ordinary sound wave.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

double kineticEnergy(const Simulation<1>& sim) {
    const auto& p = sim.particles();
    double k = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        k += 0.5 * p.data("mass")[i] * p.data("velocity")[i] * p.data("velocity")[i];
    return k;
}

// The time of the first minimum of the kinetic energy (the mode's quarter swing: its energy all in compression), up
// to tEnd.
double firstStandstill(const std::vector<std::string>& sets, double tEnd) {
    Simulation<1> sim(buildSetup<1>(loadScene(sceneFile("zero_energy_mode"), sets)));
    double previous = kineticEnergy(sim), previousTime = 0;
    while (sim.time() < tEnd - 1e-12) {
        sim.step();
        const double k = kineticEnergy(sim);
        if (k > previous) return previousTime;
        previous = k, previousTime = sim.time();
    }
    return INFINITY;
}

} // namespace

TEST(ZeroEnergyMode, TheZigZagFieldHasNoSphDerivativeOnALattice) {
    // At t = 0 (the first evaluation) the continuity rate and the acceleration of every particle cancel pair by pair;
    // the smooth mode (wavelength 1) has drho/dt = -rho dv/dx = -2 pi A cos(2 pi x), to the kernel's accuracy.
    const Simulation<1> zigzag(buildSetup<1>(loadScene(sceneFile("zero_energy_mode"))));
    const auto& p = zigzag.particles();
    double rate = 0, accel = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        rate = std::max(rate, std::abs(p.data("density_rate")[i]));
        accel = std::max(accel, std::abs(p.data("acceleration")[i]));
    }
    // Each sum holds terms of size rho A / dx = 1: what is left is their round-off.
    EXPECT_LT(rate, 1e-12);
    EXPECT_LT(accel, 1e-12);
    // On a periodic lattice the discrete operator maps a sine to a sine: rate_i = -g 2 pi A cos(2 pi x_i) exactly,
    // with g the kernel's gradient lattice sum at this wavelength (1 in the continuum).
    const std::vector<std::string> smoothMode{"particles.0.velocity_perturbation.mode=[1.0]"};
    const Simulation<1> smooth(buildSetup<1>(loadScene(sceneFile("zero_energy_mode"), smoothMode)));
    const auto& q = smooth.particles();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < q.size(); ++i) {
        const double c = -2 * M_PI * 0.01 * std::cos(2 * M_PI * q.data("position")[i]);
        num += q.data("density_rate")[i] * c, den += c * c;
    }
    const double g = num / den;
    double residual = 0;
    for (std::size_t i = 0; i < q.size(); ++i)
        residual = std::max(residual, std::abs(q.data("density_rate")[i] +
                                               g * 2 * M_PI * 0.01 * std::cos(2 * M_PI * q.data("position")[i])));
    std::printf("smooth mode: drho/dt = -g rho dv/dx with g = %.5f, residual %.2e\n", g, residual);
    EXPECT_LT(residual, 1e-12);
    EXPECT_NEAR(g, 1.0, 0.05); // measured 1.021: the cubic spline's gradient sum at h = 1.3 dx
}

TEST(ZeroEnergyMode, OnlyTheLatticeDistortionRestoresItSoItsSwingSlowsAsItsAmplitudeShrinks) {
    // A linear mode swings in a time independent of its amplitude: the smooth mode's quarter period is the acoustic
    // lambda / (4 c0) = 0.25 (to the gradient sum g) at A = 0.01 and 0.0025 alike. The zig-zag's restoring force comes
    // only from the distortion of the lattice it causes (second order in A), so its swing lengthens as A shrinks
    // (measured: 0.176 at 0.01, 0.351 at 0.0025, as A^-1/2) and tends to infinity at linear order, where the
    // continuum's would take 0.005.
    const std::string smooth = "particles.0.velocity_perturbation.mode=[1.0]";
    const double wave = firstStandstill({smooth, "particles.0.velocity_perturbation.amplitude=0.01"}, 0.4);
    const double quieter = firstStandstill({smooth, "particles.0.velocity_perturbation.amplitude=0.0025"}, 0.4);
    std::printf("smooth mode: first standstill at t = %.4f (A = 0.01), %.4f (A = 0.0025)\n", wave, quieter);
    EXPECT_NEAR(wave, 0.25, 0.25 * 0.05);   // the acoustic quarter period, within the gradient sum g (above)
    EXPECT_NEAR(quieter, wave, 2 * 0.0005); // independent of the amplitude: a linear mode (two steps of 0.0005)
    const double large = firstStandstill({"particles.0.velocity_perturbation.amplitude=0.01"}, 0.4);
    const double small = firstStandstill({"particles.0.velocity_perturbation.amplitude=0.0025"}, 0.6);
    std::printf("zig-zag mode: first standstill at t = %.4f (A = 0.01), %.4f (A = 0.0025)\n", large, small);
    EXPECT_GT(large, 20 * 0.005);  // 20 times slower than the continuum's swing at its wavelength
    EXPECT_GT(small / large, 1.5); // a linear mode would give 1
}
