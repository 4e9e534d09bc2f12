// The boundary deficiency of plain SPH and the corrections that cure it (stability suite item 5 of the accuracy
// issue, and the kernel-gradient / CSPM / Liu-reconstruction passes).
//
// At a free surface the kernel support is cut in half: summation density rho_i = sum_j m_j W_ij loses the missing
// half of its integral, so in 1-D it falls to about 1/2 of the bulk value (plus the self term's share), and in
// 2-D at an edge to about 1/2 + (the row's own share), measured here at 0.70-0.85 for h = 1-1.5 dx. The
// normalised density sum m_j W_ij / sum V_j W_ij, which is exactly CSPM's corrected kernel estimate of the field
// rho (Chen, Beraun & Carney 1999: f_i = sum f_j V_j W_ij / sum V_j W_ij with f = rho), divides the missing
// half out: exact for a uniform density, first-order (error ~ h |grad rho|) for a linear one. Liu's linear
// reconstruction is exact for a linear density everywhere. The same holds for gradients: the kernel-gradient
// correction is exact for any linear velocity field, CSPM's diagonal form along the axes.
#include <gtest/gtest.h>

#include <cmath>

#include "../../support/lattice.hpp"

using namespace sph;

namespace {

// A 1-D row or a 2-D block with free edges (unbounded box), evaluated once (the constructor runs the passes).
template <int Dim>
Particles<Dim> evaluated(Particles<Dim> p, std::vector<Pass> passes, KernelType kernel = KernelType::CubicSpline) {
    SimulationSetup<Dim> s;
    s.particles = std::move(p);
    s.kernel = kernel;
    s.passes = std::move(passes);
    Simulation<Dim> sim(std::move(s));
    return sim.particles();
}

// Scales every particle's mass (and initial density) to a linear density rho(x) = 1 + a x along axis 0.
template <int Dim>
void linearDensity(Particles<Dim>& p, double a, double cell) {
    for (std::size_t i = 0; i < p.size(); ++i) {
        const double rho = 1 + a * p.data("position", 0)[i];
        p.data("mass")[i] = rho * cell;
        p.data("density")[i] = rho;
    }
}

TEST(BoundaryDeficiency, SummationDensityFallsToAboutHalfAtA1DFreeEnd) {
    const double dx = 0.01;
    for (double hf : {1.0, 1.2, 1.5}) {
        const auto p = evaluated(test::row1d(100, dx, 1.0, hf), {SummationDensity{}});
        const double end = p.data("density")[0], bulk = p.data("density")[50];
        EXPECT_NEAR(bulk, 1.0, 5e-3) << "h = " << hf << " dx"; // lattice sum of the cubic spline: 1 + 4e-3 at 1.5 dx
        // Half the support is missing: continuum 1/2, plus half the self term W(0) m, ~ 0.33 dx / h more.
        EXPECT_GT(end / bulk, 0.5) << hf;
        EXPECT_LT(end / bulk, 0.5 + 0.4 / hf) << hf;
    }
}

TEST(BoundaryDeficiency, SummationDensityDropsBy15To30PercentAtA2DEdge) {
    const double dx = 0.02;
    for (double hf : {1.0, 1.2, 1.5}) {
        const auto p = evaluated(test::lattice2d(30, 30, dx, 1.0, hf), {SummationDensity{}});
        const double edge = p.data("density")[15]; // column 0, row 15: on the x = 0 edge, far from corners
        const double bulk = p.data("density")[15 * 30 + 15];
        EXPECT_NEAR(bulk, 1.0, 5e-3) << hf;
        EXPECT_GT(1 - edge / bulk, 0.15) << hf;
        EXPECT_LT(1 - edge / bulk, 0.30) << hf;
    }
}

TEST(BoundaryDeficiency, NormalisedDensityAndCspmRestoreAUniformDensityExactly) {
    const auto p = evaluated(test::lattice2d(30, 30, 0.02, 1.0, 1.3), {NormalisedDensity{}});
    for (std::size_t i = 0; i < p.size(); ++i) // corners and edges included: sum m W / sum (m/rho) W = rho
        ASSERT_NEAR(p.data("density")[i], 1.0, 1e-13) << i;
}

TEST(BoundaryDeficiency, ReconstructionIsExactForALinearDensityWhereNormalisationIsFirstOrder) {
    const double dx = 0.02, a = 0.5; // rho from 1 to 1.3 across the block
    auto block = test::lattice2d(30, 30, dx, 1.0, 1.3);
    linearDensity(block, a, dx * dx);
    double worstNormalised = 0, worstReconstructed = 0, worstSummation = 0;
    const auto n = evaluated(block, {NormalisedDensity{}});
    const auto r = evaluated(block, {ReconstructedDensity{}});
    const auto s = evaluated(block, {SummationDensity{}});
    for (std::size_t i = 0; i < block.size(); ++i) {
        const double exact = block.data("density")[i];
        worstNormalised = std::max(worstNormalised, std::abs(n.data("density")[i] / exact - 1));
        worstReconstructed = std::max(worstReconstructed, std::abs(r.data("density")[i] / exact - 1));
        worstSummation = std::max(worstSummation, std::abs(s.data("density")[i] / exact - 1));
    }
    EXPECT_GT(worstSummation, 0.4); // the corner keeps about a quarter of its support
    // Normalisation is zeroth-order consistent: at an edge the weighted mean position sits ~0.5 h inside, so the
    // error is ~ a * 0.5 h / rho = 0.5 * 0.5 * 0.026 ~ 7e-3; it must be that small but not round-off.
    EXPECT_LT(worstNormalised, 1e-2);
    EXPECT_GT(worstNormalised, 1e-3);
    EXPECT_LT(worstReconstructed, 1e-12); // first-order consistency: a linear field exactly
}

TEST(BoundaryDeficiency, ReconstructionOfASingularNeighbourhoodIsAClearError) {
    auto p = test::lattice2d(1, 5, 0.02, 1.0, 1.3); // one column: no neighbour off the line x = 0.01
    try {
        evaluated(p, {ReconstructedDensity{}});
        FAIL() << "expected InvalidState";
    } catch (const InvalidState& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("reconstructed_density: particle id"), std::string::npos) << what;
        EXPECT_NE(what.find("singular"), std::string::npos) << what;
        EXPECT_NE(what.find("raise the smoothing length"), std::string::npos) << what;
    }
}

// v = A x with a general 2x2 A: the exact strain rate is A + A^T - 2/3 tr(A) I at every particle.
struct GradientErrors {
    double bulk, edge, corner; // more than 2h from every edge; within 2h of one edge; within 2h of two
};

GradientErrors strainRateErrors(std::vector<Pass> passes, double jitter) {
    const double dx = 0.02;
    auto p = test::lattice2d(20, 20, dx, 1.0, 1.3, jitter);
    const double A[2][2] = {{0.3, -1.1}, {0.7, 0.5}};
    for (std::size_t i = 0; i < p.size(); ++i)
        for (int a = 0; a < 2; ++a)
            p.data("velocity", a)[i] = A[a][0] * p.data("position", 0)[i] + A[a][1] * p.data("position", 1)[i];
    const auto out = evaluated(p, std::move(passes));
    GradientErrors err{0, 0, 0};
    const double scale = 2.2; // |A + A^T| entries are O(1)
    for (std::size_t i = 0; i < out.size(); ++i) {
        const double x = out.data("position", 0)[i], y = out.data("position", 1)[i];
        const double support = 2 * 1.3 * dx;
        const int near = int(std::min(x, 20 * dx - x) < support) + int(std::min(y, 20 * dx - y) < support);
        double& worst = near == 0 ? err.bulk : near == 1 ? err.edge : err.corner;
        for (int a = 0; a < 2; ++a)
            for (int b = 0; b < 2; ++b) {
                const double exact = A[a][b] + A[b][a] - (a == b ? 2.0 / 3.0 * (A[0][0] + A[1][1]) : 0.0);
                worst = std::max(worst, std::abs(out.data("strain_rate", a * 2 + b)[i] - exact) / scale);
            }
    }
    return err;
}

TEST(GradientCorrection, KernelCorrectionMakesTheStrainRateOfALinearFlowExactAtFreeEdges) {
    const auto plain = strainRateErrors({StrainRate{}}, 0);
    const auto cspm = strainRateErrors({GradientCorrection{GradientCorrectionForm::Cspm}, StrainRate{true}}, 0);
    const auto kernel = strainRateErrors({GradientCorrection{GradientCorrectionForm::Kernel}, StrainRate{true}}, 0);
    // Measured (cubic spline, h = 1.3 dx): plain 2.2e-3 / 0.175 / 0.216, cspm 1e-15 / 2e-15 / 0.257, kernel 2e-15.
    EXPECT_LT(plain.bulk, 5e-3); // the lattice sum of x dW/dx is 1 - O(1e-3), not 1
    EXPECT_GT(plain.edge, 0.1);  // half the support missing: the gradient is off by tens of percent
    // CSPM divides each derivative by its own moment: exact wherever B is diagonal (bulk and edges, by the
    // lattice's mirror symmetry along the edge), but not at a corner, where the off-diagonal moments are not zero.
    EXPECT_LT(cspm.bulk, 1e-12);
    EXPECT_LT(cspm.edge, 1e-12);
    EXPECT_GT(cspm.corner, 0.1);
    EXPECT_LT(kernel.bulk, 1e-12);
    EXPECT_LT(kernel.edge, 1e-12);
    EXPECT_LT(kernel.corner, 1e-12);
}

TEST(GradientCorrection, KernelCorrectionIsExactOnADisorderedLatticeWhereCspmIsNot) {
    const double jitter = 0.2; // +-0.2 dx
    const auto plain = strainRateErrors({StrainRate{}}, jitter);
    const auto cspm = strainRateErrors({GradientCorrection{GradientCorrectionForm::Cspm}, StrainRate{true}}, jitter);
    const auto kernel =
        strainRateErrors({GradientCorrection{GradientCorrectionForm::Kernel}, StrainRate{true}}, jitter);
    // Measured: plain 0.15 / 0.26 / 0.25, cspm 0.13 / 0.15 / 0.45, kernel 2e-15.
    EXPECT_GT(plain.bulk, 0.05);      // disorder: the plain gradient is not even zeroth-order consistent
    EXPECT_LT(cspm.bulk, plain.bulk); // CSPM normalises the diagonal: a little better ...
    EXPECT_GT(cspm.bulk, 0.05);       // ... but the off-diagonal moments of the disorder remain
    EXPECT_LT(kernel.bulk, 1e-11);    // the full matrix inverse: every linear field exactly
    EXPECT_LT(kernel.edge, 1e-11);
}

TEST(GradientCorrection, ASingularNeighbourhoodIsAClearError) {
    auto p = test::lattice2d(1, 5, 0.02, 1.0, 1.3); // collinear particles cannot resolve d/dx
    try {
        evaluated(p, {GradientCorrection{}});
        FAIL() << "expected InvalidState";
    } catch (const InvalidState& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("gradient_correction: particle id"), std::string::npos) << what;
        EXPECT_NE(what.find("do not span 2-D space"), std::string::npos) << what;
    }
}

TEST(Xsph, TheDriftCorrectionConservesTheCentreOfMassMotionAndVanishesForAUniformFlow) {
    auto p = test::lattice2d(16, 16, 0.02, 1.0, 1.3, 0.2);
    for (std::size_t i = 0; i < p.size(); ++i) {
        p.data("velocity", 0)[i] = std::sin(40.0 * p.data("position", 1)[i]);
        p.data("velocity", 1)[i] = 0.3;
    }
    const auto out = evaluated(p, {SummationDensity{}, Xsph{0.5}});
    double sum[2] = {0, 0}, norm = 0;
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int d = 0; d < 2; ++d) {
            sum[d] += out.data("mass")[i] * out.data("xsph_correction", d)[i];
            norm += out.data("mass")[i] * std::abs(out.data("xsph_correction", d)[i]);
        }
    EXPECT_GT(norm, 1e-3);                    // the shear layer is smoothed
    EXPECT_LT(std::abs(sum[0]), 1e-14 * 256); // pairwise antisymmetric: round-off only
    EXPECT_LT(std::abs(sum[1]), 1e-14 * 256); // and the uniform v_y part contributes nothing at all
}

} // namespace

namespace {

// XSPH in a run: the integrators drift with v + the correction. The correction's pairwise antisymmetry keeps the
// centre of mass moving with the total momentum, x_cm(t) = x_cm(0) + P t / M, to round-off, for every integrator.
TEST(Xsph, TheCentreOfMassMovesWithTheTotalMomentumInARun) {
    auto run = [](IntegratorType integrator, double eps) {
        SimulationSetup<2> s;
        s.particles = test::lattice2d(12, 12, 1.0 / 12, 1.0, 1.3, 0.1);
        auto& p = s.particles;
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.data("velocity", 0)[i] = 0.1 + 0.05 * std::sin(12.0 * p.data("position", 1)[i]);
            p.data("velocity", 1)[i] = 0.05 * std::cos(9.0 * p.data("position", 0)[i]);
        }
        s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {false, false}); // bounded, not periodic: no wrapping
        Momentum mom;
        s.passes = {SummationDensity{}, EquationOfState{EosType::Isothermal, 1.0, 1.0, 1.0}, mom, Xsph{eps}};
        s.integrator = integrator;
        s.timestep.dt = 2e-3;
        s.box = Box<2>::unbounded();
        return Simulation<2>(std::move(s));
    };
    for (auto integrator : {IntegratorType::LeapFrog, IntegratorType::VelocityVerlet, IntegratorType::RK4}) {
        Simulation<2> sim = run(integrator, 0.5), plain = run(integrator, 0.0);
        auto centre = [&] {
            const auto& q = sim.particles();
            std::array<double, 2> c{0, 0};
            double m = 0;
            for (std::size_t i = 0; i < q.size(); ++i) {
                m += q.data("mass")[i];
                for (int d = 0; d < 2; ++d)
                    c[static_cast<std::size_t>(d)] += q.data("mass")[i] * q.data("position", d)[i];
            }
            return std::array<double, 2>{c[0] / m, c[1] / m};
        };
        const auto c0 = centre();
        const auto t0 = sim.totals();
        double xsphSize = 0;
        for (int k = 0; k < 25; ++k) {
            sim.step();
            plain.step();
        }
        double moved = 0; // how far XSPH moved the particles away from the plain drift
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
            moved = std::max(
                moved, std::abs(sim.particles().data("position", 1)[i] - plain.particles().data("position", 1)[i]));
        for (std::size_t i = 0; i < sim.particles().size(); ++i)
            xsphSize = std::max(xsphSize, std::abs(sim.particles().data("xsph_correction", 1)[i]));
        const auto c1 = centre();
        EXPECT_GT(xsphSize, 1e-3) << integratorName(integrator);                     // the correction is there ...
        EXPECT_GT(moved, 0.2 * xsphSize * sim.time()) << integratorName(integrator); // ... and the drift uses it
        for (int d = 0; d < 2; ++d)
            EXPECT_NEAR(c1[static_cast<std::size_t>(d)],
                        c0[static_cast<std::size_t>(d)] +
                            t0.momentum[static_cast<std::size_t>(d)] / t0.mass * sim.time(),
                        1e-14)
                << integratorName(integrator) << " axis " << d;
    }
}

} // namespace

namespace {

// The corrected gradient in the fluid momentum and energy passes: (L_i + L_j)/2 grad_i W_ij is antisymmetric in
// (i, j), so total momentum is conserved to round-off, and with the same gradient in the energy equation the
// total energy changes only by the integrator's error: second order in dt for velocity Verlet.
TEST(GradientCorrection, CorrectedFluidPassesConserveMomentumAndEnergy) {
    auto run = [](double dt, Totals& before) {
        SimulationSetup<2> s;
        s.particles = test::lattice2d(16, 16, 1.0 / 16, 1.0, 1.3, 0.15);
        auto& p = s.particles;
        p.addField("internal_energy", FieldKind::Scalar);
        for (std::size_t i = 0; i < p.size(); ++i) {
            p.data("internal_energy")[i] = 1.0 + 0.1 * std::sin(2 * M_PI * p.data("position", 1)[i]);
            p.data("velocity", 0)[i] = 0.1 * std::sin(2 * M_PI * p.data("position", 1)[i]);
        }
        s.box = Box<2>::make({0.0, 0.0}, {1.0, 1.0}, {true, true});
        Momentum mom;
        mom.artificialViscosity = ArtificialViscosity{};
        mom.correctedGradient = true;
        Energy en;
        en.artificialViscosity = ArtificialViscosity{};
        en.correctedGradient = true;
        s.passes = {SummationDensity{}, EquationOfState{EosType::IdealGas, 1.4}, GradientCorrection{}, mom, en};
        s.integrator = IntegratorType::VelocityVerlet;
        s.timestep.dt = dt;
        Simulation<2> sim(std::move(s));
        before = sim.totals();
        while (sim.time() < 0.1 - 1e-12)
            sim.step(0.1 - sim.time());
        return sim.totals();
    };
    Totals t0, t0b;
    const Totals coarse = run(2e-3, t0), fine = run(1e-3, t0b);
    const double pScale = t0.mass * 0.1; // m |v|
    for (int d = 0; d < 2; ++d)
        EXPECT_LT(std::abs(coarse.momentum[static_cast<std::size_t>(d)] - t0.momentum[static_cast<std::size_t>(d)]),
                  1e-13 * pScale);
    const double drift = std::abs(coarse.energy() - t0.energy()), driftFine = std::abs(fine.energy() - t0b.energy());
    // Measured: |dE| / E = 4.6e-7 (dt = 2e-3) and 1.2e-7 (dt = 1e-3), ratio 3.89.
    EXPECT_LT(drift, 1e-5 * t0.energy());
    EXPECT_GT(drift / driftFine, 3.0); // second order: 4
    EXPECT_LT(drift / driftFine, 5.0);
}

} // namespace
