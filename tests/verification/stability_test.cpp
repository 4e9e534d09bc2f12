// The stability suite (issue 4): classic SPH failures, each reproduced and then cured, with the threshold derived or
// measured beside each assertion. (The run-time detection of a blow-up is in stability_health_test.cpp.)
//   1. a shock without artificial viscosity rings; Monaghan's viscosity removes the ringing;
//   3. the pairing instability (Dehnen & Aly 2012): the cubic spline pairs particles up at a high neighbour number,
//      Wendland C2 does not;
//   6. variable h without symmetrisation breaks action and reaction; every symmetrisation conserves momentum;
//   7. the zero-energy (checkerboard) mode: invisible to the SPH gradient, so the strain-rate viscosity keeps it; the
//      Morris Laplacian and Monaghan's viscosity damp it at the rates their lattice sums predict.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "engine/simulation.hpp"
#include "kernels/kernel.hpp"
#include "tests/support/shock_tube.hpp"

using namespace sph;

namespace {

// ---- 1. a shock without artificial viscosity -------------------------------------------------------------------

const ExactRiemann kLiu({1.0, 0.0, 1.0}, {0.25, 0.0, 0.1795}, 1.4);

struct Plateau {
    double maxDeviation; // max |u - u*| / u* over the post-shock plateau
    double rms;          // rms of u - u*
    int count;
};

/// The Liu & Liu tube (400 particles, dt = 0.005, t = 0.2), with or without Monaghan's viscosity (alpha = beta = 1),
/// and the velocity of the particles between the contact and the shock, 2h clear of both (the smearing of each).
Plateau liuPlateau(bool viscosity) {
    auto setup = test::liuTube(0.005);
    if (!viscosity)
        for (auto& pass : setup.passes) {
            if (auto* m = std::get_if<Momentum>(&pass)) m->artificialViscosity.reset();
            if (auto* e = std::get_if<Energy>(&pass)) e->artificialViscosity.reset();
        }
    const double h = 0.015;
    Simulation<1> sim(std::move(setup));
    for (int k = 0; k < 40; ++k)
        sim.step();
    sim.synchronise();
    const double t = sim.time(), us = kLiu.uStar();
    const double lo = kLiu.contactSpeed() * t + 2 * h, hi = kLiu.rightHeadSpeed() * t - 2 * h;
    const auto& p = sim.particles();
    Plateau r{0, 0, 0};
    for (std::size_t i = 0; i + sim.setup().boundaryCount < p.size(); ++i) {
        const double x = p.data("position")[i], u = p.data("velocity")[i];
        if (x <= lo || x >= hi) continue;
        r.maxDeviation = std::max(r.maxDeviation, std::abs(u - us) / us);
        r.rms += (u - us) * (u - us);
        ++r.count;
    }
    r.rms = std::sqrt(r.rms / r.count);
    return r;
}

} // namespace

TEST(Stability, ShockWithoutArtificialViscosityRingsAndMonaghanViscosityCuresIt) {
    const Plateau bare = liuPlateau(false), cured = liuPlateau(true);
    std::printf("post-shock plateau (u* = %.5f): without viscosity max |u - u*|/u* = %.3f, rms %.4f (%d particles); "
                "with alpha = beta = 1: %.4f, rms %.4f\n",
                kLiu.uStar(), bare.maxDeviation, bare.rms, bare.count, cured.maxDeviation, cured.rms);
    ASSERT_GE(bare.count, 15); // the plateau (0.16 wide at t = 0.2) holds ~25 compressed particles
    // The scale of the ringing, derived: a shock must turn kinetic energy into heat irreversibly, the excess of the
    // post-shock internal energy over the isentropic compression to the same density,
    //   de_irr = e2 - e1 (rho2/rho1)^(gamma-1)     (0.062 for this shock).
    // The SPH equations without viscosity are reversible, so this energy stays in the particles as velocity noise:
    // all of it kinetic gives rms = sqrt(2 de_irr) = 0.35, an equipartition with the pressure fluctuations
    // sqrt(de_irr) = 0.25. Measured: rms 0.32, max deviation 0.94 of u*. The bound is half the equipartition value.
    const double gamma = 1.4, rho1 = 0.25, p1 = 0.1795, rho2 = kLiu.rhoStarRight(), p2 = kLiu.pStar();
    const double e1 = p1 / ((gamma - 1) * rho1), e2 = p2 / ((gamma - 1) * rho2);
    const double deIrr = e2 - e1 * std::pow(rho2 / rho1, gamma - 1);
    EXPECT_NEAR(deIrr, 0.062, 0.001);
    EXPECT_GT(bare.rms, 0.5 * std::sqrt(deIrr));
    EXPECT_GT(bare.maxDeviation, 0.5); // the velocity swings by more than half the jump itself (measured 0.94)
    // Cured: the viscosity dissipates de_irr within the shock; what remains in the plateau is the start-up error of
    // the discrete shock (measured max 0.033 of u*, rms 0.0069): bounds 3x the measured values.
    EXPECT_LT(cured.maxDeviation, 0.1);
    EXPECT_LT(cured.rms, 0.02);
}

// ---- 3. the pairing instability ----------------------------------------------------------------------------------

namespace {

struct Pairing {
    double minPair;        // smallest pair distance / dx
    double pairedFraction; // particles whose nearest neighbour is closer than dx / 2
};

/// A periodic 20 x 20 lattice (unit square) jittered by up to 0.05 dx per axis, isothermal (c = 1) with Monaghan's
/// viscosity (alpha = 1, beta = 2) to dissipate what the pressure sets in motion, relaxed for t = 2 (40 sound
/// crossings of dx) with h = 1.5 dx: 28 neighbours (pi (2h)^2 / dx^2).
Pairing relaxLattice(KernelType kernel) {
    constexpr int n = 20;
    constexpr double dx = 1.0 / n, hdx = 1.5, jitter = 0.05;
    SimulationSetup<2> s;
    s.particles = Particles<2>(std::size_t(n * n));
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < n * n; ++i) {
        p.data("position", 0)[i] = (i % n + 0.5 + jitter * u(rng)) * dx;
        p.data("position", 1)[i] = (i / n + 0.5 + jitter * u(rng)) * dx;
        p.data("mass")[i] = dx * dx;
        p.data("smoothing_length")[i] = hdx * dx;
        p.data("density")[i] = 1;
    }
    s.box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    s.kernel = kernel;
    const ArtificialViscosity av{1.0, 2.0, 0.1};
    s.passes = {SummationDensity{}, EquationOfState{EosType::Isothermal, 1.0, 1.0, 1.0},
                Momentum{PressureForm::Symmetric, av, 0.0, {0, 0, 0}}};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = 0.1 * dx; // CFL number 0.1 / 1.5 = 0.07 of h / c
    Simulation<2> sim(std::move(s));
    for (int k = 0; k < 400; ++k)
        sim.step();
    const auto x = sim.particles().positions();
    Pairing r{1e300, 0};
    for (int i = 0; i < n * n; ++i) {
        double nearest = 1e300;
        for (int j = 0; j < n * n; ++j) {
            if (j == i) continue;
            double r2 = 0;
            for (int d = 0; d < 2; ++d) {
                const double dd = sim.setup().box.minimumImage(x[d][i] - x[d][j], d);
                r2 += dd * dd;
            }
            nearest = std::min(nearest, std::sqrt(r2) / dx);
        }
        r.minPair = std::min(r.minPair, nearest);
        if (nearest < 0.5) r.pairedFraction += 1.0 / (n * n);
    }
    return r;
}

} // namespace

TEST(Stability, CubicSplinePairsParticlesAtHighNeighbourNumberWendlandDoesNot) {
    // Dehnen & Aly (2012): a kernel whose d-dimensional Fourier transform is negative somewhere lets a lattice mode
    // grow under positive pressure, and particles pair up; the 2-D/3-D Wendland functions (psi_{3,k}) have a
    // positive transform and are stable at every neighbour number. h/dx was measured (this set-up, t = 2): the cubic
    // spline keeps the lattice at h = 1.3 dx and pairs up at 1.5 to 1.8 dx (paired fractions 0.35, 0.31, 0.18, 0.04);
    // 1.5 dx is the clearest. Wendland C2's smallest pair distance stayed >= 0.95 dx at every h tried (1.3 to 3 dx).
    const Pairing cubic = relaxLattice(KernelType::CubicSpline);
    const Pairing wendland = relaxLattice(KernelType::WendlandC2);
    std::printf("h = 1.5 dx, t = 2: cubic spline min pair %.3f dx, paired %.3f; Wendland C2 min pair %.3f dx, paired "
                "%.3f\n",
                cubic.minPair, cubic.pairedFraction, wendland.minPair, wendland.pairedFraction);
    // Failure: pairs collapse (measured min 0.005 dx) and a third of the particles sit in pairs (measured 0.345);
    // the bounds are a quarter of the lattice spacing and half the measured fraction.
    EXPECT_LT(cubic.minPair, 0.25);
    EXPECT_GT(cubic.pairedFraction, 0.15);
    // Cured: nobody closer than the initial jitter allows (1 - 2 x 0.05 = 0.9 dx); the viscosity relaxes the jitter
    // (measured 0.995 dx).
    EXPECT_GE(wendland.minPair, 0.9);
    EXPECT_EQ(wendland.pairedFraction, 0.0);
}

// ---- 6. variable h without symmetrisation -------------------------------------------------------------------------

namespace {

/// A periodic 2-D gas, 16 x 16 jittered lattice (0.2 dx), random h in [h0, 2 h0] (h0 = 1.2 dx), internal energy in
/// [0.8, 1.2], velocities up to 0.1 per axis (c ~ 0.75); summation density, ideal gas, the momentum pass of the given
/// pressure form with Monaghan viscosity (which also reads h_ij).
SimulationSetup<2> variableHGas(HSymmetrisation hsym, PressureForm form) {
    constexpr int n = 16;
    constexpr double dx = 1.0 / n, h0 = 1.2 * dx;
    SimulationSetup<2> s;
    s.particles = Particles<2>(std::size_t(n * n));
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density", "internal_energy"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    for (int i = 0; i < n * n; ++i) {
        p.data("position", 0)[i] = (i % n + 0.5 + 0.2 * u(rng)) * dx;
        p.data("position", 1)[i] = (i / n + 0.5 + 0.2 * u(rng)) * dx;
        p.data("velocity", 0)[i] = 0.1 * u(rng);
        p.data("velocity", 1)[i] = 0.1 * u(rng);
        p.data("mass")[i] = dx * dx;
        p.data("smoothing_length")[i] = h0 * (1.5 + 0.5 * u(rng));
        p.data("density")[i] = 1;
        p.data("internal_energy")[i] = 1 + 0.2 * u(rng);
    }
    s.box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    s.hsym = hsym;
    const ArtificialViscosity av{1.0, 1.0, 0.1};
    s.passes = {SummationDensity{}, EquationOfState{EosType::IdealGas, 1.4}, Momentum{form, av, 0.0, {0, 0, 0}},
                Energy{form, av, 0.0, std::nullopt}};
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = 0.01; // CFL number 0.01 x 0.85 / 0.075 = 0.11 at the smallest h
    return s;
}

/// |sum_i m_i a_i| / sum_i m_i |a_i| of the rates at t = 0.
double netForce(const Simulation<2>& sim) {
    const auto& p = sim.particles();
    double net[2] = {0, 0}, gross = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double m = p.data("mass")[i], ax = p.data("acceleration", 0)[i], ay = p.data("acceleration", 1)[i];
        net[0] += m * ax, net[1] += m * ay;
        gross += m * std::hypot(ax, ay);
    }
    return std::hypot(net[0], net[1]) / gross;
}

/// |P(t) - P(0)| / sum_i m_i c_i after 20 steps (t = 0.2).
double momentumDrift(HSymmetrisation hsym) {
    Simulation<2> sim(variableHGas(hsym, PressureForm::Symmetric));
    const auto p0 = sim.totals().momentum;
    for (int k = 0; k < 20; ++k)
        sim.step();
    const auto p1 = sim.totals().momentum;
    const auto& p = sim.particles();
    double scale = 0;
    for (std::size_t i = 0; i < p.size(); ++i)
        scale += p.data("mass")[i] * p.data("sound_speed")[i];
    return std::hypot(p1[0] - p0[0], p1[1] - p0[1]) / scale;
}

} // namespace

TEST(Stability, VariableHWithoutSymmetrisationBreaksMomentumConservation) {
    // Round-off bound: each pair term of the symmetrised forms is exactly antisymmetric in exact arithmetic and its
    // two evaluations (row i, row j) agree to a few ulps (the same h_ij, r, W'; the mass products rounded in another
    // order); each row sums ~40 terms (up to 72 neighbours at h = 2 h0) whose magnitudes exceed the net |a_i| by the
    // cancellation within the row (~10 here). Expected ~ sqrt(40) x 10 x eps ~ 1e-14; measured 3e-16 to 2e-15. The
    // bound 1e-12 is far above that and far below the gather form's error.
    constexpr std::array<HSymmetrisation, 5> symmetrised{HSymmetrisation::ArithmeticMean, HSymmetrisation::HarmonicMean,
                                                         HSymmetrisation::Min, HSymmetrisation::Max,
                                                         HSymmetrisation::AveragedKernel};
    constexpr std::array<const char*, 5> names{"arithmetic_mean", "harmonic_mean", "min", "max", "averaged_kernel"};
    for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
        const double none = netForce(Simulation<2>(variableHGas(HSymmetrisation::None, form)));
        std::printf("form %s: |sum m a| / sum m |a|: none %.3e",
                    form == PressureForm::Symmetric ? "symmetric" : "average", none);
        // Failure: W(r, h_i) != W(r, h_j), so the pair forces differ by a fraction of order (h_j - h_i)/h ~ 0.3
        // of each; the imbalance does not cancel in the sum (measured 0.03 to 0.05). Bound: 1e-3, 10^9 x the
        // round-off of the symmetrised forms.
        EXPECT_GT(none, 1e-3) << "form " << int(form);
        for (std::size_t k = 0; k < symmetrised.size(); ++k) {
            const double net = netForce(Simulation<2>(variableHGas(symmetrised[k], form)));
            std::printf(", %s %.1e", names[k], net);
            EXPECT_LT(net, 1e-12) << names[k] << ", form " << int(form);
        }
        std::printf("\n");
    }
    // Over a run the gather form's momentum drifts; a symmetrised one keeps it to round-off (the same budget,
    // accumulated over 20 steps and relative to sum m c instead of sum m |a| t: 20 x 1e-14).
    const double driftNone = momentumDrift(HSymmetrisation::None);
    const double driftMean = momentumDrift(HSymmetrisation::ArithmeticMean);
    std::printf("momentum drift after 20 steps / sum m c: none %.3e, arithmetic_mean %.1e\n", driftNone, driftMean);
    EXPECT_GT(driftNone, 1e-3);
    EXPECT_LT(driftMean, 1e-12);
}

// ---- 7. the zero-energy (checkerboard) mode ----------------------------------------------------------------------

namespace {

// A periodic 16 x 16 lattice (dx = 1/16, h = 1.3 dx, cubic spline, unit masses per cell) with the checkerboard
// velocity v_x = U (-1)^(a+b), v_y = 0. The Tait reference density is the lattice's summation density, so the
// pressure is zero to round-off and stays so to second order in the (tiny) displacements: only viscosity acts.
constexpr int kCells = 16;
// mu and c0 put both decay rates near 0.9 (lambda = 858 mu and 8.7 alpha c0), so lambda dt = 0.017.
constexpr double kDx = 1.0 / kCells, kH = 1.3 * kDx, kU = 1e-6 * kDx, kMu = 1e-3, kC0 = 0.1;
constexpr double kCheckerDt = 0.02, kCheckerEnd = 1.0;

/// sum over the lattice offsets (a, b) != 0 within the support of f(a, b, r).
template <class F>
double latticeSum(F&& f) {
    const int reach = static_cast<int>(std::ceil(2 * kH / kDx));
    double s = 0;
    for (int a = -reach; a <= reach; ++a)
        for (int b = -reach; b <= reach; ++b) {
            const double r = std::hypot(a * kDx, b * kDx);
            if ((a != 0 || b != 0) && r < 2 * kH) s += f(a, b, r);
        }
    return s;
}

using Kernel = CubicSpline<2>;
const double kMass = kDx * kDx;
const double kRho = kMass * (Kernel::W(0.0, kH) + latticeSum([](int, int, double r) { return Kernel::W(r, kH); }));

enum class Damping { StrainRate, Morris, Monaghan };

struct Checkerboard {
    double kineticRatio; // K(t_end) / K(0)
    double maxStrain;    // max |eps| at t = 0, / (U / dx)
};

Checkerboard runCheckerboard(Damping damping) {
    SimulationSetup<2> s;
    s.particles = Particles<2>(std::size_t(kCells * kCells));
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    for (int i = 0; i < kCells * kCells; ++i) {
        const int a = i % kCells, b = i / kCells;
        p.data("position", 0)[i] = (a + 0.5) * kDx;
        p.data("position", 1)[i] = (b + 0.5) * kDx;
        p.data("velocity", 0)[i] = (a + b) % 2 ? -kU : kU;
        p.data("mass")[i] = kMass;
        p.data("smoothing_length")[i] = kH;
        p.data("density")[i] = kRho;
    }
    s.box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    s.kernel = KernelType::CubicSpline;
    s.passes = {SummationDensity{}, EquationOfState{EosType::Tait, 7.0, kRho, kC0}};
    if (damping == Damping::StrainRate) {
        s.passes.push_back(StrainRate{});
        s.passes.push_back(Momentum{PressureForm::Symmetric, std::nullopt, kMu, {0, 0, 0}, ViscousForm::StrainRate});
    } else if (damping == Damping::Morris) {
        s.passes.push_back(Momentum{PressureForm::Symmetric, std::nullopt, kMu, {0, 0, 0}, ViscousForm::Morris});
    } else {
        // beta = 0: the quadratic term, beta phi^2 against alpha c phi, is 1.6e-4 of it at this amplitude and c0
        s.passes.push_back(Momentum{PressureForm::Symmetric, ArtificialViscosity{1.0, 0.0, 0.1}, 0.0, {0, 0, 0}});
    }
    s.integrator = IntegratorType::VelocityVerlet;
    s.timestep.dt = kCheckerDt;
    s.reorderEvery = 0;
    Simulation<2> sim(std::move(s));
    Checkerboard r{0, 0};
    if (damping == Damping::StrainRate)
        for (int k = 0; k < 4; ++k)
            for (double e : sim.particles().component("strain_rate", k))
                r.maxStrain = std::max(r.maxStrain, std::abs(e) / (kU / kDx));
    const double k0 = sim.totals().kinetic;
    const int steps = static_cast<int>(std::lround(kCheckerEnd / kCheckerDt));
    for (int k = 0; k < steps; ++k)
        sim.step();
    r.kineticRatio = sim.totals().kinetic / k0;
    return r;
}

/// Velocity Verlet as the engine runs it (integrators/integrator.cpp), applied to dv/dt = -lambda v: kick with the
/// carried rate r, predict v* = v + dt r, evaluate r' = -lambda v*, kick again; r' is carried into the next step.
/// Returns K(t)/K(0) = (v_N / v_0)^2: the exact discrete answer, whose distance from exp(-2 lambda t) is the
/// integrator's error.
double verletKineticRatio(double lambda, double dt, int steps) {
    double v = 1, r = -lambda;
    for (int k = 0; k < steps; ++k) {
        const double half = v + 0.5 * dt * r;
        r = -lambda * (v + dt * r);
        v = half + 0.5 * dt * r;
    }
    return v * v;
}

void expectDecayRate(const char* name, double measured, double lambda, double modelError) {
    const int steps = static_cast<int>(std::lround(kCheckerEnd / kCheckerDt));
    const double exact = std::exp(-2 * lambda * kCheckerEnd);
    const double discrete = verletKineticRatio(lambda, kCheckerDt, steps);
    std::printf("%s: lambda = %.5f (lattice sum), K(1)/K(0) = %.8f; exp(-2 lambda t) = %.8f, velocity Verlet on "
                "dv/dt = -lambda v: %.8f (ratio - 1 = %.1e)\n",
                name, lambda, measured, exact, discrete, measured / discrete - 1);
    // Against the continuous decay, within the integrator's own error on this mode (the second-order global error,
    // ~ (lambda t) (lambda dt)^2 / 3 relative: 1e-4 at lambda dt = 0.02), with a factor 2 margin ...
    EXPECT_NEAR(measured, exact, 2 * std::abs(discrete - exact) + 1e-9) << name;
    // ... and against the scheme's discrete solution, to what the linear model neglects (modelError, below).
    EXPECT_NEAR(measured / discrete, 1.0, modelError) << name;
}

} // namespace

TEST(Stability, CheckerboardModeIsInvisibleToTheStrainRateAndDampedByMorrisAndMonaghanViscosity) {
    // Failure: the SPH gradient of the checkerboard vanishes on the lattice: sum_j (m/rho)(v_j - v_i) grad W_ij pairs
    // offset k with -k, where (v_j - v_i) is the same and grad W opposite. So eps = 0 (round-off: the budget of
    // passes_test.cpp, 1e-12 relative), no viscous force arises, and the mode's kinetic energy persists.
    const Checkerboard strain = runCheckerboard(Damping::StrainRate);
    std::printf("strain-rate viscosity: max |eps| = %.1e U/dx, K(1)/K(0) = %.10f\n", strain.maxStrain,
                strain.kineticRatio);
    EXPECT_LT(strain.maxStrain, 1e-12);
    // K is unchanged up to the second-order effects of the displacements (U t = 1e-4 dx: 1e-8).
    EXPECT_NEAR(strain.kineticRatio, 1.0, 1e-6);

    // Cure 1, Morris et al. (1997): a_i = sum_j m K_ij (v_i - v_j) with K_ij = 2 mu x.grad W / (rho^2 (r^2 + 0.01
    // h^2)) < 0. Only the odd neighbours (a + b odd) differ, by v_i - v_j = 2 v_i, so the mode is an eigenmode:
    //   dv_i/dt = -lambda v_i,   lambda = (4 mu m / rho^2) sum_{a+b odd} r |W'(r)| / (r^2 + 0.01 h^2),
    // and K decays as exp(-2 lambda t).
    const double lambdaMorris =
        4 * kMu * kMass / (kRho * kRho) * latticeSum([](int a, int b, double r) {
            return (a + b) % 2 ? r * std::abs(Kernel::dWdr(r, kH)) / (r * r + 0.01 * kH * kH) : 0.0;
        });
    // Model error: the displacements (at most U t = 1e-6 dx) change the sum over all odd neighbours at second
    // order only (the offsets k and -k shift oppositely): ~1e-12; the pressure is round-off. Measured 1.5e-13;
    // bound 1e-8.
    expectDecayRate("morris", runCheckerboard(Damping::Morris).kineticRatio, lambdaMorris, 1e-8);

    // Cure 2, Monaghan's viscosity (alpha = 1, beta = 0: the beta term is quadratic in U):
    //   Pi_ij = -alpha c h v_ij.x_ij / (rho (r^2 + eta^2 h^2))
    // acts on approaching odd pairs only (v_ij.x_ij < 0: for v_i = +U the neighbours with a > 0), which keep
    // approaching while the mode decays, so it is an eigenmode too, with
    //   lambda = (2 alpha c h m / rho) sum_{a+b odd, a > 0} (a dx)^2 |W'(r)| / (r (r^2 + eta^2 h^2)),   c = c0.
    const double lambdaMonaghan =
        2 * 1.0 * kC0 * kH * kMass / kRho * latticeSum([](int a, int b, double r) {
            return (a + b) % 2 && a > 0
                       ? (a * kDx) * (a * kDx) * std::abs(Kernel::dWdr(r, kH)) / (r * (r * r + 0.01 * kH * kH))
                       : 0.0;
        });
    // Model error: only the a > 0 half of the odd neighbours acts, and it closes in by the displacement, a
    // first-order change of lambda in U t / dx = 1e-6. Measured: ratio - 1 = -2.0e-4 at U = 1e-4 dx and -2.0e-6
    // at 1e-6 dx (linear, as expected); bound 10 U t / dx = 1e-5.
    expectDecayRate("monaghan", runCheckerboard(Damping::Monaghan).kineticRatio, lambdaMonaghan,
                    10 * kU * kCheckerEnd / kDx);
}
