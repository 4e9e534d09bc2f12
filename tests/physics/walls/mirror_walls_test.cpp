// Liu & Liu's type II virtual particles (physics/walls/mirror_walls.hpp): the ghosts' construction (single and corner
// images, the slip rules), water at rest in a mirror-walled tank in 2-D and 3-D
// (scenes/walls/hydrostatic_tank_2d_mirror.toml), Poiseuille flow between mirror plates against the series solution of
// Morris, Fox & Zhu (1997), the exact conservation of the momentum along free-slip mirror walls, determinism, and the
// set-ups that are refused.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "physics/walls/mirror_walls.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

fs::path scenePath(const char* name) {
    return sceneFile(name);
}

template <int Dim>
void runTo(Simulation<Dim>& sim, double t) {
    while (sim.time() < t - 1e-12)
        sim.step(t - sim.time());
}

// The hydrostatic error of the fluid: mean and max |p - rho0 g (H - y)| / (rho0 g H), the fastest speed, and whether
// every particle stayed inside the tank [0, 1]^Dim (open top).
struct TankState {
    double meanErr = 0, maxErr = 0, vmax = 0;
    double surfaceSpread = 0; // max - min height of the top row (initially at H - dx/2)
    bool inside = true;
};
template <int Dim>
TankState tankState(const Simulation<Dim>& sim, double dx) {
    const auto& p = sim.particles();
    const std::size_t fluid = p.size() - sim.setup().boundaryCount;
    const double rho0 = 1000, g = 9.81, H = 1.0;
    TankState s;
    double top = -1, topLow = 2;
    for (std::size_t i = 0; i < fluid; ++i) {
        const double y = p.data(field::position, 1)[i];
        if (y > H - dx) top = std::max(top, y), topLow = std::min(topLow, y);
        const double err = std::abs(p.data(field::pressure)[i] - rho0 * g * (H - y)) / (rho0 * g * H);
        s.meanErr += err / static_cast<double>(fluid);
        s.maxErr = std::max(s.maxErr, err);
        double v2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double x = p.data(field::position, d)[i], v = p.data(field::velocity, d)[i];
            v2 += v * v;
            if (x < 0 || (d != 1 && x > 1)) s.inside = false;
        }
        s.vmax = std::max(s.vmax, std::sqrt(v2));
    }
    s.surfaceSpread = top - topLow;
    return s;
}

// Morris, Fox & Zhu (1997) eq. 22, the plates at y = 0 and y = L (as tests/physics/walls/walls_test.cpp).
constexpr double kL = 1e-3, kNu = 1e-6, kF = 1e-4;
double poiseuille(double y, double t) {
    double u = kF / (2 * kNu) * y * (kL - y);
    for (int n = 0; n < 200; ++n) {
        const double k = 2 * n + 1;
        u -= 4 * kF * kL * kL / (kNu * std::pow(std::numbers::pi, 3) * k * k * k) *
             std::sin(k * std::numbers::pi * y / kL) *
             std::exp(-k * k * std::numbers::pi * std::numbers::pi * kNu * t / (kL * kL));
    }
    return u;
}

// poiseuille_2d.toml with mirror plates (no wall particles, no wall_pressure pass).
constexpr const char* kPoiseuilleMirror = R"(
[scene]
name = "poiseuille_2d_mirror"
dimension = 2
end_time = 1.0
[kernel]
type = "quintic_spline"
[domain]
lo = [0.0, -0.5e-3]
hi = [0.4e-3, 1.5e-3]
periodic = [true, false]
[integrator]
type = "velocity_verlet"
[time_step]
mode = "adaptive"
cfl = 0.25
[search]
reorder_every = 0
[[particles]]
lo = [0.0, 0.0]
hi = [0.4e-3, 1.0e-3]
spacing = 5.0e-5
density = 1000.0
smoothing_length_factor = 1.0
[[particles]]
generator = "container"
lo = [0.0, 0.0]
hi = [0.4e-3, 1.0e-3]
walls = ["y_lo", "y_hi"]
boundary = "mirror"
[[passes]]
type = "equation_of_state"
eos = "tait"
gamma = 7.0
rho0 = 1000.0
c0 = 1.25e-4
[[passes]]
type = "continuity_density"
[[passes]]
type = "momentum"
viscosity = 1.0e-3
viscous_form = "morris"
viscous_eta = 0.0
body_force = [1.0e-4, 0.0]
)";

// hydrostatic_tank_3d.toml at 8^3 (dx = 1/8) with mirror walls (four sides and the bottom; the top open).
constexpr const char* kTank3dMirror = R"(
[scene]
name = "hydrostatic_tank_3d_mirror"
dimension = 3
end_time = 1.0
[kernel]
type = "quintic_spline"
[domain]
lo = [-0.5, -0.5, -0.5]
hi = [1.5, 1.6, 1.5]
[integrator]
type = "velocity_verlet"
[time_step]
mode = "adaptive"
cfl = 0.25
[[particles]]
lo = [0.0, 0.0, 0.0]
hi = [1.0, 1.0, 1.0]
spacing = 0.125
density = 1000.0
hydrostatic = true
smoothing_length_factor = 1.0
[[particles]]
generator = "container"
lo = [0.0, 0.0, 0.0]
hi = [1.0, 1.25, 1.0]
boundary = "mirror"
[[passes]]
type = "continuity_density"
[[passes]]
type = "density_diffusion"
delta = 0.1
form = "fourtakas"
[[passes]]
type = "equation_of_state"
eos = "tait"
gamma = 7.0
rho0 = 1000.0
c0 = "auto"
[[passes]]
type = "momentum"
body_force = [0.0, -9.81, 0.0]
artificial_viscosity = { alpha = 0.02, beta = 0.0 }
)";

double poiseuilleL2(const Simulation<2>& sim, double t) {
    const auto& p = sim.particles();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < p.size() - sim.setup().boundaryCount; ++i) {
        const double e = poiseuille(p.data(field::position, 1)[i], t), u = p.data(field::velocity, 0)[i];
        num += (u - e) * (u - e);
        den += e * e;
    }
    return std::sqrt(num / den);
}

// A periodic channel between two mirror plates (y = 0 and y = 1), no body force, random velocities: what the walls do
// to the momentum. Weakly compressible (c0 = 20 x the speeds), artificial and Morris viscosity both on, so every
// term of the momentum pass acts across the walls.
std::string channelScene(int dim, const char* slip) {
    const bool three = dim == 3;
    const std::string lo = three ? "[0.0, 0.0, 0.0]" : "[0.0, 0.0]", hi = three ? "[0.8, 1.0, 0.8]" : "[0.8, 1.0]";
    return std::string("[scene]\nname = \"channel\"\ndimension = ") + std::to_string(dim) +
           "\nend_time = 1.0\n[kernel]\ntype = \"wendland_c2\"\n[domain]\nlo = " +
           (three ? "[0.0, -0.5, 0.0]" : "[0.0, -0.5]") + "\nhi = " + (three ? "[0.8, 1.5, 0.8]" : "[0.8, 1.5]") +
           "\nperiodic = " + (three ? "[true, false, true]" : "[true, false]") +
           "\n[integrator]\ntype = \"velocity_verlet\"\n[time_step]\nmode = \"fixed\"\ndt = 5e-4\n"
           "[[particles]]\nlo = " +
           lo + "\nhi = " + hi +
           "\nspacing = 0.1\ndensity = 1.0\n"
           "smoothing_length_factor = 1.3\n[[particles]]\ngenerator = \"container\"\nlo = " +
           lo + "\nhi = " + hi + "\nwalls = [\"y_lo\", \"y_hi\"]\nboundary = \"mirror\"\nslip = \"" + slip +
           "\"\n[[passes]]\ntype = \"continuity_density\"\n[[passes]]\ntype = \"equation_of_state\"\neos = \"tait\"\n"
           "gamma = 7.0\nrho0 = 1.0\nc0 = 20.0\n[[passes]]\ntype = \"momentum\"\nviscosity = 0.01\n"
           "viscous_form = \"morris\"\nartificial_viscosity = { alpha = 0.1, beta = 0.0 }\n";
}

// Runs the channel from random velocities (|v| <= 1, a fixed sequence) for `steps` steps; returns the momentum change
// along each axis relative to the initial sum m |v| (the scale of the momentum).
template <int Dim>
std::array<double, Dim> channelMomentumChange(const char* slip, int steps) {
    auto setup = buildSetup<Dim>(parseScene(channelScene(Dim, slip), "channel"));
    auto& p = setup.particles;
    std::uint64_t state = 12345;
    auto uniform = [&] { // a 64-bit LCG (Knuth's MMIX constants): the same numbers on every platform
        state = state * 6364136223846793005ULL + 1442695040888963407ULL;
        return double(state >> 11) / double(1ULL << 53);
    };
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < Dim; ++d)
            p.data(field::velocity, d)[i] = 2 * uniform() - 1;
    Simulation<Dim> sim(std::move(setup));
    double scale = 0;
    const auto& q = sim.particles();
    for (std::size_t i = 0; i < q.size(); ++i) {
        double v2 = 0;
        for (int d = 0; d < Dim; ++d)
            v2 += q.data(field::velocity, d)[i] * q.data(field::velocity, d)[i];
        scale += q.data(field::mass)[i] * std::sqrt(v2);
    }
    const Totals before = sim.totals();
    for (int k = 0; k < steps; ++k)
        sim.step();
    const Totals after = sim.totals();
    std::array<double, Dim> change{};
    for (int d = 0; d < Dim; ++d)
        change[static_cast<std::size_t>(d)] =
            std::abs(after.momentum[static_cast<std::size_t>(d)] - before.momentum[static_cast<std::size_t>(d)]) /
            scale;
    EXPECT_EQ(sim.wallCrossings(), 0);
    return change;
}

} // namespace

TEST(MirrorGhosts, ACornerParticleGetsItsSingleAndDoubleImages) {
    // Walls x = 0 (no-slip) and y = 0 (free-slip), reach 0.5. Particle 0 sits in the corner: the x image, the y image
    // and the double image; particle 1 is near x = 0 only; particle 2 is far from both.
    MirrorWalls walls;
    walls.planes = {{0, 0.0, true, WallSlip::NoSlip}, {1, 0.0, true, WallSlip::FreeSlip}};
    Particles<2> p(3);
    p.addField(field::density, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    p.addField(field::strain_rate, FieldKind::Tensor);
    const double x[3][2] = {{0.1, 0.2}, {0.3, 2.0}, {2.0, 2.0}};
    for (std::size_t i = 0; i < 3; ++i) {
        for (int d = 0; d < 2; ++d) {
            p.data(field::position, d)[i] = x[i][d];
            p.data(field::velocity, d)[i] = 1.0 + d + 10.0 * double(i); // (1, 2), (11, 12), ...
        }
        p.data(field::density)[i] = 1000 + double(i);
        for (int c = 0; c < 4; ++c)
            p.data(field::strain_rate, c)[i] = 1.0 + c; // xx = 1, xy = 2, yx = 3, yy = 4
    }
    MirrorGhosts<2, double> ghosts;
    ghosts.select(walls, p, 3, 0.5);
    ASSERT_EQ(ghosts.count(), 4u);
    ghosts.append(walls, p, 3);
    ASSERT_EQ(p.size(), 7u);
    // Expected: position, velocity (no-slip across x: -v; free-slip across y: v_y reversed; both: the two in turn),
    // density copied, the off-diagonal strain rate reversed by a single mirror and kept by the double one.
    const double want[4][7] = {{-0.1, 0.2, -1, -2, 1000, -2, 1},
                               {0.1, -0.2, 1, -2, 1000, -2, 1},
                               {-0.1, -0.2, -1, 2, 1000, 2, 1},
                               {-0.3, 2.0, -11, -12, 1001, -2, 1}};
    for (std::size_t g = 0; g < 4; ++g) {
        const std::size_t i = 3 + g;
        EXPECT_DOUBLE_EQ(p.data(field::position, 0)[i], want[g][0]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::position, 1)[i], want[g][1]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::velocity, 0)[i], want[g][2]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::velocity, 1)[i], want[g][3]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::density)[i], want[g][4]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::strain_rate, 1)[i], want[g][5]) << g;
        EXPECT_DOUBLE_EQ(p.data(field::strain_rate, 0)[i] / 1.0, want[g][6]) << g;
    }
    // In 3-D a particle in a corner of three walls has 7 images (2^3 - 1).
    MirrorWalls corner;
    corner.planes = {
        {0, 0.0, true, WallSlip::NoSlip}, {1, 0.0, true, WallSlip::NoSlip}, {2, 1.0, false, WallSlip::NoSlip}};
    Particles<3> q(1);
    q.addField(field::velocity, FieldKind::Vector);
    q.data(field::position, 0)[0] = 0.1, q.data(field::position, 1)[0] = 0.1, q.data(field::position, 2)[0] = 0.9;
    MirrorGhosts<3, double> g3;
    g3.select(corner, q, 1, 0.5);
    EXPECT_EQ(g3.count(), 7u);
    g3.append(corner, q, 1);
    EXPECT_DOUBLE_EQ(q.data(field::position, 2)[7], 1.1); // the last: the triple image (-0.1, -0.1, 1.1)
    EXPECT_DOUBLE_EQ(q.data(field::position, 0)[7], -0.1);
}

TEST(MirrorWalls, HydrostaticTankPressureFollowsRhoGDepthAndNothingLeaks) {
    // hydrostatic_tank_2d_mirror.toml as shipped: 20 x 20 water particles released from the hydrostatic density, t =
    // 0.3 s (6.7 acoustic crossings 2 H / c0). Measured (OMP_NUM_THREADS=2): mean |p - rho0 g (H - y)| = 0.44 % of
    // rho0 g H, max 2.6 % (the bottom row, still settling), |v| <= 0.0016 m/s, the top row flat to 1e-5 m. The whole
    // run (sph run, t = 2 s): 0.70 %, 2.5 %, 0.0004 m/s at 0.5 s; 0.23 %, 1.4 %, 0.0008 m/s at 1 s; 0.34 %, 1.4 %,
    // 0.0009 m/s at 2 s (the dummy walls of hydrostatic_tank_2d.toml at 1 s: 0.56 %, 1.3 %, 0.009 m/s). Bounds: about
    // twice the measured values at 0.3 s; the surface as walls_test's (a tenth of a spacing).
    Simulation<2> sim(buildSetup<2>(loadScene(scenePath("hydrostatic_tank_2d_mirror.toml"))));
    EXPECT_EQ(sim.setup().boundaryCount, 0u); // no wall particle is stored
    EXPECT_EQ(sim.particles().size(), 400u);
    runTo(sim, 0.3);
    const TankState s = tankState(sim, 0.05);
    EXPECT_LT(s.meanErr, 0.009);
    EXPECT_LT(s.maxErr, 0.05);
    EXPECT_LT(s.vmax, 0.0035);
    EXPECT_LT(s.surfaceSpread, 0.1 * 0.05);
    EXPECT_TRUE(s.inside);
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(MirrorWalls, ThreeDimensionalTankIsHydrostaticToo) {
    // The 3-D tank at 8^3 (walls_test's size and time for the dummy walls), t = 0.5 s: measured mean pressure error
    // 1.2 % of rho0 g H, max 3.2 %, |v| <= 0.0024 m/s, the top layer flat to 1e-4 m (the dummy walls: 1.1 %, 2.6 %,
    // 0.034 m/s). Bounds: about twice those; nothing leaves the tank.
    Simulation<3> sim(buildSetup<3>(parseScene(kTank3dMirror, "hydrostatic_tank_3d_mirror")));
    EXPECT_EQ(sim.particles().size(), 512u);
    runTo(sim, 0.5);
    const TankState s = tankState(sim, 0.125);
    EXPECT_LT(s.meanErr, 0.025);
    EXPECT_LT(s.maxErr, 0.065);
    EXPECT_LT(s.vmax, 0.005);
    EXPECT_LT(s.surfaceSpread, 0.1 * 0.125);
    EXPECT_TRUE(s.inside);
    EXPECT_EQ(sim.wallCrossings(), 0);
}

TEST(MirrorWalls, PoiseuilleBetweenMirrorPlatesFollowsTheSeries) {
    // 40 rows across the channel (8 columns, periodic), quintic h = dx, no-slip mirror plates (ghost velocity -v),
    // Morris viscosity without its guard (viscous_eta = 0, as poiseuille_2d.toml). Measured: L2 error 0.077 % at
    // t = 0.1 s, 0.058 % at 0.2, 0.053 % at 0.3, 0.051 % at 0.5 (the steady state); the dummy walls of walls_test at
    // this resolution: 0.105 % to 0.089 %. With Morris's guard (0.1) both were 0.33-0.35 % rising to 0.69-0.73 %.
    // The issue's bound: 1 %.
    const std::vector<std::string> sets{"particles.0.spacing=2.5e-5", "particles.0.hi=[2e-4, 1e-3]",
                                        "particles.1.hi=[2e-4, 1e-3]", "domain.hi=[2e-4, 1.5e-3]"};
    Simulation<2> mirror(buildSetup<2>(parseScene(kPoiseuilleMirror, "poiseuille_2d_mirror", sets)));
    for (double t : {0.1, 0.2, 0.3, 0.5}) {
        runTo(mirror, t);
        const double err = poiseuilleL2(mirror, t);
        std::printf("Poiseuille between mirror plates, 40 rows: L2 error %.3f %% at t = %.1f s\n", 100 * err, t);
        EXPECT_LT(err, 0.01) << "t = " << t;
    }
    EXPECT_EQ(mirror.wallCrossings(), 0);
}

TEST(MirrorWalls, FreeSlipWallsConserveTheMomentumAlongThemExactly) {
    // The total force of one mirror plane on the fluid is normal to it (physics/walls/mirror_walls.hpp: the pair forces
    // F(i, j') and F(j, i') are mirror images), so with free-slip walls at y = 0 and y = 1 the momentum along x (and z)
    // is conserved to round-off, whatever the flow, while the walls push along y. Measured over 40 steps (2-D) and 20
    // (3-D) from random velocities, relative to sum m |v|: along x 4.5e-17 (2-D), 1.4e-17 and along z 8.4e-18 (3-D),
    // round-off of sums of order 1 (eps = 1.1e-16); along y 0.11 (2-D). No-slip walls (ghost velocity -v) drag the
    // flow: 6.8e-4 along x. Bounds: 1e-14 (100 eps, far below any wall drag) and the drag at least 1e-4.
    const auto free2 = channelMomentumChange<2>("free_slip", 40);
    EXPECT_LT(free2[0], 1e-14);
    EXPECT_GT(free2[1], 0.01); // the walls do act
    const auto noslip2 = channelMomentumChange<2>("no_slip", 40);
    EXPECT_GT(noslip2[0], 1e-4);
    const auto free3 = channelMomentumChange<3>("free_slip", 20);
    EXPECT_LT(free3[0], 1e-14);
    EXPECT_LT(free3[2], 1e-14);
}

TEST(MirrorWalls, OneAndTwoThreadsGiveTheSameBits) {
    // The ghosts are chosen in particle order and written by static chunks: 20 steps of the mirror tank end in the
    // same bits with 1 and with 2 threads.
    const Scene scene = loadScene(scenePath("hydrostatic_tank_2d_mirror.toml"));
    auto run = [&](int threads) {
        const int saved = omp_get_max_threads();
        omp_set_num_threads(threads);
        auto setup = buildSetup<2>(scene);
        setup.serialBelowPairs = 0; // every thread on every step, however small the scene
        Simulation<2> sim(std::move(setup));
        for (int k = 0; k < 20; ++k)
            sim.step();
        sim.synchronise();
        omp_set_num_threads(saved);
        return sim.particles();
    };
    const auto one = run(1), two = run(2);
    ASSERT_EQ(one.size(), two.size());
    for (const auto& name : one.fieldNames())
        for (int c = 0; c < componentCount(one.kind(name), 2); ++c)
            for (std::size_t i = 0; i < one.size(); ++i)
                ASSERT_EQ(one.component(name, c)[i], two.component(name, c)[i]) << name << "[" << c << "] of " << i;
}

TEST(MirrorWalls, BadSetUpsAreRefusedWithTheFix) {
    const std::string tank = [] {
        std::ifstream in(scenePath("hydrostatic_tank_2d_mirror.toml"));
        std::ostringstream s;
        s << in.rdbuf();
        return s.str();
    }();
    auto refused = [&](const std::string& text, std::vector<std::string> sets, const std::string& part) {
        try {
            Simulation<2> sim(buildSetup<2>(parseScene(text, "bad", sets)));
            ADD_FAILURE() << "accepted; expected: " << part;
        } catch (const InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
        }
    };
    auto replaced = [&](std::string from, const std::string& to) {
        std::string t = tank;
        const std::size_t at = t.find(from);
        EXPECT_NE(at, std::string::npos) << from;
        return t.replace(at, from.size(), to);
    };
    const std::string wallParticles = "spacing = 0.05\ndensity = 1000.0\nsmoothing_length_factor = 1.0\n";
    // A mirror block must be a container; it lays no particles, so particle keys are refused.
    refused(
        replaced(
            "generator = \"container\"\nlo = [0.0, 0.0]\nhi = [1.0, 1.2]\nboundary = \"mirror\"\nslip = \"no_slip\"\n",
            "lo = [0.0, 0.0]\nhi = [1.0, 1.2]\nboundary = \"mirror\"\n" + wallParticles),
        {}, "mirror walls are the faces of a container: use generator = \"container\"");
    refused(tank, {"particles.1.spacing=0.05"}, "mirror walls lay no particles");
    refused(tank, {"particles.1.slip=\"sticky\""}, "particles[1].slip = \"sticky\": must be one of no_slip, free_slip");
    // A wall across a periodic axis.
    refused(tank, {"domain.periodic=[true, false]"}, "axis 0 is periodic");
    // The ghosts must fit in a bounded domain: the quintic support 3h = 0.15 (x 1.1) behind the wall at y = 0.
    refused(tank, {"domain.lo=[-0.2, -0.1]"}, "widen [domain] by the kernel support beyond the wall");
    // A fluid particle behind a wall.
    refused(tank, {"particles.0.lo=[-0.1, 0.0]"}, "lies behind the mirror wall at position[0] = 0");
    // Mirror and dummy walls in one scene.
    refused(replaced("[[passes]]\ntype = \"momentum\"",
                     "[[passes]]\ntype = \"wall_pressure\"\n[[passes]]\ntype = \"momentum\"") +
                "\n[[particles]]\ngenerator = \"container\"\nlo = [0.0, 0.0]\nhi = [1.0, 1.2]\n" + wallParticles,
            {}, "mirror and dummy walls cannot be mixed");
    // slip on a dummy container.
    refused(replaced("boundary = \"mirror\"\n", "boundary = \"dummy\"\n" + wallParticles), {},
            "particles[1].slip = \"no_slip\": is for boundary = \"mirror\"");
}
