// Tests of the exact Riemann solver (Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", ch. 4).
// Reference values are Toro's Table 4.3 (3rd ed.) and Liu & Liu's shock tube; every other check is a physical
// property of the exact solution: Rankine-Hugoniot conditions across shocks, Riemann invariants and isentropy
// through rarefaction fans, continuity of p and u across the contact, conservation of mass, momentum and energy
// over the whole wave pattern, and mirror symmetry.
#include "verification/exact_riemann.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <ostream>
#include <random>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace sph {
namespace {

constexpr double kGamma = 1.4;

/// A tabled value and its absolute tolerance: half a unit in the last digit printed.
struct Ref {
    double value, tol;
};

struct Problem {
    std::string name;
    double gamma;
    GasState left, right;
    bool leftShock, rightShock;
    bool tabled = false;                  // reference star values below are known
    Ref pStar{}, uStar{}, rhoL{}, rhoR{}; // p*, u*, rho*_L, rho*_R
};

void PrintTo(const Problem& pr, std::ostream* os) {
    *os << pr.name;
}

/// One of Toro's tests, with its Table 4.3 values.
Problem toro(std::string name, GasState l, GasState r, bool leftShock, bool rightShock, Ref p, Ref u, Ref rhoL,
             Ref rhoR) {
    return {std::move(name), kGamma, l, r, leftShock, rightShock, true, p, u, rhoL, rhoR};
}

// Toro's five tests (section 4.3.3: Table 4.1 data, Table 4.3 exact star values, gamma = 1.4) followed by
// problems without tabled values that exercise other corners: another gamma, moving states, zero pressure,
// and a state close to vacuum.
std::vector<Problem> problems() {
    std::vector<Problem> v;
    v.push_back(toro("Test1_Sod", {1.0, 0.0, 1.0}, {0.125, 0.0, 0.1}, false, true, {0.30313, 5e-6}, {0.92745, 5e-6},
                     {0.42632, 5e-6}, {0.26557, 5e-6}));
    v.push_back(toro("Test2_123", {1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, false, false, {0.00189, 5e-6}, {0.00000, 5e-6},
                     {0.02185, 5e-6}, {0.02185, 5e-6}));
    v.push_back(toro("Test3_BlastLeft", {1.0, 0.0, 1000.0}, {1.0, 0.0, 0.01}, false, true, {460.894, 5e-4},
                     {19.5975, 5e-5}, {0.57506, 5e-6}, {5.99924, 5e-6}));
    v.push_back(toro("Test4_BlastRight", {1.0, 0.0, 0.01}, {1.0, 0.0, 100.0}, true, false, {46.0950, 5e-5},
                     {-6.19633, 5e-6}, {5.99242, 5e-6}, {0.57511, 5e-6}));
    // Test 5 is the collision of the shocks of tests 3 and 4: its data are their star states. Table 4.3 was
    // computed from the unrounded states; Table 4.1 prints them to 6 figures (see Test5WithRoundedTable41Data).
    const ExactRiemann t3(v[2].left, v[2].right, kGamma), t4(v[3].left, v[3].right, kGamma);
    v.push_back(toro("Test5_Collision", {t3.rhoStarRight(), t3.uStar(), t3.pStar()},
                     {t4.rhoStarLeft(), t4.uStar(), t4.pStar()}, true, true, {1691.64, 5e-3}, {8.68975, 5e-6},
                     {14.2823, 5e-5}, {31.0426, 5e-5}));
    v.push_back({"LiuLiuShockTube", kGamma, {1.0, 0.0, 1.0}, {0.25, 0.0, 0.1795}, false, true});
    v.push_back({"MovingGamma53", 5.0 / 3.0, {1.0, 0.5, 2.0}, {0.3, -0.2, 0.5}, false, true});
    v.push_back({"ShockIntoZeroPressure", kGamma, {1.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, false, true});
    v.push_back({"ColdCollision", kGamma, {1.0, 1.0, 0.0}, {1.0, -1.0, 0.0}, true, true});
    const double duCrit = 4.0 * std::sqrt(kGamma * 0.4) / (kGamma - 1.0);
    v.push_back({"NearVacuum", kGamma, {1.0, -0.499 * duCrit, 0.4}, {1.0, 0.499 * duCrit, 0.4}, false, false});
    return v;
}

double soundSpeed(const SampledState& s, double gamma) {
    return std::sqrt(gamma * s.p / s.rho);
}

/// Conserved variables (rho, rho u, E) and their fluxes for a sampled state.
std::array<double, 3> conserved(const SampledState& s) {
    return {s.rho, s.rho * s.u, s.rho * (s.e + 0.5 * s.u * s.u)};
}
std::array<double, 3> flux(const SampledState& s) {
    const double energy = s.rho * (s.e + 0.5 * s.u * s.u);
    return {s.rho * s.u, s.rho * s.u * s.u + s.p, s.u * (energy + s.p)};
}

/// |a - b| <= tol * max(1, |a|, |b|)
::testing::AssertionResult closeRel(double a, double b, double tol) {
    const double scale = std::max({1.0, std::abs(a), std::abs(b)});
    if (std::abs(a - b) <= tol * scale) return ::testing::AssertionSuccess();
    return ::testing::AssertionFailure() << a << " vs " << b << " differ by " << std::abs(a - b) << " > " << tol
                                         << " * " << scale;
}

class RiemannProblem : public ::testing::TestWithParam<Problem> {
protected:
    const Problem& pr = GetParam();
    const ExactRiemann rs{pr.left, pr.right, pr.gamma};
};

TEST_P(RiemannProblem, WaveTypesAndOrdering) {
    EXPECT_EQ(rs.leftIsShock(), pr.leftShock);
    EXPECT_EQ(rs.rightIsShock(), pr.rightShock);
    EXPECT_EQ(rs.contactSpeed(), rs.uStar());
    EXPECT_GT(rs.pStar(), 0.0);
    // left head <= left tail < contact < right tail <= right head, with equality exactly for shocks
    EXPECT_LE(rs.leftHeadSpeed(), rs.leftTailSpeed());
    EXPECT_LT(rs.leftTailSpeed(), rs.contactSpeed());
    EXPECT_LT(rs.contactSpeed(), rs.rightTailSpeed());
    EXPECT_LE(rs.rightTailSpeed(), rs.rightHeadSpeed());
    EXPECT_EQ(rs.leftHeadSpeed() == rs.leftTailSpeed(), rs.leftIsShock());
    EXPECT_EQ(rs.rightHeadSpeed() == rs.rightTailSpeed(), rs.rightIsShock());
}

// Mass, momentum and energy fluxes are continuous across each shock in the frame moving with it.
TEST_P(RiemannProblem, RankineHugoniotAcrossShocks) {
    if (!rs.leftIsShock() && !rs.rightIsShock()) GTEST_SKIP() << "no shock";
    auto check = [&](double s, const SampledState& a, const SampledState& b) {
        const double wa = a.u - s, wb = b.u - s;
        EXPECT_TRUE(closeRel(a.rho * wa, b.rho * wb, 1e-10)) << "mass flux";
        EXPECT_TRUE(closeRel(a.rho * wa * wa + a.p, b.rho * wb * wb + b.p, 1e-10)) << "momentum flux";
        const double ha = a.e + a.p / a.rho, hb = b.e + b.p / b.rho; // specific enthalpy
        EXPECT_TRUE(closeRel(a.rho * wa * (ha + 0.5 * wa * wa), b.rho * wb * (hb + 0.5 * wb * wb), 1e-10))
            << "energy flux";
    };
    if (rs.leftIsShock()) {
        const double s = rs.leftHeadSpeed();
        const double d = 1e-9 * (1.0 + std::abs(s));
        const SampledState pre = rs.sample(s - d), post = rs.sample(s + d);
        EXPECT_EQ(pre.rho, pr.left.rho);
        EXPECT_EQ(post.rho, rs.rhoStarLeft());
        check(s, pre, post);
    }
    if (rs.rightIsShock()) {
        const double s = rs.rightHeadSpeed();
        const double d = 1e-9 * (1.0 + std::abs(s));
        const SampledState post = rs.sample(s - d), pre = rs.sample(s + d);
        EXPECT_EQ(pre.rho, pr.right.rho);
        EXPECT_EQ(post.rho, rs.rhoStarRight());
        check(s, pre, post);
    }
}

// Through a left fan u + 2c/(gamma-1) and p/rho^gamma keep their left-state values; through a right fan
// u - 2c/(gamma-1) and p/rho^gamma keep their right-state values. The star state beside the fan shares them,
// which checks that p* is the root of the pressure function on rarefaction sides too.
TEST_P(RiemannProblem, RiemannInvariantsThroughRarefactions) {
    if (rs.leftIsShock() && rs.rightIsShock()) GTEST_SKIP() << "no rarefaction";
    const double k = 2.0 / (pr.gamma - 1.0);
    auto sweep = [&](double head, double tail, double starXi, const GasState& w, double sign) {
        EXPECT_LT(sign * head, sign * tail);
        const SampledState ref{w.rho, w.u, w.p, w.p / ((pr.gamma - 1.0) * w.rho)};
        const double invariant = ref.u + sign * k * soundSpeed(ref, pr.gamma);
        const double entropy = ref.p / std::pow(ref.rho, pr.gamma);
        std::vector<double> xis;
        for (int i = 1; i <= 9; ++i)
            xis.push_back(head + (tail - head) * i / 10.0);
        xis.push_back(starXi);
        for (double xi : xis) {
            const SampledState s = rs.sample(xi);
            EXPECT_TRUE(closeRel(s.u + sign * k * soundSpeed(s, pr.gamma), invariant, 1e-12)) << "xi = " << xi;
            EXPECT_TRUE(closeRel(s.p / std::pow(s.rho, pr.gamma), entropy, 1e-12)) << "xi = " << xi;
        }
        // inside the fan the flow moves at the local characteristic speed: xi = u - c (left), u + c (right)
        const SampledState mid = rs.sample(0.5 * (head + tail));
        EXPECT_TRUE(closeRel(mid.u - sign * soundSpeed(mid, pr.gamma), 0.5 * (head + tail), 1e-12));
        // the fan joins continuously to the initial state at its head and to the star state at its tail
        const SampledState atHead = rs.sample(head + sign * 1e-12), atTail = rs.sample(tail - sign * 1e-12);
        EXPECT_TRUE(closeRel(atHead.p, w.p, 1e-9));
        EXPECT_TRUE(closeRel(atHead.u, w.u, 1e-9));
        EXPECT_TRUE(closeRel(atTail.p, rs.pStar(), 1e-9));
        EXPECT_TRUE(closeRel(atTail.u, rs.uStar(), 1e-9));
    };
    if (!rs.leftIsShock())
        sweep(rs.leftHeadSpeed(), rs.leftTailSpeed(), 0.5 * (rs.leftTailSpeed() + rs.uStar()), pr.left, +1.0);
    if (!rs.rightIsShock())
        sweep(rs.rightHeadSpeed(), rs.rightTailSpeed(), 0.5 * (rs.rightTailSpeed() + rs.uStar()), pr.right, -1.0);
}

// Pressure and velocity are continuous across the contact; density jumps unless the problem is symmetric.
TEST_P(RiemannProblem, ContactCarriesOnlyADensityJump) {
    const double d = 1e-9 * (1.0 + std::abs(rs.uStar()));
    const SampledState a = rs.sample(rs.contactSpeed() - d), b = rs.sample(rs.contactSpeed() + d);
    EXPECT_EQ(a.p, rs.pStar());
    EXPECT_EQ(b.p, rs.pStar());
    EXPECT_EQ(a.u, rs.uStar());
    EXPECT_EQ(b.u, rs.uStar());
    EXPECT_EQ(a.rho, rs.rhoStarLeft());
    EXPECT_EQ(b.rho, rs.rhoStarRight());
    const bool symmetric = pr.left.u == -pr.right.u && pr.left.rho == pr.right.rho && pr.left.p == pr.right.p;
    if (symmetric)
        EXPECT_TRUE(closeRel(a.rho, b.rho, 1e-13));
    else
        EXPECT_GT(std::abs(a.rho - b.rho), 0.05 * std::max(a.rho, b.rho));
}

// Far outside the wave fan sample() returns the initial states exactly.
TEST_P(RiemannProblem, FarFieldIsTheInitialState) {
    for (double xi : {-1e6, -1e3}) {
        const SampledState s = rs.sample(xi);
        EXPECT_EQ(s.rho, pr.left.rho);
        EXPECT_EQ(s.u, pr.left.u);
        EXPECT_EQ(s.p, pr.left.p);
        EXPECT_DOUBLE_EQ(s.e, pr.left.p / ((pr.gamma - 1.0) * pr.left.rho));
    }
    for (double xi : {1e3, 1e6}) {
        const SampledState s = rs.sample(xi);
        EXPECT_EQ(s.rho, pr.right.rho);
        EXPECT_EQ(s.u, pr.right.u);
        EXPECT_EQ(s.p, pr.right.p);
        EXPECT_DOUBLE_EQ(s.e, pr.right.p / ((pr.gamma - 1.0) * pr.right.rho));
    }
}

// at(x, t, x0) is sample((x - x0)/t).
TEST_P(RiemannProblem, AtIsSampleOfTheSimilarityCoordinate) {
    const double t = 0.2, x0 = 0.5;
    for (double x : {-3.0, -0.1, 0.45, 0.52, 0.6, 0.7, 2.0}) {
        const SampledState a = rs.at(x, t, x0), b = rs.sample((x - x0) / t);
        EXPECT_EQ(a.rho, b.rho);
        EXPECT_EQ(a.u, b.u);
        EXPECT_EQ(a.p, b.p);
        EXPECT_EQ(a.e, b.e);
    }
}

// Integral form of the conservation laws over xi in [-X, X] (X beyond all waves):
//   int U(xi) dxi = X (U_L + U_R) + F(U_L) - F(U_R).
// Composite 3-point Gauss-Legendre between the wave speeds: exact on the constant states, converged in the fans.
TEST_P(RiemannProblem, ConservesMassMomentumEnergy) {
    const double x = 2.0 * std::max(std::abs(rs.leftHeadSpeed()), std::abs(rs.rightHeadSpeed())) + 1.0;
    const std::array<double, 7> cuts{
        -x, rs.leftHeadSpeed(), rs.leftTailSpeed(), rs.contactSpeed(), rs.rightTailSpeed(), rs.rightHeadSpeed(), x};
    constexpr std::array<double, 3> node{-0.7745966692414834, 0.0, 0.7745966692414834};
    constexpr std::array<double, 3> weight{5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
    std::array<double, 3> integral{0.0, 0.0, 0.0};
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
        constexpr int sub = 400;
        const double h = (cuts[c + 1] - cuts[c]) / sub;
        for (int s = 0; s < sub; ++s) {
            const double mid = cuts[c] + (s + 0.5) * h;
            for (std::size_t q = 0; q < node.size(); ++q) {
                const auto u = conserved(rs.sample(mid + 0.5 * h * node[q]));
                for (int k = 0; k < 3; ++k)
                    integral[k] += 0.5 * h * weight[q] * u[k];
            }
        }
    }
    const SampledState l = rs.sample(-x), r = rs.sample(x);
    const auto ul = conserved(l), ur = conserved(r), fl = flux(l), fr = flux(r);
    const std::array<const char*, 3> names{"mass", "momentum", "energy"};
    for (int k = 0; k < 3; ++k) {
        const double expected = x * (ul[k] + ur[k]) + fl[k] - fr[k];
        const double scale = x * (std::abs(ul[k]) + std::abs(ur[k])) + std::abs(fl[k]) + std::abs(fr[k]);
        EXPECT_NEAR(integral[k], expected, 1e-10 * scale) << names[k];
    }
}

// Mirroring x -> -x (swap the states, negate the velocities) mirrors the solution.
TEST_P(RiemannProblem, MirroredProblemGivesMirroredSolution) {
    const ExactRiemann mi({pr.right.rho, -pr.right.u, pr.right.p}, {pr.left.rho, -pr.left.u, pr.left.p}, pr.gamma);
    EXPECT_TRUE(closeRel(mi.pStar(), rs.pStar(), 1e-12));
    EXPECT_TRUE(closeRel(mi.uStar(), -rs.uStar(), 1e-12));
    EXPECT_TRUE(closeRel(mi.rhoStarLeft(), rs.rhoStarRight(), 1e-12));
    EXPECT_TRUE(closeRel(mi.rhoStarRight(), rs.rhoStarLeft(), 1e-12));
    EXPECT_EQ(mi.leftIsShock(), rs.rightIsShock());
    EXPECT_EQ(mi.rightIsShock(), rs.leftIsShock());
    EXPECT_TRUE(closeRel(mi.leftHeadSpeed(), -rs.rightHeadSpeed(), 1e-12));
    EXPECT_TRUE(closeRel(mi.leftTailSpeed(), -rs.rightTailSpeed(), 1e-12));
    EXPECT_TRUE(closeRel(mi.rightTailSpeed(), -rs.leftTailSpeed(), 1e-12));
    EXPECT_TRUE(closeRel(mi.rightHeadSpeed(), -rs.leftHeadSpeed(), 1e-12));
    const double x = 1.5 * std::max(std::abs(rs.leftHeadSpeed()), std::abs(rs.rightHeadSpeed()));
    for (int i = 0; i <= 200; ++i) {
        // an irrational offset keeps the sample points off the (round-off-shifted) discontinuities
        const double xi = -x + 2.0 * x * (i + 0.5 * std::sqrt(2.0) - 0.5) / 200.0;
        const SampledState a = rs.sample(xi), b = mi.sample(-xi);
        EXPECT_TRUE(closeRel(b.rho, a.rho, 1e-11)) << "xi = " << xi;
        EXPECT_TRUE(closeRel(b.u, -a.u, 1e-11)) << "xi = " << xi;
        EXPECT_TRUE(closeRel(b.p, a.p, 1e-11)) << "xi = " << xi;
    }
}

INSTANTIATE_TEST_SUITE_P(ExactRiemann, RiemannProblem, ::testing::ValuesIn(problems()),
                         [](const ::testing::TestParamInfo<Problem>& info) { return info.param.name; });

class ToroTable43 : public RiemannProblem {};

TEST_P(ToroTable43, StarRegion) {
    EXPECT_NEAR(rs.pStar(), pr.pStar.value, pr.pStar.tol);
    EXPECT_NEAR(rs.uStar(), pr.uStar.value, pr.uStar.tol);
    EXPECT_NEAR(rs.rhoStarLeft(), pr.rhoL.value, pr.rhoL.tol);
    EXPECT_NEAR(rs.rhoStarRight(), pr.rhoR.value, pr.rhoR.tol);
}

std::vector<Problem> tabledProblems() {
    std::vector<Problem> v;
    for (const Problem& p : problems())
        if (p.tabled) v.push_back(p);
    return v;
}

INSTANTIATE_TEST_SUITE_P(Toro, ToroTable43, ::testing::ValuesIn(tabledProblems()),
                         [](const ::testing::TestParamInfo<Problem>& info) { return info.param.name; });

// Liu & Liu (2003), "Smoothed Particle Hydrodynamics: a meshfree particle method", shock-tube example; the
// values are given to 4 significant figures.
TEST(ExactRiemann, LiuLiuShockTube) {
    const ExactRiemann rs({1.0, 0.0, 1.0}, {0.25, 0.0, 0.1795}, kGamma);
    EXPECT_NEAR(rs.pStar(), 0.4293, 5e-5);
    EXPECT_NEAR(rs.uStar(), 0.6731, 5e-5);
}

// Toro's Table 4.1 prints the test-5 data rounded to 6 significant figures; p* is then 1691.647 instead of the
// tabled 1691.64 (which comes from the unrounded data). The data rounding, up to ~1e-5 relative, bounds the shift.
TEST(ExactRiemann, Test5WithRoundedTable41Data) {
    const ExactRiemann rs({5.99924, 19.5975, 460.894}, {5.99242, -6.19633, 46.0950}, kGamma);
    EXPECT_NEAR(rs.pStar(), 1691.64, 1e-5 * 1691.64);
    EXPECT_NEAR(rs.uStar(), 8.68975, 1e-5 * 8.68975);
    EXPECT_NEAR(rs.rhoStarLeft(), 14.2823, 1e-5 * 14.2823);
    EXPECT_NEAR(rs.rhoStarRight(), 31.0426, 1e-5 * 31.0426);
}

// Two symmetric rarefactions (states (rho, -w, p) | (rho, w, p)): the two-rarefaction formula is exact, and with
// u* = 0 it reads p* = p [1 - (gamma-1) w / (2 c)]^(2 gamma/(gamma-1)) (Toro eq. 4.46).
TEST(ExactRiemann, SymmetricRarefactionsClosedForm) {
    for (const double gamma : {1.4, 5.0 / 3.0, 1.1}) {
        for (const double w : {0.1, 1.0, 2.0}) {
            const double rho = 1.0, p = 0.4, c = std::sqrt(gamma * p / rho);
            const double exact = p * std::pow(1.0 - 0.5 * (gamma - 1.0) * w / c, 2.0 * gamma / (gamma - 1.0));
            const ExactRiemann rs({rho, -w, p}, {rho, w, p}, gamma);
            EXPECT_NEAR(rs.pStar(), exact, 1e-13 * exact) << "gamma = " << gamma << ", w = " << w;
            EXPECT_NEAR(rs.rhoStarLeft(), rho * std::pow(exact / p, 1.0 / gamma), 1e-13) << "gamma = " << gamma;
        }
    }
}

// Random states of moderate ratios, fixed seed: across every shock the mass and momentum fluxes in the shock
// frame agree, and across every rarefaction the Riemann invariant is carried to the star state. The residuals are
// measured against the lab-frame flux magnitudes, the scale of their round-off (worst seen: 1.3e-14).
TEST(ExactRiemann, RandomStatesSatisfyJumpConditions) {
    std::mt19937_64 rng(20240611);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    auto logUniform = [&](double lo, double hi) { return lo * std::pow(hi / lo, unit(rng)); };
    int solved = 0;
    for (int i = 0; i < 2000; ++i) {
        const double gamma = 1.0 + logUniform(0.05, 3.0);
        GasState l{logUniform(1e-3, 1e3), 0.0, logUniform(1e-4, 1e4)};
        GasState r{logUniform(1e-3, 1e3), 0.0, logUniform(1e-4, 1e4)};
        const double crit = 2.0 * (std::sqrt(gamma * l.p / l.rho) + std::sqrt(gamma * r.p / r.rho)) / (gamma - 1.0);
        const double du = crit * (2.0 * unit(rng) - 1.5); // from strong compression to 1/2 of the vacuum limit
        const double shift = crit * (unit(rng) - 0.5);
        l.u = shift - 0.5 * du;
        r.u = shift + 0.5 * du;
        const ExactRiemann rs(l, r, gamma);
        const double p = rs.pStar(), u = rs.uStar();
        auto shock = [&](const GasState& w, double rhoStar, double s) {
            const double a0 = std::abs(w.u) + std::abs(s), a1 = std::abs(u) + std::abs(s);
            const double m0 = w.rho * (w.u - s), m1 = rhoStar * (u - s);
            EXPECT_LE(std::abs(m0 - m1), 1e-13 * (w.rho * a0 + rhoStar * a1)) << "mass, case " << i;
            const double f0 = m0 * (w.u - s) + w.p, f1 = m1 * (u - s) + p;
            EXPECT_LE(std::abs(f0 - f1), 1e-13 * (w.rho * a0 * a0 + w.p + rhoStar * a1 * a1 + p))
                << "momentum, case " << i;
        };
        auto fan = [&](const GasState& w, double rhoStar, double sign) {
            const double c = std::sqrt(gamma * w.p / w.rho), cStar = std::sqrt(gamma * p / rhoStar);
            const double k = 2.0 / (gamma - 1.0);
            EXPECT_LE(std::abs((u + sign * k * cStar) - (w.u + sign * k * c)), 1e-13 * (std::abs(w.u) + k * c))
                << "invariant, case " << i;
        };
        if (rs.leftIsShock())
            shock(l, rs.rhoStarLeft(), rs.leftHeadSpeed());
        else
            fan(l, rs.rhoStarLeft(), +1.0);
        if (rs.rightIsShock())
            shock(r, rs.rhoStarRight(), rs.rightHeadSpeed());
        else
            fan(r, rs.rhoStarRight(), -1.0);
        ++solved;
    }
    EXPECT_EQ(solved, 2000);
}

// The 123 problem is symmetric: the contact stands still and the two star densities are equal.
TEST(ExactRiemann, SymmetricProblemHasStandingContact) {
    const ExactRiemann rs({1.0, -2.0, 0.4}, {1.0, 2.0, 0.4}, kGamma);
    EXPECT_NEAR(rs.uStar(), 0.0, 1e-14);
    EXPECT_TRUE(closeRel(rs.rhoStarLeft(), rs.rhoStarRight(), 1e-13));
    EXPECT_TRUE(closeRel(rs.leftHeadSpeed(), -rs.rightHeadSpeed(), 1e-14));
    EXPECT_TRUE(closeRel(rs.leftTailSpeed(), -rs.rightTailSpeed(), 1e-14));
}

// A shock into gas at zero pressure is a strong shock: rho* = rho_R (gamma+1)/(gamma-1).
TEST(ExactRiemann, ShockIntoZeroPressureGasIsStrong) {
    const ExactRiemann rs({1.0, 0.0, 1.0}, {1.0, 0.0, 0.0}, kGamma);
    EXPECT_TRUE(closeRel(rs.rhoStarRight(), (kGamma + 1.0) / (kGamma - 1.0), 1e-13));
}

// Cold streams (p = 0, u = +-1, rho = 1) colliding: by symmetry u* = 0; the strong-shock density ratio
// (gamma+1)/(gamma-1) = 6 with mass conservation rho (u - s) = rho* (0 - s) gives s = -1/5, and momentum
// rho (u - s)^2 = rho* s^2 + p* gives p* = (gamma+1)/2 rho u^2 = 1.2.
TEST(ExactRiemann, ColdCollisionClosedForm) {
    const ExactRiemann rs({1.0, 1.0, 0.0}, {1.0, -1.0, 0.0}, kGamma);
    EXPECT_NEAR(rs.uStar(), 0.0, 1e-14);
    EXPECT_NEAR(rs.rhoStarLeft(), 6.0, 1e-12);
    EXPECT_NEAR(rs.leftHeadSpeed(), -0.2, 1e-12);
    EXPECT_NEAR(rs.rightHeadSpeed(), 0.2, 1e-12);
    EXPECT_NEAR(rs.pStar(), 1.2, 1e-12);
}

std::string invalidArgumentMessage(GasState l, GasState r, double gamma) {
    try {
        const ExactRiemann rs(l, r, gamma);
    } catch (const std::invalid_argument& e) {
        return e.what();
    }
    return "no exception";
}

TEST(ExactRiemann, RejectsBadInputWithAMessage) {
    const GasState ok{1.0, 0.0, 1.0};
    auto has = [](const std::string& msg, const char* word) { return msg.find(word) != std::string::npos; };

    std::string m = invalidArgumentMessage({0.0, 0.0, 1.0}, ok, kGamma);
    EXPECT_TRUE(has(m, "left") && has(m, "density") && has(m, "> 0")) << m;
    m = invalidArgumentMessage(ok, {-1.0, 0.0, 1.0}, kGamma);
    EXPECT_TRUE(has(m, "right") && has(m, "density") && has(m, "-1")) << m;
    m = invalidArgumentMessage({1.0, 0.0, -0.5}, ok, kGamma);
    EXPECT_TRUE(has(m, "left") && has(m, "pressure") && has(m, ">= 0")) << m;
    m = invalidArgumentMessage(ok, {1.0, 0.0, -1e-300}, kGamma);
    EXPECT_TRUE(has(m, "right") && has(m, "pressure")) << m;
    m = invalidArgumentMessage(ok, ok, 1.0);
    EXPECT_TRUE(has(m, "gamma") && has(m, "> 1")) << m;
    m = invalidArgumentMessage(ok, ok, 0.5);
    EXPECT_TRUE(has(m, "gamma")) << m;
    m = invalidArgumentMessage({1.0, std::nan(""), 1.0}, ok, kGamma);
    EXPECT_TRUE(has(m, "left") && has(m, "velocity")) << m;
    m = invalidArgumentMessage({std::nan(""), 0.0, 1.0}, ok, kGamma);
    EXPECT_TRUE(has(m, "left") && has(m, "density")) << m;
    m = invalidArgumentMessage(ok, {1.0, 0.0, HUGE_VAL}, kGamma);
    EXPECT_TRUE(has(m, "right") && has(m, "pressure")) << m;

    const ExactRiemann rs(ok, ok, kGamma);
    EXPECT_THROW(rs.at(0.0, 0.0), std::invalid_argument);
    EXPECT_THROW(rs.at(0.0, -1.0), std::invalid_argument);
    EXPECT_THROW(rs.sample(std::nan("")), std::invalid_argument);
}

// Pressure positivity condition (Toro 4.40): 2 (c_L + c_R)/(gamma - 1) > u_R - u_L, else vacuum.
TEST(ExactRiemann, VacuumGeneratingStatesThrowDomainError) {
    const double duCrit = 4.0 * std::sqrt(kGamma * 0.4) / (kGamma - 1.0); // for rho = 1, p = 0.4 on both sides
    EXPECT_THROW(ExactRiemann({1.0, -0.6 * duCrit, 0.4}, {1.0, 0.6 * duCrit, 0.4}, kGamma), std::domain_error);
    try {
        const ExactRiemann rs({1.0, -5.0, 0.4}, {1.0, 5.0, 0.4}, kGamma);
        ADD_FAILURE() << "no exception";
    } catch (const std::domain_error& e) {
        EXPECT_NE(std::string(e.what()).find("vacuum"), std::string::npos) << e.what();
    }
    // Just below the critical difference the solution exists, with a tiny positive p*.
    const ExactRiemann nearVacuum({1.0, -0.499 * duCrit, 0.4}, {1.0, 0.499 * duCrit, 0.4}, kGamma);
    EXPECT_GT(nearVacuum.pStar(), 0.0);
    EXPECT_LT(nearVacuum.pStar(), 1e-10);
    // Two cold gases at rest side by side: zero sound speeds, so the condition (a strict inequality) fails.
    EXPECT_THROW(ExactRiemann({1.0, 0.0, 0.0}, {2.0, 0.0, 0.0}, kGamma), std::domain_error);
}

// For gamma close to 1 a rarefaction reaches extreme pressure ratios: with half the critical velocity difference
// the symmetric closed form gives p*/p = 0.5^(2 gamma/(gamma-1)), about 1e-603 for gamma = 1.001, far below the
// smallest double. Such a star state is reported as (numerical) vacuum instead of returning p* = 0.
TEST(ExactRiemann, UnrepresentableStarPressureThrowsDomainError) {
    auto solve = [](double gamma) {
        const double c = std::sqrt(gamma), w = c / (gamma - 1.0); // rho = p = 1, u_R - u_L = crit / 2
        return ExactRiemann({1.0, -w, 1.0}, {1.0, w, 1.0}, gamma);
    };
    EXPECT_NEAR(solve(1.4).pStar(), std::pow(0.5, 7.0), 1e-15);
    try {
        const ExactRiemann rs = solve(1.001);
        ADD_FAILURE() << "no exception, p* = " << rs.pStar();
    } catch (const std::domain_error& e) {
        EXPECT_NE(std::string(e.what()).find("vacuum"), std::string::npos) << e.what();
    }
}

} // namespace
} // namespace sph
