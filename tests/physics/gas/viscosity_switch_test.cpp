// The Cullen & Dehnen (2010) form of the viscosity_switch pass (physics/gas/viscosity_switch.hpp) on flows whose answer
// is known: a steady shear flow must not raise alpha_loc above alpha_min, a ballistic convergence
// must give the alpha_loc of their eq. 13 from the exact velocity gradient, and the scene key is checked.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "../../support/lattice.hpp"
#include "core/error.hpp"
#include "engine/simulation.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;

namespace {

// A 2-D gas lattice (rho = 1, c = 1 for gamma = 1.4: u = 1/(gamma (gamma - 1))) with grad-h density, the ideal-gas
// EOS, the Cullen & Dehnen switch and the grad-h force; v is set by `velocity` (x, y) -> (vx, vy).
template <class F>
SimulationSetup<2> gasLattice(int n, bool periodic, F velocity) {
    const double dx = 1.0 / n, gamma = 1.4;
    SimulationSetup<2> s;
    s.particles = test::lattice2d(n, n, dx, 1.0, 1.2);
    auto& p = s.particles;
    p.addField("internal_energy", FieldKind::Scalar);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.data("internal_energy")[i] = 1 / (gamma * (gamma - 1));
        const auto v = velocity(p.data("position", 0)[i], p.data("position", 1)[i]);
        p.data("velocity", 0)[i] = v[0];
        p.data("velocity", 1)[i] = v[1];
    }
    if (periodic) s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
    ViscositySwitch sw;
    sw.form = SwitchForm::CullenDehnen;
    GasForce force;
    force.alphaFromSwitch = true;
    s.passes = {GradhDensity{}, EquationOfState{EosType::IdealGas, gamma}, sw, force};
    s.timestep.mode = TimeStepMode::Adaptive;
    s.integrator = IntegratorType::VelocityVerlet;
    return s;
}

} // namespace

// A steady shear flow v = (0.1 sin 2 pi y, 0) on a periodic lattice: the rows slide past each other, div v = 0 and
// tr(V V) = V_xy V_yx = 0 (v_y = 0), so d(div v)/dt = 0 and A = 0 (the limiter xi would switch it off as well):
// alpha_loc must stay alpha_min = 0.1, at the start (where a = 0) and after 20 steps (the rows stay rows, a_x depends
// on y only). Only round-off in the pair sums moves A from 0 (measured alpha_loc - alpha_min: exactly 0 both times);
// 1e-12 is asserted. With alpha_loc at alpha_min the integrated alpha decays from its start at alpha_max.
TEST(ViscositySwitch, CullenDehnenStaysOffInAShearFlow) {
    Simulation<2> sim(gasLattice(24, true, [](double, double y) {
        return std::array<double, 2>{0.1 * std::sin(2 * std::numbers::pi * y), 0};
    }));
    auto maxLocal = [&] {
        const auto loc = sim.particles().scalar("viscosity_alpha_local");
        return *std::max_element(loc.begin(), loc.end());
    };
    const double start = maxLocal();
    EXPECT_NEAR(start, 0.1, 1e-12);
    for (int k = 0; k < 20; ++k)
        sim.step();
    std::printf("[ measured ] shear flow: max alpha_loc - alpha_min %.2e at the start, %.2e after 20 steps\n",
                start - 0.1, maxLocal() - 0.1);
    EXPECT_NEAR(maxLocal(), 0.1, 1e-12);
    const auto alpha = sim.particles().scalar("viscosity_alpha");
    EXPECT_LT(*std::max_element(alpha.begin(), alpha.end()), 1.0);
}

// Ballistic convergence v = -k (x - x_c) on an open 24 x 24 block (k = 10): a = 0 at the start and V = -k I, so
// d(div v)/dt = -tr(V V) = -2 k^2, R = -1 inside (every neighbour converges), no shear: xi = 1 and A = 2 k^2.
// alpha_loc = alpha_max H^2 A / (v_sig^2 + H^2 A) with H = kappa h_i and v_sig = c + k r_max, r_max the farthest
// neighbour inside H (w_ij = -k r_ij). Checked at the particles at least 4 dx from the edges (full kernel support).
// The SPH gradient of a linear field is exact here: its trace is -1/(Omega rho) sum_j m_j r_ij dW/dr = d by the
// definition of Omega (gradh_density.hpp), and the square lattice's symmetry makes it isotropic; so only round-off
// separates alpha_loc from eq. 13 (measured 1.0e-15 relative), and 1e-12 is asserted.
TEST(ViscositySwitch, CullenDehnenDetectsABallisticConvergence) {
    const int n = 24;
    const double k = 10, dx = 1.0 / n;
    Simulation<2> sim(gasLattice(n, false, [&](double x, double y) {
        return std::array<double, 2>{-k * (x - 0.5), -k * (y - 0.5)};
    }));
    const auto& p = sim.particles();
    const auto loc = p.scalar("viscosity_alpha_local");
    const auto h = p.scalar("smoothing_length");
    const auto c = p.scalar("sound_speed");
    int checked = 0;
    double worst = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double xi = p.data("position", 0)[i], yi = p.data("position", 1)[i];
        if (std::min({xi, yi, 1 - xi, 1 - yi}) < 4 * dx) continue;
        const double H = 2 * h[i];
        double rmax = 0;
        for (std::size_t j = 0; j < p.size(); ++j) {
            const double r = std::hypot(xi - p.data("position", 0)[j], yi - p.data("position", 1)[j]);
            if (r < H) rmax = std::max(rmax, r);
        }
        const double vsig = 0.5 * (c[i] + c[i]) + k * rmax, H2A = H * H * 2 * k * k;
        const double expected = 1.0 * H2A / (vsig * vsig + H2A);
        worst = std::max(worst, std::abs(loc[i] / expected - 1));
        ++checked;
    }
    std::printf("[ measured ] ballistic convergence: %d particles, alpha_loc within %.2e of eq. 13\n", checked, worst);
    EXPECT_GT(checked, 200);
    EXPECT_LT(worst, 1e-12);
}

// The scene key: form = "cullen_dehnen" builds the switch, an unknown form is an error naming the key.
TEST(ViscositySwitch, SceneFormKey) {
    const auto scene = sceneFile("sod_gradh.toml");
    const auto setup = buildSetup<1>(loadScene(scene, std::vector<std::string>{"passes.2.form=cullen_dehnen"}));
    const auto* sw = std::get_if<ViscositySwitch>(&setup.passes[2]);
    ASSERT_NE(sw, nullptr);
    EXPECT_EQ(sw->form, SwitchForm::CullenDehnen);
    try {
        (void)loadScene(scene, std::vector<std::string>{"passes.2.form=cullen"});
        FAIL() << "expected an error";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("form"), std::string::npos) << e.what();
    }
}
