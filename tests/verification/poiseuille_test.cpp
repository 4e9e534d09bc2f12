// Steady plane Poiseuille flow (Morris, Fox & Zhu 1997): a weakly compressible fluid between two fixed walls
// 1 mm apart, periodic along the flow, driven by a body force g. The steady profile is the parabola
// u(y) = g / (2 nu) y (L - y). This is where the nested (strain-rate) SPH viscosity is known to fail: the
// divergence of a gradient does not see a velocity alternating row by row, and the profile settles into a zig-zag.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "engine/simulation.hpp"

using namespace sph;

namespace {

struct Profile {
    double zigzag;   // max |u_k - (u_{k-1} + u_{k+1})/2| over the rows, / u_max
    double offset;   // mean of u - u_exact, / u_max
    double shapeStd; // standard deviation of u - u_exact about that mean, / u_max
};

constexpr int kRows = 20, kColumns = 8, kWallRows = 4;
constexpr double kL = 1e-3, kNu = 1e-6, kRho0 = 1000, kG = 1e-4;
constexpr double kUmax = kG * kL * kL / (8 * kNu); // 1.25e-5 m/s

Profile poiseuille(ViscousForm form) {
    const double dx = kL / kRows;
    SimulationSetup<2> s;
    const int fluid = kRows * kColumns, walls = 2 * kWallRows * kColumns;
    s.particles = Particles<2>(static_cast<std::size_t>(fluid + walls));
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    int i = 0;
    auto put = [&](double x, double y) {
        p.data("position", 0)[i] = x;
        p.data("position", 1)[i] = y;
        p.data("mass")[i] = kRho0 * dx * dx;
        p.data("smoothing_length")[i] = 1.3 * dx;
        p.data("density")[i] = kRho0;
        ++i;
    };
    for (int a = 0; a < kColumns; ++a) // fluid first, column by column: row b of column 0 is particle b
        for (int b = 0; b < kRows; ++b)
            put((a + 0.5) * dx, (b + 0.5) * dx);
    for (int a = 0; a < kColumns; ++a) // walls: 4 fixed rows below y = 0 and above y = L (support 3.9 dx)
        for (int b = 0; b < kWallRows; ++b) {
            put((a + 0.5) * dx, -(b + 0.5) * dx);
            put((a + 0.5) * dx, kL + (b + 0.5) * dx);
        }
    s.boundaryCount = static_cast<std::size_t>(walls);
    s.box = Box<2>::make({0.0, -kWallRows * dx}, {kColumns * dx, kL + kWallRows * dx}, {true, false});
    s.kernel = KernelType::QuinticSpline;
    // c0 = 10 u_max keeps the Mach number at 0.1 (density varies by ~1e-4).
    s.passes = {SummationDensity{}, EquationOfState{EosType::Tait, 7.0, kRho0, 10 * kUmax}};
    if (form == ViscousForm::StrainRate) s.passes.push_back(StrainRate{});
    s.passes.push_back(Momentum{PressureForm::Symmetric, std::nullopt, kNu * kRho0, {kG, 0, 0}, form});
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.mode = TimeStepMode::Adaptive;
    s.timestep.cfl = 0.25;
    s.reorderEvery = 0; // keep particle b of column 0 at index b
    Simulation<2> sim(std::move(s));
    // The slowest transient decays as exp(-pi^2 nu t / L^2): after t = 1 s it is e^-9.9 of its start.
    while (sim.time() < 1.0 - 1e-12)
        sim.step(1.0 - sim.time());
    const auto& q = sim.particles();
    std::vector<double> u(kRows), err(kRows);
    double offset = 0;
    for (int b = 0; b < kRows; ++b) {
        const double y = q.data("position", 1)[b];
        u[b] = q.data("velocity", 0)[b];
        err[b] = u[b] - kG / (2 * kNu) * y * (kL - y);
        offset += err[b] / kRows;
    }
    Profile r{0, offset / kUmax, 0};
    for (int b = 1; b + 1 < kRows; ++b)
        r.zigzag = std::max(r.zigzag, std::abs(u[b] - 0.5 * (u[b - 1] + u[b + 1])));
    r.zigzag /= kUmax;
    for (int b = 0; b < kRows; ++b)
        r.shapeStd += (err[b] - offset) * (err[b] - offset) / kRows;
    r.shapeStd = std::sqrt(r.shapeStd) / kUmax;
    return r;
}

} // namespace

TEST(Poiseuille, MorrisViscosityGivesTheParabola) {
    const Profile m = poiseuille(ViscousForm::Morris);
    std::printf("morris: zigzag %.4f, offset %.4f, shape std %.4f (of u_max)\n", m.zigzag, m.offset, m.shapeStd);
    // Shape: the curvature of the profile is the viscous Laplacian's; its lattice error is of the order of the
    // kernel's gradient-moment deviation (~1e-3 for the quintic spline): 1% leaves a margin (measured 0.17%).
    EXPECT_LT(m.shapeStd, 0.01);
    // Smooth: the discrete second difference of the exact parabola is g dx^2 / (2 nu) = 0.25% of u_max.
    EXPECT_LT(m.zigzag, 0.03);
    // Offset: fixed boundary particles at rest put the effective no-slip plane about 0.6 dx beyond the wall, a
    // wider channel by 2 delta: offset ~ 4 delta / L = 0.12 (measured 0.1375). Documented, not yet corrected
    // (Morris' extrapolated wall velocities would).
    EXPECT_GT(m.offset, 0.05);
    EXPECT_LT(m.offset, 0.2);
}

TEST(Poiseuille, StrainRateViscosityZigZags) {
    const Profile s = poiseuille(ViscousForm::StrainRate);
    std::printf("strain rate: zigzag %.4f, offset %.4f, shape std %.4f (of u_max)\n", s.zigzag, s.offset, s.shapeStd);
    // The known failure: rows alternate by a large fraction of u_max (measured 0.79).
    EXPECT_GT(s.zigzag, 0.3);
}
