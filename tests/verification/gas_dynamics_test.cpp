// Modern gas dynamics (grad-h SPH, the Morris & Monaghan and Cullen & Dehnen switches, artificial conductivity,
// the pressure-energy form, Godunov SPH) on Sod's tube
// and Toro's tests 2-5 against the exact Riemann solution (physics/exact_riemann). The set-ups are in
// tests/support/gas_tube.hpp: equal-mass particles, cubic spline, h from rho h = eta m with eta = 1.0 (on a lattice
// the cubic spline's density is then exact; eta = 1.2 leaves a bias of 1.8e-3 in rho, the whole error budget),
// velocity Verlet with CFL 0.3.
//
// Run times (release, on the shared 2-core machine at load 7-8): SodMeetsTheIssueTargets about 5.6 s, the Sedov blast
// about 10 s, the Toro tests and the Toro scenes about 3-4 s each, ResultsDoNotDependOnTheThreadCount about 2.8 s, the
// others under 2 s each.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "scenes/scene.hpp"
#include "tests/support/gas_tube.hpp"
#include "tests/support/profile.hpp"
#include "tests/support/scene_files.hpp"
#include "tests/support/sedov.hpp"

using namespace sph;

namespace {

const ExactRiemann kSod({1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, 1.4);

// The tubes run on one thread: below 4096 particles the gas passes' loops are serial anyway, and the thousands of
// steps, each with a few parallel regions of the other passes and the search, took 10x longer on two threads of the
// oversubscribed machine (62 s against 4.7 s). The results do not depend on the thread count
// (ResultsDoNotDependOnTheThreadCount).
struct OneThread {
    int saved = omp_get_max_threads();
    OneThread() { omp_set_num_threads(1); }
    ~OneThread() { omp_set_num_threads(saved); }
    OneThread(const OneThread&) = delete;
    OneThread& operator=(const OneThread&) = delete;
};

test::GasScheme bestScheme() {
    test::GasScheme s;
    s.eta = 1.0;
    s.viscositySwitch = true;
    return s;
}

test::GasErrors sod(int nRight, const test::GasScheme& scheme, double* energyDrift = nullptr) {
    Simulation<1> sim(test::sodGas(nRight, scheme));
    const double e0 = sim.totals().energy();
    test::runTo(sim, 0.2);
    if (energyDrift) *energyDrift = std::abs(sim.totals().energy() - e0) / e0;
    return test::gasErrors(sim, kSod, -0.4, 0.4);
}

void report(const char* what, std::size_t n, const test::GasErrors& e) {
    std::printf("[ measured ] %s, %zu particles: mean |rho - exact| %.3e, |u - exact| %.3e, |p - exact| %.3e\n", what,
                n, e.rho, e.u, e.p);
}

} // namespace

// The issue's targets: mean |rho - rho_exact| over -0.4 < x < 0.4 at t = 0.2 at most 2.0e-3 (720 particles),
// 1.0e-3 (1440) and 5.5e-4 (2880), for the best scheme: grad-h with the Morris & Monaghan switch.
// Measured: rho 1.676e-3, 8.442e-4, 4.248e-4; u 3.026e-3, 1.596e-3, 8.349e-4; p 1.984e-3, 9.976e-4, 5.000e-4.
// The u and p bounds are those measurements + 10 % (a regression bound: the scheme is deterministic and the
// same for any thread count, so only a compiler's rounding can move them). The error of a solution with
// discontinuities converges at first order in the L1 norm: 4x the particles must divide it by about 4 (measured
// 3.95); >= 3.5 is asserted.
TEST(GasDynamics, SodMeetsTheIssueTargets) {
    const OneThread serial;
    const int counts[] = {80, 160, 320};
    const double rhoTarget[] = {2.0e-3, 1.0e-3, 5.5e-4};
    const double uBound[] = {3.33e-3, 1.76e-3, 9.2e-4};
    const double pBound[] = {2.19e-3, 1.10e-3, 5.5e-4};
    double rho[3];
    for (int k = 0; k < 3; ++k) {
        const auto e = sod(counts[k], bestScheme());
        report("grad-h + switch", static_cast<std::size_t>(9 * counts[k]), e);
        rho[k] = e.rho;
        EXPECT_LE(e.rho, rhoTarget[k]) << 9 * counts[k] << " particles";
        EXPECT_LE(e.u, uBound[k]) << 9 * counts[k] << " particles";
        EXPECT_LE(e.p, pBound[k]) << 9 * counts[k] << " particles";
    }
    EXPECT_GE(rho[0] / rho[2], 3.5);
}

// What each piece adds, at 720 particles (measured, rho / u / p):
//   grad-h, constant alpha = 1            1.726e-3 / 3.254e-3 / 2.066e-3
//   + viscosity switch                    1.676e-3 / 3.026e-3 / 1.984e-3
//   + conductivity alpha_u = 1            1.889e-3 / 2.884e-3 / 1.725e-3
//   pressure-energy form + switch         1.755e-3 / 3.009e-3 / 2.007e-3
// The conductivity smooths the pressure blip at the contact (p error -13 %) but widens the contact in density
// (+13 %); the switch lowers every error by 3-7 %. Asserted: the switch lowers the density error, the
// conductivity lowers the pressure error by more than 5 %, and every variant stays within the 720 target.
TEST(GasDynamics, SodSwitchAndConductivityEffects) {
    const OneThread serial;
    test::GasScheme constant = bestScheme();
    constant.viscositySwitch = false;
    test::GasScheme conduct = bestScheme();
    conduct.conductivity = 1.0;
    test::GasScheme pe = bestScheme();
    pe.pressureEnergy = true;
    const auto eConstant = sod(80, constant), eSwitch = sod(80, bestScheme()), eConduct = sod(80, conduct),
               ePe = sod(80, pe);
    report("grad-h, alpha = 1", 720, eConstant);
    report("grad-h + switch", 720, eSwitch);
    report("grad-h + switch + conductivity", 720, eConduct);
    report("pressure-energy + switch", 720, ePe);
    EXPECT_LT(eSwitch.rho, eConstant.rho);
    EXPECT_LT(eConduct.p, 0.95 * eSwitch.p);
    for (const auto* e : {&eConstant, &eSwitch, &eConduct, &ePe})
        EXPECT_LE(e->rho, 2.0e-3);
}

// The Cullen & Dehnen (2010) form of the switch on the same tube (alpha_loc from -d(div v)/dt, decay l = 0.1).
// Measured rho / u / p: 1.710e-3 / 4.186e-3 / 2.049e-3 (720), 8.660e-4 / 2.161e-3 / 1.031e-3 (1440), 4.368e-4 /
// 1.077e-3 / 5.167e-4 (2880): the density meets the issue's targets, within 2-3 % of Morris & Monaghan's, but the
// velocity error is 29-38 % larger: its alpha stays lower behind the shock (0.32 against 0.48 at t = 0.2, where
// M&M's source -div v still acts), and the post-shock velocity rings more. Asserted: the targets, and u and p within
// the measurements + 10 % (a regression bound, as above).
TEST(GasDynamics, SodCullenDehnenSwitch) {
    const OneThread serial;
    test::GasScheme cd = bestScheme();
    cd.switchForm = SwitchForm::CullenDehnen;
    const int counts[] = {80, 160};
    const double rhoTarget[] = {2.0e-3, 1.0e-3}, uBound[] = {4.6e-3, 2.38e-3}, pBound[] = {2.25e-3, 1.13e-3};
    for (int k = 0; k < 2; ++k) {
        const auto e = sod(counts[k], cd);
        report("grad-h + Cullen & Dehnen switch", static_cast<std::size_t>(9 * counts[k]), e);
        EXPECT_LE(e.rho, rhoTarget[k]) << 9 * counts[k] << " particles";
        EXPECT_LE(e.u, uBound[k]) << 9 * counts[k] << " particles";
        EXPECT_LE(e.p, pBound[k]) << 9 * counts[k] << " particles";
    }
}

// Godunov SPH (godunov_force: the pair pressure is the Riemann solver's P*, no artificial viscosity) on the same
// tube. Measured rho / u / p, second order (limited mid-point states): 2.016e-3 / 3.066e-3 / 2.214e-3 (720),
// 1.036e-3 / 1.557e-3 / 1.098e-3 (1440), 5.333e-4 / 8.185e-4 / 5.444e-4 (2880); first order 3.804e-3 /
// 6.133e-3 / 3.875e-3 (720). Second order halves every error of the first (the particles' own states make P*
// dissipate wherever neighbours differ, smearing the contact and the rarefaction); against grad-h with the
// switch its density error is 20-26 % larger, its velocity error about the same (1 % above at 720, 2-2.5 % below
// at 1440 and 2880). Asserted: second order below 0.6 of first order's rho and u errors, and the 720 errors
// within the measurements + 10 % (a regression bound); total energy conserved as by gas_force (P* and v* are the
// same for both particles of a pair; measured drift 6.9e-7, bound 1e-5, as GradhConservesTotalEnergy).
TEST(GasDynamics, SodGodunovSph) {
    const OneThread serial;
    test::GasScheme second = bestScheme(), first = bestScheme();
    second.godunov = 2;
    first.godunov = 1;
    double drift = 1;
    const auto e2 = sod(80, second, &drift), e1 = sod(80, first);
    report("Godunov SPH, second order", 720, e2);
    report("Godunov SPH, first order", 720, e1);
    std::printf("[ measured ] Godunov SPH, second order: relative energy drift %.2e\n", drift);
    EXPECT_LT(e2.rho, 0.6 * e1.rho);
    EXPECT_LT(e2.u, 0.6 * e1.u);
    EXPECT_LE(e2.rho, 2.22e-3);
    EXPECT_LE(e2.u, 3.37e-3);
    EXPECT_LE(e2.p, 2.44e-3);
    EXPECT_LT(drift, 1e-5);
    // scenes/gas/sod_godunov.toml is this tube: the same errors from the file.
    Simulation<1> scene(buildSetup<1>(loadScene(sceneFile("sod_godunov.toml"))));
    test::runTo(scene, 0.2);
    const auto es = test::gasErrors(scene, kSod, -0.4, 0.4);
    EXPECT_NEAR(es.rho, e2.rho, 1e-3 * e2.rho);
    EXPECT_NEAR(es.u, e2.u, 1e-3 * e2.u);
}

// Against the textbook scheme on the same tube (summation density, h = 2 dx following the density as
// h0 (rho0/rho), Monaghan viscosity alpha = 1, beta = 2 with eta = 0.1, leap-frog at the same CFL 0.3; h = 2 dx
// keeps its lattice density exact too): measured rho / u / p 2.071e-3 / 5.808e-3 / 2.394e-3 at 720 particles
// (1.053e-3 / 2.917e-3 / 1.222e-3 at 1440, 5.275e-4 / 1.462e-3 / 6.062e-4 at 2880; with h = 1.2 dx it stalls at
// 3.1e-3 in rho). The modern scheme's density error is 0.81 of it, its velocity error 0.52, its pressure error
// 0.83: asserted < 0.9, < 0.6 and < 0.9.
TEST(GasDynamics, SodBeatsTheTextbookScheme) {
    const OneThread serial;
    test::GasScheme wide = bestScheme();
    wide.eta = 2.0; // h = 2 dx initially, walls sized for it
    SimulationSetup<1> setup = test::sodGas(80, wide);
    const ArtificialViscosity av{1.0, 2.0, 0.1};
    setup.passes = {SummationDensity{}, SmoothingLengthUpdate{}, EquationOfState{EosType::IdealGas, 1.4},
                    Momentum{PressureForm::Symmetric, av, 0.0, {0, 0, 0}},
                    Energy{PressureForm::Symmetric, av, 0.0, std::nullopt}};
    setup.integrator = IntegratorType::LeapFrog;
    Simulation<1> textbook(std::move(setup));
    test::runTo(textbook, 0.2);
    const auto old = test::gasErrors(textbook, kSod, -0.4, 0.4);
    const auto modern = sod(80, bestScheme());
    report("textbook, h = 2 dx", 720, old);
    EXPECT_LT(modern.rho, 0.9 * old.rho);
    EXPECT_LT(modern.u, 0.6 * old.u);
    EXPECT_LT(modern.p, 0.9 * old.p);
}

// Grad-h SPH conserves energy to the integrator's error (Springel & Hernquist 2002): the pair terms of gas_force
// are antisymmetric and its heating is the work of its forces. Measured relative drift of E = K + U over the Sod
// run: 1.1e-7 (720 particles), 2.9e-6 (2880); bound 1e-5. (The walls stay at rest: no work is done on them.)
TEST(GasDynamics, GradhConservesTotalEnergy) {
    const OneThread serial;
    double drift = 1;
    sod(80, bestScheme(), &drift);
    EXPECT_LT(drift, 1e-5);
}

namespace {

struct Toro {
    const char* name;
    GasState left, right;
    double end, xl, xr;
    bool walls;
    double rhoBound, uBound, pBound; // measured mean errors + 25 %
};

// Toro (2009), table 4.1, tests 2-5, diaphragm at x = 0; dx = 1/400 on every side (equal masses, the densities
// being (nearly) equal). Tubes at rest are closed by walls; flowing ones have free ends far enough out that the
// edge disturbances (moving at u +- c) do not reach -0.4 < x < 0.4 by the end time (test 5: 1.5 and 0.8 out).
// Measured (rho / u / p mean errors): 123 problem 3.24e-3 / 3.68e-3 / 1.44e-3; left blast 4.25e-2 / 0.124 / 6.10;
// right blast 3.81e-2 / 2.73e-2 / 0.656; colliding shocks 5.80e-2 / 2.49e-2 / 5.06.
const Toro kToro[] = {
    {"123 problem", {1, -2, 0.4}, {1, 2, 0.4}, 0.15, -0.5, 0.5, false, 4.05e-3, 4.6e-3, 1.8e-3},
    {"left blast wave", {1, 0, 1000}, {1, 0, 0.01}, 0.012, -0.5, 0.5, true, 5.3e-2, 0.155, 7.63},
    {"right blast wave", {1, 0, 0.01}, {1, 0, 100}, 0.035, -0.5, 0.5, true, 4.8e-2, 3.42e-2, 0.82},
    {"colliding shocks",
     {5.99924, 19.5975, 460.894},
     {5.99242, -6.19633, 46.0950},
     0.035,
     -1.5,
     0.8,
     false,
     7.25e-2,
     3.11e-2,
     6.33},
};

Simulation<1> toro(const Toro& t) {
    const double dx = 1.0 / 400;
    const int nl = static_cast<int>(std::lround(-t.xl / dx)), nr = static_cast<int>(std::lround(t.xr / dx));
    // Equal masses: the spacing follows the density, dx_side = m / rho_side with m = rho_L dx.
    const int nr8 = static_cast<int>(std::lround(nr * t.right.rho / t.left.rho));
    Simulation<1> sim(test::gasTube(t.left, t.right, t.xl, t.xr, nl, nr8, bestScheme(), t.walls));
    test::runTo(sim, t.end);
    return sim;
}

} // namespace

// Every test runs without a negative (or zero) density or pressure anywhere, and matches the exact solution to the
// measured mean errors (+ 25 %, a regression bound).
TEST(GasDynamics, ToroTestsStayPositiveAndMatchTheExactSolution) {
    const OneThread serial;
    for (const Toro& t : kToro) {
        Simulation<1> sim = toro(t);
        const auto e = test::gasErrors(sim, ExactRiemann(t.left, t.right, 1.4), -0.4, 0.4);
        report(t.name, sim.particles().size(), e);
        EXPECT_GT(e.minRho, 0) << t.name;
        EXPECT_GT(e.minP, 0) << t.name;
        EXPECT_LE(e.rho, t.rhoBound) << t.name;
        EXPECT_LE(e.u, t.uBound) << t.name;
        EXPECT_LE(e.p, t.pBound) << t.name;
    }
}

// The four scenes scenes/toro_*.toml (docs/toro_tests.png, tools/plot_toro.py) are these set-ups: run from the
// files, they stay positive and meet the same bounds (tests 2-4 are the same particles; test 5's right lattice has
// the spacing m / rho_R, 319 particles where the test's tube has 320 at the left side's spacing).
TEST(GasDynamics, ToroScenesRunPositive) {
    const OneThread serial;
    const char* files[] = {"toro_123.toml", "toro_blast_left.toml", "toro_blast_right.toml", "toro_colliding.toml"};
    for (int k = 0; k < 4; ++k) {
        const Toro& t = kToro[k];
        Simulation<1> sim(buildSetup<1>(loadScene(sceneFile(files[k]))));
        test::runTo(sim, t.end);
        const auto e = test::gasErrors(sim, ExactRiemann(t.left, t.right, 1.4), -0.4, 0.4);
        report(files[k], sim.particles().size(), e);
        EXPECT_GT(e.minRho, 0) << files[k];
        EXPECT_GT(e.minP, 0) << files[k];
        EXPECT_LE(e.rho, t.rhoBound) << files[k];
        EXPECT_LE(e.u, t.uBound) << files[k];
        EXPECT_LE(e.p, t.pBound) << files[k];
    }
}

// The strong blast (Toro's test 3, pressure ratio 1e5): the shock, where the density first rises through the mean
// of the pre-shock 1 and the post-shock 5.99 from the right, lies within 2h of the exact position 23.52 t = 0.282
// (h = 1/400, the pre-shock smoothing length). Measured offset: under 1e-3.
TEST(GasDynamics, StrongBlastShockWithinTwoSmoothingLengths) {
    const OneThread serial;
    const Toro& t = kToro[1];
    Simulation<1> sim = toro(t);
    const ExactRiemann exact(t.left, t.right, 1.4);
    const auto rho = test::profile(sim, "density");
    const double shock = test::crossingFromRight(rho, 0.5 * (exact.rhoStarRight() + t.right.rho), 0.0, 0.45);
    std::printf("[ measured ] left blast wave: shock at %.5f, exact %.5f\n", shock, exact.rightHeadSpeed() * t.end);
    EXPECT_NEAR(shock, exact.rightHeadSpeed() * t.end, 2 * (1.0 / 400));
}

// A uniform gas at rest stays at rest in Godunov SPH: between equal states the Riemann problem gives P* = P and
// u* = 0, the limited slopes vanish, and the lattice's pair forces cancel. 400 particles on [-0.5, 0.5], (1, 0, 1)
// on both sides, walls, 200 steps: measured max |v| 4.1e-14. Bound 1e-12 c, the round-off scale: about 10 pair terms
// of size P / (rho h) = 400 with relative round-off 1e-16 leave ~1e-12 in a, and 200 steps of dt = 6.4e-4 ~1e-13 in v.
TEST(GasDynamics, GodunovSphKeepsAGasAtRest) {
    const OneThread serial;
    test::GasScheme scheme = bestScheme();
    scheme.godunov = 2;
    const GasState rest{1.0, 0.0, 1.0};
    Simulation<1> sim(test::gasTube(rest, rest, -0.5, 0.5, 200, 200, scheme, true));
    for (int k = 0; k < 200; ++k)
        sim.step();
    double vmax = 0;
    const auto v = sim.particles().scalar("velocity");
    for (double vi : v)
        vmax = std::max(vmax, std::abs(vi));
    std::printf("[ measured ] Godunov SPH, gas at rest: max |v| after 200 steps %.2e\n", vmax);
    EXPECT_LT(vmax, 1e-12 * std::sqrt(1.4));
}

// Toro's left blast wave (test 3) with a scheme: positive throughout, the shock within 2h of the exact position.
void expectStrongBlastShock(const test::GasScheme& scheme, const char* label) {
    const Toro& t = kToro[1];
    const double dx = 1.0 / 400;
    Simulation<1> sim(test::gasTube(t.left, t.right, t.xl, t.xr, 200, 200, scheme, t.walls));
    test::runTo(sim, t.end);
    const ExactRiemann exact(t.left, t.right, 1.4);
    const auto e = test::gasErrors(sim, exact, -0.4, 0.4);
    report((std::string(label) + ", left blast wave").c_str(), sim.particles().size(), e);
    EXPECT_GT(e.minRho, 0);
    EXPECT_GT(e.minP, 0);
    const auto rho = test::profile(sim, "density");
    const double shock = test::crossingFromRight(rho, 0.5 * (exact.rhoStarRight() + t.right.rho), 0.0, 0.45);
    std::printf("[ measured ] %s, left blast wave: shock at %.5f, exact %.5f\n", label, shock,
                exact.rightHeadSpeed() * t.end);
    EXPECT_NEAR(shock, exact.rightHeadSpeed() * t.end, 2 * dx);
}

// Godunov SPH on the strong blast (Toro's test 3, pressure ratio 1e5) with no viscosity at all: positive density
// and pressure everywhere, the shock within 2h of the exact position (as StrongBlastShockWithinTwoSmoothingLengths).
// Measured: shock at 0.28265 (exact 0.28221); rho / u / p errors 5.67e-2 / 0.144 / 4.84 (grad-h + switch: 4.25e-2 /
// 0.124 / 6.10: Godunov SPH has the lower pressure error and the higher density and velocity errors).
TEST(GasDynamics, GodunovSphStrongBlast) {
    const OneThread serial;
    test::GasScheme scheme = bestScheme();
    scheme.godunov = 2;
    expectStrongBlastShock(scheme, "Godunov SPH");
}

// The Cullen & Dehnen switch on the strong blast: its alpha rises with -d(div v)/dt ahead of the shock, and the
// run stays positive with the shock within 2h of the exact position. Measured: shock at 0.28287 (exact 0.28221); rho /
// u / p errors 5.20e-2 / 0.161 / 7.00 (Morris & Monaghan: 4.25e-2 / 0.124 / 6.10).
TEST(GasDynamics, CullenDehnenStrongBlast) {
    const OneThread serial;
    test::GasScheme scheme = bestScheme();
    scheme.switchForm = SwitchForm::CullenDehnen;
    expectStrongBlastShock(scheme, "Cullen & Dehnen switch");
}

// scenes/gas/sod_gradh.toml is the test's 720-particle tube: run from the scene file it gives the same errors (to the
// last digit printed, 1.676e-3 / 3.026e-3 / 1.984e-3; the scene's walls are the same six layers), and a bad
// gas_force key is named in the error.
TEST(GasDynamics, SodGradhSceneIsTheTestSetup) {
    const OneThread serial;
    const auto scene = sceneFile("sod_gradh.toml");
    Simulation<1> sim(buildSetup<1>(loadScene(scene)));
    EXPECT_EQ(sim.particles().size(), 732u);
    test::runTo(sim, 0.2);
    const auto e = test::gasErrors(sim, kSod, -0.4, 0.4);
    const auto expected = sod(80, bestScheme());
    EXPECT_NEAR(e.rho, expected.rho, 1e-3 * expected.rho);
    EXPECT_NEAR(e.u, expected.u, 1e-3 * expected.u);
    try {
        const std::vector<std::string> bad{"passes.3.formulation=pressure"};
        (void)loadScene(scene, bad);
        FAIL() << "expected an error";
    } catch (const InvalidArgument& err) {
        EXPECT_NE(std::string(err.what()).find("formulation"), std::string::npos) << err.what();
    }
}

// A gas_force pass without the passes it needs is an error that names the missing pass.
TEST(GasDynamics, MissingPassesAreNamed) {
    SimulationSetup<1> setup = test::sodGas(10, bestScheme());
    setup.passes.erase(setup.passes.begin()); // no gradh_density
    setup.passes.insert(setup.passes.begin(), SummationDensity{});
    try {
        Simulation<1> sim(std::move(setup));
        FAIL() << "expected an error";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("add a gradh_density pass before it"), std::string::npos) << e.what();
    }
    SimulationSetup<1> noSwitch = test::sodGas(10, bestScheme());
    noSwitch.passes.erase(noSwitch.passes.begin() + 2); // the viscosity_switch
    try {
        Simulation<1> sim(std::move(noSwitch));
        FAIL() << "expected an error";
    } catch (const InvalidArgument& e) {
        EXPECT_NE(std::string(e.what()).find("add a viscosity_switch pass before it"), std::string::npos) << e.what();
    }
}

// The gas passes are parallel from 4096 particles on: 4608 particles (a Sod tube with n = 512), 40 steps on one and
// on two threads give bit-identical states (every particle owns its accumulators and its Newton-Raphson), for the
// Morris & Monaghan switch with conductivity, the Cullen & Dehnen switch and Godunov SPH.
TEST(GasDynamics, ResultsDoNotDependOnTheThreadCount) {
    test::GasScheme mm = bestScheme(), cd = bestScheme(), godunov = bestScheme();
    mm.conductivity = 1.0;
    cd.switchForm = SwitchForm::CullenDehnen;
    godunov.godunov = 2;
    for (const auto* scheme : {&mm, &cd, &godunov}) {
        auto run = [&](int threads) {
            const int saved = omp_get_max_threads();
            omp_set_num_threads(threads);
            auto setup = test::sodGas(512, *scheme);
            setup.serialBelowPairs = 0; // every thread on every step, however small the scene
            Simulation<1> sim(std::move(setup));
            for (int k = 0; k < 40; ++k)
                sim.step();
            omp_set_num_threads(saved);
            return sim.particles();
        };
        const auto one = run(1), two = run(2);
        ASSERT_EQ(one.size(), two.size());
        for (const char* f : {"position", "velocity", "density", "internal_energy", "smoothing_length"})
            for (std::size_t i = 0; i < one.size(); ++i)
                ASSERT_EQ(one.data(f)[i], two.data(f)[i]) << f << " of particle " << i;
        if (one.hasField("viscosity_alpha")) {
            for (std::size_t i = 0; i < one.size(); ++i)
                ASSERT_EQ(one.data("viscosity_alpha")[i], two.data("viscosity_alpha")[i]) << "alpha of particle " << i;
        }
    }
}

// The 3-D Sedov blast in the modern scheme (scenes/gas/sedov_3d_gradh.toml at 24^3 = 13 824 particles, t = 0.05):
// the grad-h passes, the switch with its Balsara limiter (curl v) and the 3-D pair loops. The shock radius is
// measured as in Sedov.* (the radius of the mass moving faster than half the post-shock velocity, less the
// similarity solution's slow fraction): measured -1.7 % (-2.6 % at 32^3, -4.7 % at 20^3), so within 3 % is asserted;
// the issue's 1 % is not reached (README.md, Gas dynamics schemes). Total energy: measured drift 1.4e-3 (the
// blast's first steps), bound 3e-3 as in Sedov.*; momentum stays zero to round-off (measured 5e-17).
TEST(GasDynamics, SedovBlast3DConservesEnergyAndPlacesTheShock) {
    const OneThread serial;
    const auto scene = sceneFile("sedov_3d_gradh.toml");
    const std::vector<std::string> sets{"particles.0.spacing=" + std::to_string(1.0 / 24),
                                        "particles.0.energy_deposit.radius=" + std::to_string(1.92 / 24)};
    Simulation<3> sim(buildSetup<3>(loadScene(scene, sets)));
    const double e0 = sim.totals().energy(), t = 0.05, gamma = 5.0 / 3.0;
    while (sim.time() < t - 1e-12)
        sim.step(t - sim.time());
    const auto totals = sim.totals();
    EXPECT_NEAR(totals.energy() / e0, 1.0, 3e-3);
    for (double pd : totals.momentum)
        EXPECT_LT(std::abs(pd), 1e-12);
    const auto similarity = test::sedovSimilarity(gamma);
    const double f = similarity.slowMassFraction(0.5);
    const auto& p = sim.particles();
    double radius = similarity.xi0 * std::pow(t * t, 0.2); // E = rho0 = 1
    for (int iteration = 0; iteration < 20; ++iteration) {
        const double v2 = 2 / (gamma + 1) * 0.4 * radius / t;
        double fast = 0;
        for (std::size_t i = 0; i < p.size(); ++i) {
            double r2 = 0, xv = 0;
            for (int d = 0; d < 3; ++d) {
                double x = p.component("position", d)[i];
                x -= std::round(x);
                r2 += x * x;
                xv += x * p.component("velocity", d)[i];
            }
            if (r2 > 0 && xv / std::sqrt(r2) > 0.5 * v2) fast += p.scalar("mass")[i];
        }
        radius = std::cbrt(3 * fast / (4 * std::numbers::pi * (1 - f)));
    }
    const double exact = similarity.xi0 * std::pow(t * t, 0.2);
    std::printf("[ measured ] Sedov 24^3, grad-h + switch: R = %.5f, exact %.5f (%+.2f%%), %lld steps\n", radius, exact,
                100 * (radius / exact - 1), static_cast<long long>(sim.stepCount()));
    EXPECT_NEAR(radius / exact, 1.0, 0.03);
}
