// Continuity + momentum in one loop over the pairs (physics/water/continuity_momentum.hpp), checked against the two
// passes run in turn, on a small 3-D dam break (bench/dam_break_3d.hpp: fluid column, three layers of wall particles)
// with a random velocity field and a perturbed density, so that every term (pressure, artificial viscosity on
// approaching pairs, continuity) is active:
//   - the generic fused loop (the passes' own bodies) gives the same bits as the separate passes;
//   - the fast row kernel agrees with them to round-off, row by row, within the bound derived below; with one h and
//     one mass, with varying h and mass (other code paths), and with a periodic axis (minimum image);
//   - the fast kernel gives the same bits on AVX-512 and on the portable path, for 1 and 2 threads, and with the rows
//     taken straight from the sorted-cell search instead of a stored list;
//   - the float kernel of the benchmarks (bench/float_walk.hpp: packed 32-byte records on AVX-512) gives the same bits
//     as the portable float path and agrees with double within the rounding of float inputs and sums;
//   - the same for every kernel with a closed-form (1/r) dW/dr (cubic and quintic splines, Wendland C2/C4/C6), and with
//     the delta-SPH density diffusion (Fourtakas's hydrostatic form and Molteni's) in the same walk: only fluid
//     neighbours enter it, so the wall particles are fixed boundaries there (fluidCount set);
//   - and with Morris's viscous term (the walls' ghost velocity where they set one);
//   - the hydrostatic offset's series (physics/water/hydrostatic_offset.hpp) against the exact power in long double;
//   - the engine runs the fused loop for continuity, equation of state, momentum, and the state after a few steps
//     agrees with separate loops (fusePasses = false) to round-off; with density diffusion too; and it plans the
//     walks once (describePlan).
#include <gtest/gtest.h>

#include <omp.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "bench/dam_break_3d.hpp"
#include "bench/float_walk.hpp"
#include "physics/common/force_bodies.hpp"
#include "physics/water/continuity_momentum.hpp"
#include "physics/water/hydrostatic_offset.hpp"
#include "search/neighbour_search.hpp"

namespace sph {
namespace {

struct State {
    Particles<3> p{0};
    Box<3> box = Box<3>::unbounded();
    NeighbourList list;
    ContinuityDensity continuity;
    EquationOfState eos;
    Momentum momentum;
    std::unique_ptr<NeighbourSearch<3>> search; // built on the state, for the rows without a stored list
    KernelType kernel = KernelType::WendlandC2;
    std::optional<DensityDiffusion> diffusion;
    std::size_t fluid = static_cast<std::size_t>(-1); // the moving rows (set with diffusion: the walls are fixed)
};

enum class Variant { Uniform, VaryingHAndMass, Periodic };
enum class Diffusion { None, Fourtakas, Molteni };

State makeState(Variant variant, KernelType kernel = KernelType::WendlandC2, Diffusion diffusion = Diffusion::None,
                bool morris = false) {
    State s;
    s.kernel = kernel;
    auto setup = bench::damBreak3d(1500); // 9 x 18 x 9 fluid particles and about 9500 wall particles
    s.p = std::move(setup.particles);
    s.box = setup.box;
    s.continuity = std::get<ContinuityDensity>(setup.passes[0]);
    s.eos = std::get<EquationOfState>(setup.passes[1]);
    s.momentum = std::get<Momentum>(setup.passes[2]);
    if (morris) { // water's viscosity, 1e-3 Pa s, in Morris's form with its guard
        s.momentum.viscosity = 1e-3;
        s.momentum.viscousForm = ViscousForm::Morris;
    }
    if (diffusion != Diffusion::None) {
        DensityDiffusion dd;
        dd.form = diffusion == Diffusion::Fourtakas ? DiffusionForm::Fourtakas : DiffusionForm::Molteni;
        dd.c0 = s.eos.c0, dd.rho0 = s.eos.rho0, dd.gamma = s.eos.gamma, dd.gravity = s.momentum.bodyForce;
        s.diffusion = dd;
        s.fluid = s.p.size() - setup.boundaryCount;
        for (const auto& f : dd.fields())
            s.p.addField(f.name, f.kind);
    }
    if (variant == Variant::Periodic) s.box.periodic[2] = true;
    for (const auto& pass : setup.passes)
        for (const auto& f : std::visit([](const auto& q) { return q.fields(); }, pass))
            s.p.addField(f.name, f.kind);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(-1, 1);
    const std::size_t n = s.p.size();
    const double h0 = s.p.data(field::smoothing_length)[0], m0 = s.p.data(field::mass)[0];
    for (std::size_t i = 0; i < n; ++i) {
        for (int d = 0; d < 3; ++d)
            s.p.data(field::velocity, d)[i] = 0.5 * u(rng); // m/s, a few % of c0 = 28 m/s
        s.p.data(field::density)[i] *= 1 + 0.01 * u(rng);
        if (variant == Variant::VaryingHAndMass) {
            s.p.data(field::smoothing_length)[i] = h0 * (1 + 0.05 * u(rng));
            s.p.data(field::mass)[i] = m0 * (1 + 0.05 * u(rng));
        }
    }
    AlignedVector<double> radius(n);
    double rmax = 0;
    const double kappa = visitKernel<3>(kernel, [](auto k) { return decltype(k)::kappa; });
    for (std::size_t i = 0; i < n; ++i)
        rmax = std::max(rmax, radius[i] = kappa * s.p.data(field::smoothing_length)[i]);
    NeighbourSearch<3> search(SearchType::SortedCells);
    search.build(PointSet<3, double>::of(s.p, radius), s.box);
    search.neighbours(s.list, ListKind::Full);
    s.search = std::make_unique<NeighbourSearch<3>>(std::move(search));
    return s;
}

PassContext<3, double> context(State& s) {
    return {s.p, s.list, s.box, s.kernel, HSymmetrisation::ArithmeticMean, s.fluid};
}

struct Rates {
    std::vector<double> drho, a[3]; // of the moving rows (the fused walk computes only those)
};

Rates rates(const State& s) {
    Rates r;
    const std::size_t n = std::min(s.p.size(), s.fluid);
    r.drho.assign(s.p.data(field::density_rate), s.p.data(field::density_rate) + n);
    for (int d = 0; d < 3; ++d)
        r.a[d].assign(s.p.data(field::acceleration, d), s.p.data(field::acceleration, d) + n);
    return r;
}

Rates separate(State& s) {
    const auto ctx = context(s);
    s.eos.run(ctx);
    s.continuity.run(ctx);
    s.momentum.run(ctx);
    if (s.diffusion) s.diffusion->run(ctx);
    return rates(s);
}

Rates fused(State& s, bool fast) {
    const auto ctx = context(s);
    s.eos.run(ctx);
    runContinuityAndMomentum(s.continuity, s.momentum, ctx, fast, s.diffusion ? &*s.diffusion : nullptr);
    return rates(s);
}

// Per row, the sum of the magnitudes of its terms: M_c = sum_j |m_j v_ij . grad W_ij| and
// M_a = sum_j m_j |P_ij + Pi_ij| |grad W_ij|, and the row length.
struct Magnitudes {
    std::vector<double> c, a;
};

Magnitudes magnitudes(State& s) {
    const auto ctx = context(s);
    const PressureFactors<double> factors(s.p, s.momentum.form);
    auto momentum = makeMomentumBody(s.momentum, s.p, factors);
    const std::size_t n = s.p.size();
    Magnitudes out{std::vector<double>(n), std::vector<double>(n)};
    struct Body {
        const MomentumBody<3, double>* mom;
        const DensityDiffusion* dd;
        std::size_t fluid;
        const double* rho;
        const double* m;
        std::array<const double*, 3> v;
        Magnitudes* out;
        struct Acc {
            double c = 0, a = 0;
        };
        Acc begin(std::size_t) const { return {}; }
        void pair(std::size_t i, std::size_t j, const PairGeometry<3, double>& g, Acc& acc) const {
            double vdotg = 0, g2 = 0;
            for (int d = 0; d < 3; ++d) {
                vdotg += (v[d][i] - v[d][j]) * g.gradW[d];
                g2 += g.gradW[d] * g.gradW[d];
            }
            acc.c += std::abs(m[j] * vdotg);
            if (dd && j < fluid && g.r2 > 0) { // the diffusion term's magnitude, delta c0 |2 drho xg / (..) h V_j|
                double drho = rho[j] - rho[i];
                if (dd->form == DiffusionForm::Fourtakas) {
                    double gdx = 0;
                    for (int d = 0; d < 3; ++d)
                        gdx += dd->gravity[std::size_t(d)] * g.dx[d];
                    const double u = dd->gamma / (dd->c0 * dd->c0) * gdx / std::pow(rho[i] / dd->rho0, dd->gamma);
                    drho -= rho[i] * (std::pow(1 - u, 1 / dd->gamma) - 1);
                }
                double xg = 0;
                for (int d = 0; d < 3; ++d)
                    xg -= g.dx[d] * g.gradW[d];
                acc.c += dd->delta * dd->c0 * 2 * std::abs(drho * xg) / (g.r2 + 0.01 * g.h * g.h) * g.h * m[j] / rho[j];
            }
            MomentumBody<3, double>::Acc one{};
            mom->pairWith(i, j, g, one); // -m_j (P + Pi) grad W: its norm is m_j |P + Pi| |grad W|
            acc.a += std::sqrt(one.a[0] * one.a[0] + one.a[1] * one.a[1] + one.a[2] * one.a[2]);
        }
        void end(std::size_t i, const Acc& acc) const { out->c[i] = acc.c, out->a[i] = acc.a; }
    } body{&momentum,
           s.diffusion ? &*s.diffusion : nullptr,
           s.fluid,
           s.p.data(field::density),
           s.p.data(field::mass),
           std::as_const(s.p).vector(field::velocity),
           &out};
    runPairPass(ctx, body, Rows::Moving);
    return out;
}

void expectSameBits(const Rates& x, const Rates& y) {
    ASSERT_EQ(x.drho.size(), y.drho.size());
    for (std::size_t i = 0; i < x.drho.size(); ++i) {
        ASSERT_EQ(x.drho[i], y.drho[i]) << "particle " << i;
        for (int d = 0; d < 3; ++d)
            ASSERT_EQ(x.a[d][i], y.a[d][i]) << "particle " << i << " axis " << d;
    }
}

// Round-off bound of the fast kernel against the separate passes, row i of n_i terms with magnitudes summing to M_i:
// each ordering of a recursive sum errs by at most (n_i - 1) eps M_i (Higham 2002, eq. 4.4), two orderings twice that;
// the terms themselves differ by a few roundings (the closed-form (1/r) dW/dr, p/rho^2 from the gathered p and rho,
// about 10 operations in all): 10 eps M_i. Together (2 n_i + 10) eps M_i.
void expectRoundOff(State& s, const Rates& fast, const Rates& ref) {
    const Magnitudes mag = magnitudes(s);
    constexpr double eps = std::numeric_limits<double>::epsilon();
    double worst = 0; // largest error as a fraction of its bound, reported
    for (std::size_t i = 0; i < ref.drho.size(); ++i) {
        const double bound = (2.0 * double(s.list.count(i)) + 10) * eps;
        const double ec = std::abs(fast.drho[i] - ref.drho[i]);
        ASSERT_LE(ec, bound * mag.c[i]) << "density rate of particle " << i;
        if (mag.c[i] > 0) worst = std::max(worst, ec / (bound * mag.c[i]));
        for (int d = 0; d < 3; ++d) {
            // the body force is added after the sum, in both
            const double ea = std::abs(fast.a[d][i] - ref.a[d][i]);
            ASSERT_LE(ea, bound * mag.a[i] + 4 * eps * 9.81) << "acceleration of particle " << i << " axis " << d;
            if (mag.a[i] > 0) worst = std::max(worst, ea / (bound * mag.a[i]));
        }
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", worst);
    ::testing::Test::RecordProperty("worst_error_over_bound", buf);
}

void checkVariant(Variant variant, KernelType kernel = KernelType::WendlandC2, Diffusion diffusion = Diffusion::None,
                  bool morris = false) {
    State s = makeState(variant, kernel, diffusion, morris);
    const Rates ref = separate(s);
    expectSameBits(fused(s, false), ref);
    forcePairIsa(std::nullopt);
    const Rates fast = fused(s, true);
    expectRoundOff(s, fast, ref);
    for (PairIsa isa : {PairIsa::Portable, PairIsa::Avx2}) { // (the default is the widest build the CPU runs)
        if (!cpuRuns(isa)) continue;
        SCOPED_TRACE(pairIsaName(isa));
        forcePairIsa(isa);
        const Rates other = fused(s, true);
        forcePairIsa(std::nullopt);
        expectSameBits(other, fast);
    }
    // Without a stored list: the rows straight from the search, the same bits.
    {
        const auto ctx = context(s);
        s.eos.run(ctx);
        const std::size_t pairs = runContinuityAndMomentumOverCells(
            s.continuity, s.momentum, ctx, *s.search->sortedCells(), nullptr, s.diffusion ? &*s.diffusion : nullptr);
        std::size_t listPairs = 0;
        for (std::size_t i = 0; i < std::min(s.fluid, s.p.size()); ++i)
            listPairs += s.list.count(i);
        EXPECT_EQ(pairs, listPairs);
        expectSameBits(rates(s), fast);
    }
    const int threads = omp_get_max_threads();
    omp_set_num_threads(1);
    const Rates one = fused(s, true);
    omp_set_num_threads(threads);
    expectSameBits(one, fast);
}

TEST(ContinuityMomentum, FastKernelMatchesSeparatePassesOneHOneMass) {
    checkVariant(Variant::Uniform);
}
TEST(ContinuityMomentum, FastKernelMatchesSeparatePassesVaryingHAndMass) {
    checkVariant(Variant::VaryingHAndMass);
}
TEST(ContinuityMomentum, FastKernelMatchesSeparatePassesPeriodicAxis) {
    checkVariant(Variant::Periodic);
}
TEST(ContinuityMomentum, FastKernelMatchesSeparatePassesQuintic) {
    checkVariant(Variant::Uniform, KernelType::QuinticSpline);
    checkVariant(Variant::VaryingHAndMass, KernelType::QuinticSpline);
}
TEST(ContinuityMomentum, FastKernelMatchesSeparatePassesCubicAndWendlandC4C6) {
    for (KernelType k : {KernelType::CubicSpline, KernelType::WendlandC4, KernelType::WendlandC6}) {
        SCOPED_TRACE(std::string(kernelName(k)));
        checkVariant(Variant::Uniform, k);
        checkVariant(Variant::VaryingHAndMass, k);
    }
}
TEST(ContinuityMomentum, FastKernelWithDensityDiffusionMatchesSeparatePasses) {
    checkVariant(Variant::Uniform, KernelType::QuinticSpline, Diffusion::Fourtakas);
    checkVariant(Variant::VaryingHAndMass, KernelType::QuinticSpline, Diffusion::Fourtakas);
    checkVariant(Variant::Periodic, KernelType::WendlandC2, Diffusion::Molteni);
}

TEST(ContinuityMomentum, FastKernelWithMorrisViscosityMatchesSeparatePasses) {
    checkVariant(Variant::Uniform, KernelType::QuinticSpline, Diffusion::None, true);
    checkVariant(Variant::VaryingHAndMass, KernelType::QuinticSpline, Diffusion::Fourtakas, true);
    checkVariant(Variant::Periodic, KernelType::WendlandC2, Diffusion::None, true);
}

TEST(ContinuityMomentum, FastPathOnlyWhereItApplies) {
    Momentum m;
    const ContinuityDensity c;
    for (KernelType k : {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2,
                         KernelType::WendlandC4, KernelType::WendlandC6})
        EXPECT_TRUE(fastContinuityMomentum(c, m, k, HSymmetrisation::ArithmeticMean)) << kernelName(k);
    EXPECT_FALSE(fastContinuityMomentum(c, m, KernelType::Gaussian, HSymmetrisation::ArithmeticMean));
    EXPECT_FALSE(fastContinuityMomentum(c, m, KernelType::WendlandC2, HSymmetrisation::HarmonicMean));
    m.viscosity = 1e-3; // the strain-rate form needs the strain_rate pass's field: generic path
    EXPECT_FALSE(fastContinuityMomentum(c, m, KernelType::WendlandC2, HSymmetrisation::ArithmeticMean));
    m.viscousForm = ViscousForm::Morris;
    EXPECT_TRUE(fastContinuityMomentum(c, m, KernelType::WendlandC2, HSymmetrisation::ArithmeticMean));
    m.correctedGradient = true;
    EXPECT_FALSE(fastContinuityMomentum(c, m, KernelType::WendlandC2, HSymmetrisation::ArithmeticMean));
}

// (1 - u)^a - 1 by the series against long double's pow: within 2 ulp of the result (the series' remainder is below
// half an ulp for |u| <= kMaxU, hydrostatic_offset.hpp; Horner's rounding adds about one), over the range it serves
// and for the exponents of water (1/7), air (1/1.4) and an isothermal fluid (1); beyond kMaxU the exact form.
TEST(HydrostaticOffset, SeriesMatchesTheExactPower) {
    for (double gamma : {7.0, 1.4, 1.0}) {
        const HydrostaticOffset off(1 / gamma);
        double worst = 0;
        for (int k = -1000; k <= 1000; ++k) {
            const double u = HydrostaticOffset::kMaxU * k / 1000.0;
            const long double exact = std::expm1(std::log1p(-static_cast<long double>(u)) / gamma);
            const double got = off(u);
            const double ulp = std::nextafter(std::abs(double(exact)), 1e300) - std::abs(double(exact));
            if (u != 0) worst = std::max(worst, std::abs(double(got - exact)) / ulp);
            EXPECT_LE(std::abs(double(got - exact)), 2 * ulp + 1e-300) << "gamma " << gamma << " u " << u;
        }
        RecordProperty("worst_ulp_gamma_" + std::to_string(int(gamma * 10)), std::to_string(worst));
        EXPECT_DOUBLE_EQ(off(0.2), std::pow(0.8, 1 / gamma) - 1);
        EXPECT_EQ(off(1.5), -1.0); // deeper than any fluid can be held: rho^H = 0
    }
}

// The float row kernel (the benchmarks' "float beside it"): on AVX-512 it loads 16 packed 32-byte records and
// transposes them, on the portable and AVX2 builds it gathers field by field; the values are the same, so must be the
// bits (the widest build this CPU runs against the portable one; AVX2 against both in checkVariant).
// Against double: the inputs are rounded to float (relative eps_f / 2 = 6e-8) and the position differences lose up to
// max|x| / dx = 4.3 / 0.11 = 40 times that, 2.4e-6 of a term; the float sums add (2 n_i + 10) eps_f with n_i <= 100,
// 2.5e-5. So 1e-4 M_i per row (M_i as in expectRoundOff), a margin of 4; measured worst in the report.
TEST(ContinuityMomentum, FloatKernelSameBitsOnEveryPathAndCloseToDouble) {
    State s = makeState(Variant::Uniform);
    const Rates ref = separate(s); // also leaves p and c of the equation of state in the store
    const std::size_t n = s.p.size();
    forcePairIsa(std::nullopt);
    bench::FloatContinuityMomentum fast(s.p, s.momentum);
    fast.run(s.list, n);
    forcePairIsa(PairIsa::Portable);
    bench::FloatContinuityMomentum portable(s.p, s.momentum);
    portable.run(s.list, n);
    forcePairIsa(std::nullopt);
    const Magnitudes mag = magnitudes(s);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) {
        ASSERT_EQ(fast.densityRate()[i], portable.densityRate()[i]) << "particle " << i;
        const double ec = std::abs(double(fast.densityRate()[i]) - ref.drho[i]);
        ASSERT_LE(ec, 1e-4 * mag.c[i] + 1e-30) << "density rate of particle " << i;
        if (mag.c[i] > 0) worst = std::max(worst, ec / mag.c[i]);
        for (int d = 0; d < 3; ++d) {
            ASSERT_EQ(fast.acceleration(d)[i], portable.acceleration(d)[i]) << "particle " << i << " axis " << d;
            // the body force is added in float after the sum: its rounding, 9.81 eps_f
            const double ea = std::abs(double(fast.acceleration(d)[i]) - ref.a[d][i]);
            ASSERT_LE(ea, 1e-4 * mag.a[i] + 9.81 * 1.2e-7) << "acceleration of particle " << i << " axis " << d;
            if (mag.a[i] > 0) worst = std::max(worst, ea / mag.a[i]);
        }
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", worst);
    RecordProperty("worst_error_over_magnitude", buf);
}

// The engine fuses continuity, equation of state, momentum (here without storing a neighbour list); after 5 steps of
// the dam break the state agrees with separate loops. The rates differ by round-off (bound above); the leap-frog
// carries that forward over 5 steps of a stable run (CFL 0.3) without amplifying it. Measured: 1.1e-16 (density),
// 2.6e-17 (position), 3.7e-15 (velocity) of the largest value; 1e-12 leaves a factor ~300 for other compilers and
// instruction sets and is still far below any physical change (the particles move ~1e-3 dx per step).
void engineFusedStepsMatchSeparateLoops(KernelType kernel, bool diffusion) {
    auto run = [&](bool fuse) {
        auto setup = bench::damBreak3d(1500, kernel);
        if (diffusion) { // the water pipeline of the shipped dam breaks: density diffusion right after momentum
            const auto& eos = std::get<EquationOfState>(setup.passes[1]);
            DensityDiffusion dd;
            dd.c0 = eos.c0, dd.rho0 = eos.rho0, dd.gamma = eos.gamma;
            dd.gravity = std::get<Momentum>(setup.passes[2]).bodyForce;
            setup.passes.push_back(dd);
        }
        setup.fusePasses = fuse;
        Simulation<3> sim(std::move(setup));
        for (int k = 0; k < 5; ++k)
            sim.step();
        return std::make_pair(sim.particles(), sim.pairCount());
    };
    {
        auto setup = bench::damBreak3d(1500, kernel);
        if (diffusion) setup.passes.push_back(DensityDiffusion{});
        const auto plan = Simulation<3>(std::move(setup)).describePlan();
        ASSERT_EQ(plan.size(), 1u); // one walk, rows straight from the sorted cells
        EXPECT_NE(plan[0].find(diffusion ? "continuity_density + momentum + density_diffusion (vectorised row kernel, "
                                         : "continuity_density + momentum (vectorised row kernel, "),
                  std::string::npos)
            << plan[0];
        EXPECT_NE(plan[0].find("no stored list"), std::string::npos) << plan[0];
    }
    const auto [a, pairsFused] = run(true);
    const auto [b, pairsSeparate] = run(false);
    EXPECT_EQ(pairsFused, pairsSeparate); // the same rows, with or without a stored list
    ASSERT_EQ(a.size(), b.size());
    double scaleX = 0, scaleV = 1e-300, scaleRho = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
        scaleRho = std::max(scaleRho, std::abs(b.data(field::density)[i]));
        for (int d = 0; d < 3; ++d) {
            scaleX = std::max(scaleX, std::abs(b.data(field::position, d)[i]));
            scaleV = std::max(scaleV, std::abs(b.data(field::velocity, d)[i]));
        }
    }
    double worstRho = 0, worstX = 0, worstV = 0; // largest differences relative to their scales, reported
    for (std::size_t i = 0; i < a.size(); ++i) {
        worstRho = std::max(worstRho, std::abs(a.data(field::density)[i] - b.data(field::density)[i]) / scaleRho);
        for (int d = 0; d < 3; ++d) {
            worstX = std::max(worstX, std::abs(a.data(field::position, d)[i] - b.data(field::position, d)[i]) / scaleX);
            worstV = std::max(worstV, std::abs(a.data(field::velocity, d)[i] - b.data(field::velocity, d)[i]) / scaleV);
        }
    }
    auto g3 = [](double v) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.3g", v);
        return std::string(buf);
    };
    ::testing::Test::RecordProperty("worst_relative_density", g3(worstRho));
    ::testing::Test::RecordProperty("worst_relative_position", g3(worstX));
    ::testing::Test::RecordProperty("worst_relative_velocity", g3(worstV));
    for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a.data(field::density)[i], b.data(field::density)[i], 1e-12 * scaleRho) << i;
        for (int d = 0; d < 3; ++d) {
            EXPECT_NEAR(a.data(field::position, d)[i], b.data(field::position, d)[i], 1e-12 * scaleX) << i;
            EXPECT_NEAR(a.data(field::velocity, d)[i], b.data(field::velocity, d)[i], 1e-12 * scaleV) << i;
        }
    }
}

TEST(ContinuityMomentum, EngineFusedStepsMatchSeparateLoops) {
    engineFusedStepsMatchSeparateLoops(KernelType::WendlandC2, false);
}

// The same for the pipeline of the shipped water scenes: the quintic spline and density diffusion in the same walk.
TEST(ContinuityMomentum, EngineFusedStepsWithDiffusionMatchSeparateLoops) {
    engineFusedStepsMatchSeparateLoops(KernelType::QuinticSpline, true);
}

} // namespace
} // namespace sph
