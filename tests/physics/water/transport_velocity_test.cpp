// The transport velocity (physics/water/transport_velocity.hpp, Adami, Hu & Adams 2013): the background-pressure
// acceleration a_b = -(p_b/m_i) sum_j (V_i^2 + V_j^2) grad_i W_ij is the SPH gradient of a constant, so it vanishes on
// a regular lattice, points a displaced particle back to its site, sums to zero over the particles (each pair term is
// antisymmetric), and, added to the drift as dt/2 a_b per step, relaxes a disordered arrangement at rest towards a
// regular one while the velocities stay zero.
#include <gtest/gtest.h>

#include <cmath>

#include "integrators/integrator.hpp"
#include "tests/support/lattice.hpp"

using namespace sph;

namespace {

constexpr int kN = 20;
constexpr double kDx = 1.0 / kN;

SimulationSetup<2> setup(double jitter, double backgroundPressure = 100.0) {
    SimulationSetup<2> s;
    s.particles = test::lattice2d(kN, kN, kDx, 1.0, 1.0, jitter);
    s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
    s.kernel = KernelType::QuinticSpline;
    TransportVelocity tv;
    tv.backgroundPressure = backgroundPressure; // Adami: rho0 c0^2 = 100 with c0 = 10
    s.passes = {SummationDensity{}, EquationOfState{EosType::Tait, 1.0, 1.0, 10.0}, Momentum{}, tv};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.mode = TimeStepMode::Fixed;
    s.timestep.dt = 0.25 * kDx / 10; // Adami's CFL step 0.25 h / c0
    s.reorderEvery = 0;
    return s;
}

double rmsTransport(const Particles<2>& p) {
    double s = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < 2; ++d)
            s += std::pow(p.data(field::transport_acceleration, d)[i], 2);
    return std::sqrt(s / double(p.size()));
}

TEST(TransportVelocity, ZeroOnALatticeRestoringForADisplacedParticleAndMomentumFree) {
    Simulation<2> regular(setup(0));
    EXPECT_LT(rmsTransport(regular.particles()), 1e-9); // round-off of sums of ~1e4 terms of size ~1e4

    auto s = setup(0);
    const std::size_t k = 10 * kN + 10;
    s.particles.data("position", 0)[k] += 0.1 * kDx;
    Simulation<2> moved(std::move(s));
    const auto& p = moved.particles();
    EXPECT_LT(p.data(field::transport_acceleration, 0)[k], -1.0); // back towards its site, and not by round-off
    EXPECT_LT(std::abs(p.data(field::transport_acceleration, 1)[k]), 1e-9);
    double total[2] = {0, 0};
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int d = 0; d < 2; ++d)
            total[d] += p.data("mass")[i] * p.data(field::transport_acceleration, d)[i];
    EXPECT_LT(std::hypot(total[0], total[1]),
              1e-12 * p.data("mass")[k] * std::abs(p.data(field::transport_acceleration, 0)[k]) * kN * kN);
}

TEST(TransportVelocity, TheDriftKickRelaxesADisorderedArrangementAtRest) {
    // A lattice jittered by up to 0.1 dx, at rest: the kick moves the particles down the gradient of the number
    // density. The disorder is measured by the rms of a_b itself (p_b / m times the SPH gradient of a constant), the
    // same quantity in both runs (a_b scales with p_b: the control's is rescaled). Measured over 100 steps (t = 0.125,
    // a quarter of an acoustic crossing): with p_b = rho0 c0^2 it falls 6.7x and |v| stays below 0.018 c0; with a
    // negligible p_b (the pressure waves of the jitter alone moving the particles) it grows by 1.2x, |v| reaching
    // 0.057 c0. Bounds: a fall of more than 4x, and less than 1.5x without the kick.
    auto fall = [](double pb) {
        Simulation<2> sim(setup(0.1, pb));
        const double start = rmsTransport(sim.particles());
        for (int n = 0; n < 100; ++n)
            sim.step();
        return start / rmsTransport(sim.particles());
    };
    EXPECT_GT(fall(100.0), 4.0);
    EXPECT_LT(fall(1e-6), 1.5);
}

TEST(TransportVelocity, IntegratorAddsHalfTheKickToTheDrift) {
    // x' = v + dt/2 k: one velocity-Verlet step from v = 0 with a constant kick moves x by dt^2/2 k exactly; the
    // Runge-Kutta schemes add dt/2 k to every stage's position rate, so rk4 moves it by the same amount.
    for (auto type : {IntegratorType::VelocityVerlet, IntegratorType::LeapFrog, IntegratorType::RK4}) {
        AlignedVector<double> x{1.0}, v{0.0}, a{0.0}, k{3.0};
        Integrand<double> y;
        y.n = 1;
        y.positions.push_back({x.data(), v.data(), nullptr, k.data()});
        y.others.push_back({v.data(), a.data()});
        Integrator<double> integrator(type);
        integrator.step(
            y, 0.1, true, [] {}, [] {});
        EXPECT_NEAR(x[0], 1.0 + 0.5 * 0.1 * 0.1 * 3.0, 1e-15) << integratorName(type);
    }
}

} // namespace
