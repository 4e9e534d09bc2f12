// EDAC (physics/water/edac.hpp, Ramachandran & Puri 2019): dp/dt = -rho c^2 div v + nu_e lap p with nu_e = alpha h c
// / 8. On a periodic lattice both terms are checked against their continuum values for a sine wave (the SPH divergence
// and Laplacian of a resolved wave are exact up to the kernel's smoothing, a relative error ~ k^2 h^2), and a scene
// that mixes EDAC with an equation of state is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "scenes/scene.hpp"
#include "tests/support/lattice.hpp"

using namespace sph;

namespace {

constexpr int kN = 40;
constexpr double kDx = 1.0 / kN, kC = 10.0;
const double kK = 2 * std::numbers::pi;

// The rate dp/dt of a lattice at rest carrying p = sin(k x), or with v_x = sin(k x) and p = 0; returns the largest
// relative deviation from the continuum value over the particles (relative to the wave's amplitude).
double worstDeviation(bool pressureWave) {
    SimulationSetup<2> s;
    s.particles = test::lattice2d(kN, kN, kDx, 1.0, 1.0);
    s.particles.addField("pressure", FieldKind::Scalar);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const double x = s.particles.data("position", 0)[i];
        (pressureWave ? s.particles.data("pressure") : s.particles.data("velocity", 0))[i] = std::sin(kK * x);
    }
    s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
    s.kernel = KernelType::QuinticSpline;
    Edac edac;
    edac.c0 = kC;
    s.passes = {SummationDensity{}, edac, Momentum{}};
    Simulation<2> sim(std::move(s));
    const auto& p = sim.particles();
    const double nu = edac.alpha * kDx * kC / 8;
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double x = p.data("position", 0)[i];
        const double exact = pressureWave ? -nu * kK * kK * std::sin(kK * x)  // nu lap p
                                          : -kC * kC * kK * std::cos(kK * x); // -rho c^2 du/dx, rho = 1
        const double scale = pressureWave ? nu * kK * kK : kC * kC * kK;
        worst = std::max(worst, std::abs(p.data(field::pressure_rate)[i] - exact) / scale);
    }
    return worst;
}

TEST(Edac, DiffusionAndDivergenceOfASineWaveMatchTheContinuum) {
    // Measured (40 x 40, quintic h = dx, k = 2 pi, so k h = 0.157): the Laplacian term is off by at most 0.90 % of
    // nu_e k^2, the divergence term by 0.51 % of rho c^2 k, both the kernel's smoothing of the wave (an error of
    // order (k h)^2 = 2.5 % times a kernel constant below one). Bounds: 1.5 % and 1 %.
    EXPECT_LT(worstDeviation(true), 0.015);
    EXPECT_LT(worstDeviation(false), 0.01);
}

TEST(Edac, RefusedBesideAnEquationOfState) {
    const std::string scene = R"(
[scene]
name = "edac_eos"
dimension = 2
end_time = 0.1
[time_step]
mode = "fixed"
dt = 0.001
[domain]
lo = [0.0, 0.0]
hi = [1.0, 1.0]
periodic = [true, true]
[[particles]]
lo = [0.0, 0.0]
hi = [1.0, 1.0]
spacing = 0.1
density = 1.0
smoothing_length_factor = 1.0
[[passes]]
type = "summation_density"
[[passes]]
type = "edac"
c0 = 10.0
[[passes]]
type = "equation_of_state"
eos = "tait"
c0 = 10.0
[[passes]]
type = "momentum"
)";
    try {
        parseScene(scene, "edac_eos");
        FAIL() << "accepted";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("passes[1] (edac): it evolves the pressure itself"), std::string::npos)
            << e.what();
    }
}

} // namespace
