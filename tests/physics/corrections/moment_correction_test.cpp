// The moment method (RKPM, Liu, Jun & Zhang 1995) of order k = 1 and 2 against theory: on a jittered cloud with free
// edges and corners it reproduces every polynomial of degree k and its gradient to round-off, where plain SPH, CSPM
// and the kernel-gradient correction do not; for a smooth field its errors fall at the orders the fit leaves,
// O(h^(k+1)) for the value and O(h^k) for the gradient; a particle whose neighbours cannot carry the fit is a clear
// error; and the results do not depend on the thread count. Johnson & Beissel's (1996) normalised derivatives meet
// their normalisation along each axis and not the cross derivatives (they are CSPM's, bit for bit), Krongauz &
// Belytschko's (1997) pseudo-derivatives every linear gradient, and equal Bonet & Lok's B^-1 where grad S_i = 0.
#include <gtest/gtest.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <utility>

#include "engine/simulation.hpp"

using namespace sph;

namespace {

template <int Dim>
using Point = std::array<double, Dim>;

// A block of n^Dim particles on a lattice of spacing dx from the origin, each coordinate jittered by up to
// +-jitter dx, with h = hFactor dx and unit density; its faces are free edges (the box is unbounded).
template <int Dim>
Particles<Dim> cloud(int n, double dx, double hFactor, double jitter, std::uint64_t seed = 11) {
    std::size_t count = 1;
    for (int d = 0; d < Dim; ++d)
        count *= static_cast<std::size_t>(n);
    Particles<Dim> p(count);
    for (const char* f : {"mass", "smoothing_length", "density", "pressure"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-jitter * dx, jitter * dx);
    for (std::size_t i = 0; i < count; ++i) {
        std::size_t rest = i;
        for (int d = 0; d < Dim; ++d) {
            p.data("position", d)[i] = (double(rest % std::size_t(n)) + 0.5) * dx + u(rng);
            rest /= std::size_t(n);
        }
        p.data("mass")[i] = std::pow(dx, Dim);
        p.data("smoothing_length")[i] = hFactor * dx;
        p.data("density")[i] = 1;
    }
    return p;
}

template <int Dim>
Point<Dim> positionOf(const Particles<Dim>& p, std::size_t i) {
    Point<Dim> x;
    for (int d = 0; d < Dim; ++d)
        x[static_cast<std::size_t>(d)] = p.data("position", d)[i];
    return x;
}

// A field f with its exact gradient, set as the pressure (the moment pass reads it with field = "pressure").
template <int Dim>
struct Field {
    std::function<double(const Point<Dim>&)> f;
    std::function<Point<Dim>(const Point<Dim>&)> grad;
};

struct Errors {
    double value = 0, gradient = 0; // the largest over the particles, relative to the field's scale
};

template <int Dim>
Errors errorsOf(Particles<Dim> p, const Field<Dim>& field, MomentCorrection pass, double scale, double gradScale) {
    for (std::size_t i = 0; i < p.size(); ++i)
        p.data("pressure")[i] = field.f(positionOf(p, i));
    pass.source = MomentField::Pressure;
    SimulationSetup<Dim> s;
    s.particles = std::move(p);
    s.passes = {pass};
    const Simulation<Dim> sim(std::move(s)); // the constructor evaluates the pass
    const auto& out = sim.particles();
    Errors e;
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto x = positionOf(out, i);
        e.value = std::max(e.value, std::abs(out.data("field_estimate")[i] - field.f(x)) / scale);
        const auto g = field.grad(x);
        for (int d = 0; d < Dim; ++d)
            e.gradient = std::max(
                e.gradient, std::abs(out.data("field_gradient", d)[i] - g[static_cast<std::size_t>(d)]) / gradScale);
    }
    return e;
}

MomentCorrection moment(int order) {
    MomentCorrection m;
    m.order = order;
    return m;
}
MomentCorrection mls(int order) {
    MomentCorrection m;
    m.form = MomentForm::Mls;
    m.order = order;
    return m;
}
MomentCorrection reference(MomentForm form) {
    MomentCorrection m;
    m.form = form;
    return m;
}

// f = 0.7 + sum_a c_a x_a on a block of side L = 1: scale 1, gradient scale |c|.
template <int Dim>
Field<Dim> linearField() {
    const double c[3] = {1.3, -0.8, 0.45};
    return {[c](const Point<Dim>& x) {
                double f = 0.7;
                for (int a = 0; a < Dim; ++a)
                    f += c[a] * x[static_cast<std::size_t>(a)];
                return f;
            },
            [c](const Point<Dim>&) {
                Point<Dim> g;
                for (int a = 0; a < Dim; ++a)
                    g[static_cast<std::size_t>(a)] = c[a];
                return g;
            }};
}

// f = linear + sum_ab A_ab x_a x_b with a full symmetric A.
template <int Dim>
Field<Dim> quadraticField() {
    const double A[3][3] = {{0.9, -0.6, 0.3}, {-0.6, -1.1, 0.5}, {0.3, 0.5, 0.7}};
    const auto lin = linearField<Dim>();
    return {[A, lin](const Point<Dim>& x) {
                double f = lin.f(x);
                for (int a = 0; a < Dim; ++a)
                    for (int b = 0; b < Dim; ++b)
                        f += A[a][b] * x[static_cast<std::size_t>(a)] * x[static_cast<std::size_t>(b)];
                return f;
            },
            [A, lin](const Point<Dim>& x) {
                Point<Dim> g = lin.grad(x);
                for (int a = 0; a < Dim; ++a)
                    for (int b = 0; b < Dim; ++b)
                        g[static_cast<std::size_t>(a)] += 2 * A[a][b] * x[static_cast<std::size_t>(b)];
                return g;
            }};
}

// Side L = 1 in every dimension: n particles per axis, jittered by 0.2 dx, h = 1.6 dx (support 3.2 dx: a corner
// keeps an eighth of it, in 3-D about 17 neighbours for the 10 monomials of k = 2).
template <int Dim>
Particles<Dim> testCloud() {
    const int n = Dim == 1 ? 40 : Dim == 2 ? 16 : 7;
    return cloud<Dim>(n, 1.0 / n, 1.6, 0.2);
}

// The tolerance: M_i is solved by LU, whose relative error is about cond(M_i) x 2.2e-16. The reciprocal condition
// numbers (Eigen's estimate) measured on these clouds are at least 1.3e-3 (k = 2, 3-D corner; 5e-3 in 1-D, 1.9e-3 in
// 2-D; k = 1: 4e-2), so round-off is ~2e-13 per solve: measured at most 9e-14 in the gradient, 8e-15 in the value.
// 1e-11 keeps a factor of 100 without hiding a consistency error (the first term a fit misses is 5e-4 or more here).
constexpr double kRoundOff = 1e-11;

template <int Dim>
void expectLinearExact() {
    const auto f = linearField<Dim>();
    const double gradScale = 1.3;
    const auto k1 = errorsOf(testCloud<Dim>(), f, moment(1), 1, gradScale);
    const auto k2 = errorsOf(testCloud<Dim>(), f, moment(2), 1, gradScale);
    const auto sph = errorsOf(testCloud<Dim>(), f, reference(MomentForm::Sph), 1, gradScale);
    const auto cspm = errorsOf(testCloud<Dim>(), f, reference(MomentForm::Cspm), 1, gradScale);
    const auto kernel = errorsOf(testCloud<Dim>(), f, reference(MomentForm::Kernel), 1, gradScale);
    const auto mls1 = errorsOf(testCloud<Dim>(), f, mls(1), 1, gradScale);
    EXPECT_LT(mls1.value, kRoundOff) << Dim << "-D"; // MLSPH: the same fit, the interpolant's full derivative
    EXPECT_LT(mls1.gradient, kRoundOff) << Dim << "-D";
    EXPECT_LT(k1.value, kRoundOff) << Dim << "-D";
    EXPECT_LT(k1.gradient, kRoundOff) << Dim << "-D";
    EXPECT_LT(k2.value, kRoundOff) << Dim << "-D";
    EXPECT_LT(k2.gradient, kRoundOff) << Dim << "-D";
    // Measured (largest relative error of value / gradient, 1-D, 2-D, 3-D): sph 0.36 / 0.59, 0.95 / 0.77, 1.5 / 0.84;
    // cspm 1.6e-2 / 2e-15, 6.2e-2 / 0.50, 0.16 / 0.67; kernel gradient 2e-15, 3e-15, 1.5e-15; k = 1, 2 and mls below
    // 1e-13. Plain SPH loses the missing half of the support at the edges: tens of percent in value and gradient.
    EXPECT_GT(sph.value, 0.1) << Dim << "-D";
    EXPECT_GT(sph.gradient, 0.1) << Dim << "-D";
    // CSPM's value is the Shepard average, only zeroth-order: off by ~ |c| x (the shift of the weighted mean
    // position, ~0.3 h at an edge) ~ 1e-2.
    EXPECT_GT(cspm.value, 3e-3) << Dim << "-D";
    // The kernel-gradient correction's gradient is exact for a linear field too; its value is CSPM's.
    EXPECT_LT(kernel.gradient, kRoundOff) << Dim << "-D";
    if constexpr (Dim > 1) {
        EXPECT_GT(cspm.gradient, 1e-2) << Dim << "-D"; // the off-diagonal moments of the jitter
    }
}

TEST(MomentCorrection, OrderOneReproducesEveryLinearFieldAndItsGradientAtFreeEdgesAndCorners) {
    expectLinearExact<1>();
    expectLinearExact<2>();
    expectLinearExact<3>();
}

template <int Dim>
void expectQuadraticExact() {
    const auto f = quadraticField<Dim>();
    const double gradScale = 3;
    const auto k1 = errorsOf(testCloud<Dim>(), f, moment(1), 1, gradScale);
    const auto k2 = errorsOf(testCloud<Dim>(), f, moment(2), 1, gradScale);
    const auto kernel = errorsOf(testCloud<Dim>(), f, reference(MomentForm::Kernel), 1, gradScale);
    const auto mls1 = errorsOf(testCloud<Dim>(), f, mls(1), 1, gradScale);
    const auto mls2 = errorsOf(testCloud<Dim>(), f, mls(2), 1, gradScale);
    EXPECT_LT(k2.value, kRoundOff) << Dim << "-D";
    EXPECT_LT(k2.gradient, kRoundOff) << Dim << "-D";
    EXPECT_LT(mls2.value, kRoundOff) << Dim << "-D";
    EXPECT_LT(mls2.gradient, kRoundOff) << Dim << "-D";
    EXPECT_GT(mls1.gradient, 1e-3) << Dim << "-D";
    // Measured (1-D, 2-D, 3-D): k = 1 value 5.6e-4, 5.0e-3, 3.3e-2, gradient 1.2e-2, 5.1e-2, 0.13 (mls 1.1e-2, 4.4e-2,
    // 0.10), kernel gradient 1.2e-2, 5.1e-2, 0.13; k = 2 and mls k = 2 below 1e-13.
    // The linear fit misses the curvature: O(A h^2) in the value, O(A h) in the gradient at an edge.
    EXPECT_GT(k1.value, 1e-4) << Dim << "-D";
    EXPECT_GT(k1.gradient, 1e-3) << Dim << "-D";
    EXPECT_GT(kernel.gradient, 1e-3) << Dim << "-D";
}

// The pass's output on a cloud carrying the field as its pressure.
template <int Dim>
Particles<Dim> estimatesOf(Particles<Dim> p, const Field<Dim>& field, MomentCorrection pass) {
    for (std::size_t i = 0; i < p.size(); ++i)
        p.data("pressure")[i] = field.f(positionOf(p, i));
    pass.source = MomentField::Pressure;
    SimulationSetup<Dim> s;
    s.particles = std::move(p);
    s.passes = {pass};
    const Simulation<Dim> sim(std::move(s));
    return sim.particles();
}

// f = x_a: its gradient is the unit vector e_a.
template <int Dim>
Field<Dim> axisField(int a) {
    return {[a](const Point<Dim>& x) { return x[static_cast<std::size_t>(a)]; },
            [a](const Point<Dim>&) {
                Point<Dim> g{};
                g[static_cast<std::size_t>(a)] = 1;
                return g;
            }};
}

template <int Dim>
void expectJohnsonBeisselNormalisation() {
    double own = 0, cross = 0; // the largest |d_a x_a - 1| and |d_b x_a| (b != a) over particles and axes
    for (int a = 0; a < Dim; ++a) {
        const auto jb = estimatesOf(testCloud<Dim>(), axisField<Dim>(a), reference(MomentForm::JohnsonBeissel));
        const auto cspm = estimatesOf(testCloud<Dim>(), axisField<Dim>(a), reference(MomentForm::Cspm));
        const auto sph = estimatesOf(testCloud<Dim>(), axisField<Dim>(a), reference(MomentForm::Sph));
        for (std::size_t i = 0; i < jb.size(); ++i) {
            // sum_j V_j (x_j - x_i)^a d_a W~_ij = 1: the derivative of x_a along a is exact by construction
            own = std::max(own, std::abs(jb.data("field_gradient", a)[i] - 1));
            for (int b = 0; b < Dim; ++b) {
                if (b != a) cross = std::max(cross, std::abs(jb.data("field_gradient", b)[i]));
                ASSERT_EQ(jb.data("field_gradient", b)[i], cspm.data("field_gradient", b)[i]) << Dim << "-D " << i;
            }
            ASSERT_EQ(jb.data("field_estimate")[i], sph.data("field_estimate")[i]) << Dim << "-D " << i;
        }
    }
    EXPECT_LT(own, kRoundOff) << Dim << "-D";
    // Measured (2-D, 3-D): 0.50, 0.51 (the normalisation itself: 4e-16): B_i^ba / B_i^bb, the cross moment of the
    // jitter and of a truncated support (at a corner the neighbours lie in one quadrant), which the scalar
    // normalisation leaves.
    if constexpr (Dim > 1) {
        EXPECT_GT(cross, 0.1) << Dim << "-D";
    }
    const auto linear = errorsOf(testCloud<Dim>(), linearField<Dim>(), reference(MomentForm::JohnsonBeissel), 1, 1.3);
    if constexpr (Dim == 1) {
        EXPECT_LT(linear.gradient, kRoundOff); // one axis, no cross derivative: every linear field
    } else {
        EXPECT_GT(linear.gradient, 1e-2) << Dim << "-D"; // a general linear field is not: measured 0.50, 0.67
    }
}

TEST(MomentCorrection, JohnsonBeisselNormalisesEachAxisExactlyButNotTheCrossDerivatives) {
    expectJohnsonBeisselNormalisation<1>();
    expectJohnsonBeisselNormalisation<2>();
    expectJohnsonBeisselNormalisation<3>();
}

template <int Dim>
void expectKrongauzBelytschkoConsistent() {
    const auto kb = reference(MomentForm::KrongauzBelytschko);
    const auto linear = errorsOf(testCloud<Dim>(), linearField<Dim>(), kb, 1, 1.3);
    const auto quadratic = errorsOf(testCloud<Dim>(), quadraticField<Dim>(), kb, 1, 3);
    const auto shepard = errorsOf(testCloud<Dim>(), linearField<Dim>(), reference(MomentForm::Kernel), 1, 1.3);
    EXPECT_LT(linear.gradient, kRoundOff) << Dim << "-D";  // sum_j G_j = 0 and sum_j G_j x_j^T = I
    EXPECT_EQ(linear.value, shepard.value) << Dim << "-D"; // the value is the Shepard average, only zeroth order
    EXPECT_GT(linear.value, 3e-3) << Dim << "-D";
    // Measured (1-D, 2-D, 3-D): linear gradient 4.6e-15, 8.8e-15, 1.1e-14; value 1.6e-2, 6.2e-2, 0.16; a quadratic
    // field's gradient 1.3e-2, 5.3e-2, 0.14 (the kernel-gradient correction's: 1.2e-2, 5.1e-2, 0.13).
    EXPECT_GT(quadratic.gradient, 1e-3) << Dim << "-D"; // first-order consistent only
}

// Where grad S_i = 0 (a particle of a regular lattice whose support is whole), A_i = B_i and the pseudo-derivative
// is Bonet & Lok's B_i^-1 to round-off; at the edges grad S_i != 0 and the two differ on a curved field.
template <int Dim>
void expectKrongauzBelytschkoIsBonetLokWhereGradSVanishes() {
    const int n = Dim == 1 ? 40 : Dim == 2 ? 16 : 9;
    const double dx = 1.0 / n, support = 2 * 1.6 * dx;
    const auto lattice = cloud<Dim>(n, dx, 1.6, 0.0);
    const auto kb = estimatesOf(lattice, quadraticField<Dim>(), reference(MomentForm::KrongauzBelytschko));
    const auto bl = estimatesOf(lattice, quadraticField<Dim>(), reference(MomentForm::Kernel));
    double inside = 0, edge = 0;
    int interior = 0;
    for (std::size_t i = 0; i < kb.size(); ++i) {
        const auto x = positionOf(kb, i);
        bool whole = true;
        for (double c : x)
            whole = whole && c > support && c < 1 - support;
        if (whole) ++interior;
        double& worst = whole ? inside : edge;
        for (int d = 0; d < Dim; ++d)
            worst = std::max(worst, std::abs(kb.data("field_gradient", d)[i] - bl.data("field_gradient", d)[i]));
    }
    ASSERT_GT(interior, 0) << Dim << "-D";
    EXPECT_LT(inside, kRoundOff) << Dim << "-D";
    // Measured (1-D, 2-D, 3-D): 0 inside (34, 100, 27 particles); 2.9e-3, 5.0e-2, 0.12 at the edges.
    EXPECT_GT(edge, 1e-3) << Dim << "-D";
}

TEST(MomentCorrection, KrongauzBelytschkoReproducesEveryLinearGradientAndIsBonetLokWhereGradSIsZero) {
    expectKrongauzBelytschkoConsistent<1>();
    expectKrongauzBelytschkoConsistent<2>();
    expectKrongauzBelytschkoConsistent<3>();
    expectKrongauzBelytschkoIsBonetLokWhereGradSVanishes<1>();
    expectKrongauzBelytschkoIsBonetLokWhereGradSVanishes<2>();
    expectKrongauzBelytschkoIsBonetLokWhereGradSVanishes<3>();
}

TEST(MomentCorrection, OrderTwoReproducesEveryQuadraticFieldAndItsGradientWhereOrderOneDoesNot) {
    expectQuadraticExact<1>();
    expectQuadraticExact<2>();
    expectQuadraticExact<3>();
}

// A smooth field that no polynomial fits: the error of the degree-k fit is the first term it misses.
Field<2> waveField() {
    return {[](const Point<2>& x) { return std::sin(2.0 * x[0] + 1.3 * x[1] + 0.4); },
            [](const Point<2>& x) {
                const double c = std::cos(2.0 * x[0] + 1.3 * x[1] + 0.4);
                return Point<2>{2.0 * c, 1.3 * c};
            }};
}

// The measured order between the coarsest and the finest of n = 10, 20, 40 particles across the unit square, at the
// same h / dx and jitter, edges and corners included (the largest error is at a corner).
std::pair<double, double> measuredOrders(const MomentCorrection& pass, double hFactor) {
    Errors coarse, fine;
    for (int n : {10, 40}) {
        const auto e = errorsOf(cloud<2>(n, 1.0 / n, hFactor, 0.2), waveField(), pass, 1, 2.4);
        (n == 10 ? coarse : fine) = e;
    }
    return {std::log2(coarse.value / fine.value) / 2, std::log2(coarse.gradient / fine.gradient) / 2};
}

TEST(MomentCorrection, ErrorsOfASmoothFieldFallAtTheOrderOfTheFit) {
    const auto [v1, g1] = measuredOrders(moment(1), 1.6);
    const auto [v2, g2] = measuredOrders(moment(2), 1.6);
    const auto [mv1, mg1] = measuredOrders(mls(1), 1.6);
    const auto [mv2, mg2] = measuredOrders(mls(2), 1.6);
    // Measured: k = 1 value 1.90, gradient 0.90; k = 2 value 3.12, gradient 2.01; mls gradient 0.88 (k = 1), 2.17 (k =
    // 2).
    EXPECT_EQ(mv1, v1); // the same fit, the same value
    EXPECT_EQ(mv2, v2);
    EXPECT_NEAR(mg1, 1.0, 0.3);
    EXPECT_NEAR(mg2, 2.0, 0.3);
    EXPECT_NEAR(v1, 2.0, 0.3); // value O(h^(k+1))
    EXPECT_NEAR(g1, 1.0, 0.3); // gradient O(h^k)
    EXPECT_NEAR(v2, 3.0, 0.4);
    EXPECT_NEAR(g2, 2.0, 0.3);
}

TEST(MomentCorrection, ASingularNeighbourhoodIsAClearError) {
    Particles<2> p(5);
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    for (std::size_t i = 0; i < 5; ++i) { // one column: every neighbour on the line x = 0
        p.data("position", 1)[i] = 0.02 * double(i);
        p.data("mass")[i] = 4e-4;
        p.data("smoothing_length")[i] = 0.026;
        p.data("density")[i] = 1;
    }
    for (int order : {1, 2}) {
        SimulationSetup<2> s;
        s.particles = p;
        s.passes = {moment(order)};
        try {
            Simulation<2> sim(std::move(s));
            FAIL() << "expected InvalidState for order " << order;
        } catch (const InvalidState& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("moment_correction: particle id"), std::string::npos) << what;
            EXPECT_NE(what.find("moment matrix"), std::string::npos) << what;
            EXPECT_NE(what.find("raise the smoothing length"), std::string::npos) << what;
        }
    }
    for (MomentForm form : {MomentForm::JohnsonBeissel, MomentForm::KrongauzBelytschko}) {
        SimulationSetup<2> s;
        s.particles = p;
        s.passes = {reference(form)};
        try {
            Simulation<2> sim(std::move(s));
            FAIL() << "expected InvalidState for " << reference(form).describe();
        } catch (const InvalidState& e) {
            const std::string what = e.what();
            EXPECT_NE(what.find("moment_correction: particle id"), std::string::npos) << what;
            EXPECT_NE(what.find("do not span 2-D space"), std::string::npos) << what;
            EXPECT_NE(what.find("raise the smoothing length"), std::string::npos) << what;
        }
    }
}

TEST(MomentCorrection, OneAndTwoThreadsGiveTheSameBits) {
    const int saved = omp_get_max_threads();
    auto runWith = [](int threads, MomentCorrection m) {
        omp_set_num_threads(threads);
        SimulationSetup<2> s;
        s.particles = cloud<2>(40, 1.0 / 40, 1.6, 0.2);
        for (std::size_t i = 0; i < s.particles.size(); ++i)
            s.particles.data("pressure")[i] = waveField().f(positionOf(s.particles, i));
        m.source = MomentField::Pressure;
        s.passes = {m};
        s.serialBelowPairs = 0; // every thread, however small the cloud
        const Simulation<2> sim(std::move(s));
        return sim.particles();
    };
    for (const MomentCorrection& m :
         {moment(2), mls(2), reference(MomentForm::JohnsonBeissel), reference(MomentForm::KrongauzBelytschko)}) {
        const auto a = runWith(1, m), b = runWith(2, m);
        for (const auto& [name, c] :
             {std::pair{"field_estimate", 0}, std::pair{"field_gradient", 0}, std::pair{"field_gradient", 1}}) {
            const auto x = a.component(name, c), y = b.component(name, c);
            ASSERT_EQ(x.size(), y.size());
            for (std::size_t i = 0; i < x.size(); ++i)
                ASSERT_EQ(x[i], y[i]) << m.describe() << ": " << name << "[" << c << "] of particle " << i;
        }
    }
    omp_set_num_threads(saved);
}

// field = "velocity_y" reads the velocity's second component (a linear flow: exact), and a component the scene
// does not have is refused by name.
TEST(MomentCorrection, ReadsTheVelocityComponentItIsGiven) {
    SimulationSetup<2> s;
    s.particles = cloud<2>(12, 1.0 / 12, 1.6, 0.2);
    for (std::size_t i = 0; i < s.particles.size(); ++i) {
        const auto x = positionOf(s.particles, i);
        s.particles.data("velocity", 0)[i] = 5.0; // not the field asked for
        s.particles.data("velocity", 1)[i] = 0.3 - 0.9 * x[0] + 0.4 * x[1];
    }
    MomentCorrection m = moment(1);
    m.source = MomentField::VelocityY;
    s.passes = {m};
    const Simulation<2> sim(s);
    const auto& out = sim.particles();
    for (std::size_t i = 0; i < out.size(); ++i) {
        const auto x = positionOf(out, i);
        ASSERT_NEAR(out.data("field_estimate")[i], 0.3 - 0.9 * x[0] + 0.4 * x[1], kRoundOff) << i;
        ASSERT_NEAR(out.data("field_gradient", 0)[i], -0.9, kRoundOff) << i;
        ASSERT_NEAR(out.data("field_gradient", 1)[i], 0.4, kRoundOff) << i;
    }
    m.source = MomentField::VelocityZ;
    s.passes = {m};
    try {
        Simulation<2> bad(std::move(s));
        FAIL() << "expected InvalidArgument";
    } catch (const InvalidArgument& e) {
        const std::string what = e.what();
        EXPECT_NE(what.find("velocity_z"), std::string::npos) << what;
        EXPECT_NE(what.find("use velocity_x or velocity_y"), std::string::npos) << what;
    }
}

} // namespace
