// The physics passes run by hand on a PassContext (a particle store, a full neighbour list from the brute-force
// AllPairs search with support radius kappa h_i, and a box), checked against physics invariants rather than golden
// numbers (Liu & Liu 2003, ch. 4):
//   - summation density of a lattice = m / dx^d times the lattice kernel sum (eq. 4.26);
//   - normalised density (Randles & Libersky 1996, eq. 4.27) restores a uniform density at free edges;
//   - continuity density (eq. 4.31, 4.34): zero for a translation, -rho div v times the first-moment lattice sum of
//     the kernel gradient for a linear field;
//   - equations of state: formulas, c^2 = dp/drho (isentropic), validation;
//   - momentum (eq. 4.42-4.45, 4.66): zero force under uniform pressure, sum_i m_i a_i = M g to round-off;
//   - artificial viscosity and heat: signs, sum_i m_i H_i = 0, heat flows from hot to cold;
//   - momentum + energy: sum_i m_i (v_i . a_i + de_i/dt) = 0 (semi-discrete energy conservation);
//   - strain rate (eq. 4.51) of a linear shear; zero for a uniform flow, free edges included;
//   - smoothing length (eq. 4.79-4.80): h rho^(1/d) invariant, dh/dt = -(h / (d rho)) drho/dt.
// (One file of ~1,150 lines on purpose: every section runs on the lattice and random-state fixtures below and is held
// to the one round-off budget derived next; split, each part would repeat both.)
//
// Round-off budget used throughout (eps = 2.2e-16, the double machine epsilon): coordinates up to L = n dx are rounded
// to eps L, so a pair displacement x_i - x_j, and hence W_ij and grad W_ij, carries a relative error of ~3 eps L/h; a
// row sums N such terms. The product N L/h is largest for the 3-D quintic / Gaussian lattices (N ~ 250, L/h ~ 8; in
// 1-D N ~ 8 with L/h ~ 31): the worst case, all errors aligned, is N 3 eps L/h ~ 1.3e-12; the errors are independent,
// so the expected error is sqrt(N) 3 eps L/h ~ 1e-13 (measured: 1e-15 to 2e-15). Where a check below says "1e-12
// (round-off)", this is the budget: 10x the expected error, and at least 1e4x below any physical effect being tested
// (the smallest lattice-sum deviation is 2.9e-5).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <string>
#include <type_traits>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "kernels/kernel.hpp"
#include "physics/common/artificial_viscosity.hpp"
#include "physics/common/density.hpp"
#include "physics/common/energy.hpp"
#include "physics/common/equation_of_state.hpp"
#include "physics/common/momentum.hpp"
#include "physics/common/smoothing_length.hpp"
#include "physics/common/strain_rate.hpp"
#include "physics/corrections/gradient_correction.hpp"
#include "physics/pass_context.hpp"
#include "physics/water/eulerian.hpp"
#include "search/neighbour_search.hpp"

using namespace sph;

namespace {

constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kRoundOff = 1e-12; // see the budget in the file header

constexpr std::array<HSymmetrisation, 5> kAllHSym{HSymmetrisation::ArithmeticMean, HSymmetrisation::HarmonicMean,
                                                  HSymmetrisation::Min, HSymmetrisation::Max,
                                                  HSymmetrisation::AveragedKernel};
constexpr std::array<const char*, 5> kHSymNames{"arithmetic", "harmonic", "min", "max", "averaged_kernel"};

double kappaOf(KernelType type) {
    return visitKernel<1>(type, [](auto k) { return decltype(k)::kappa; });
}

/// A particle store with its box and neighbour list: everything a PassContext refers to.
template <int Dim>
struct Scene {
    Particles<Dim> p;
    Box<Dim> box = Box<Dim>::unbounded();
    KernelType kernel = KernelType::CubicSpline;
    HSymmetrisation hsym = HSymmetrisation::ArithmeticMean;
    NeighbourList list;
    std::vector<std::array<int, Dim>> site; // lattice coordinates of each particle (before jitter)

    /// Registers exactly the fields the passes declare: a pass that reads an undeclared field would throw.
    template <class... Passes>
    void declare(const Passes&... passes) {
        (addFields(passes.fields()), ...);
    }
    void addFields(const std::vector<FieldUse>& uses) {
        for (const auto& u : uses)
            p.addField(u.name, u.kind);
    }
    double* f(std::string_view name, int c = 0) { return p.data(name, c); }

    /// Full list by the brute-force reference search (pair rule |x_ij| < kappa max(h_i, h_j)).
    void findNeighbours() {
        const double kappa = kappaOf(kernel);
        const double* h = p.data(field::smoothing_length);
        std::vector<double> radius(p.size());
        for (std::size_t i = 0; i < p.size(); ++i)
            radius[i] = kappa * h[i];
        NeighbourSearch<Dim> search(SearchType::AllPairs);
        search.build(PointSet<Dim, double>::of(p, radius), box);
        search.neighbours(list, ListKind::Full);
    }
    std::size_t maxRow() const {
        std::size_t m = 0;
        for (std::size_t i = 0; i < list.particleCount(); ++i)
            m = std::max(m, list.count(i));
        return m;
    }
    template <class Pass>
    void run(const Pass& pass) {
        pass.run(PassContext<Dim, double>{p, list, box, kernel, hsym});
    }
};

/// Particles at (k + 1/2) dx, k = 0..n_a - 1 on each axis (axis 0 fastest), moved by up to jitter * dx per axis;
/// box [0, n_a dx] per axis, periodic where flagged (positions wrapped there).
template <int Dim>
Scene<Dim> lattice(std::array<int, Dim> n, double dx, std::array<bool, Dim> periodic, double jitter = 0.0,
                   std::uint64_t seed = 1) {
    Scene<Dim> s;
    std::array<double, Dim> lo{}, hi{};
    std::size_t count = 1;
    for (int d = 0; d < Dim; ++d) {
        hi[d] = n[d] * dx;
        count *= static_cast<std::size_t>(n[d]);
    }
    s.box = Box<Dim>::make(lo, hi, periodic);
    s.p = Particles<Dim>(count);
    s.site.resize(count);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    auto x = s.p.positions();
    for (std::size_t i = 0; i < count; ++i) {
        std::size_t rest = i;
        for (int d = 0; d < Dim; ++d) {
            const int k = static_cast<int>(rest % static_cast<std::size_t>(n[d]));
            rest /= static_cast<std::size_t>(n[d]);
            s.site[i][d] = k;
            x[d][i] = s.box.wrap((k + 0.5) * dx + (jitter > 0 ? jitter * dx * u(rng) : 0.0), d);
        }
    }
    return s;
}

template <int Dim>
std::array<int, Dim> filled(int n) {
    std::array<int, Dim> a;
    a.fill(n);
    return a;
}
template <int Dim>
std::array<bool, Dim> allAxes(bool value) {
    std::array<bool, Dim> a;
    a.fill(value);
    return a;
}

/// True when particle i's whole support (reach lattice sites each way) lies inside the lattice on every free axis.
template <int Dim>
bool interior(const Scene<Dim>& s, std::size_t i, std::type_identity_t<std::array<int, Dim>> n, int reach) {
    for (int d = 0; d < Dim; ++d)
        if (!s.box.periodic[d] && (s.site[i][d] < reach || s.site[i][d] > n[d] - 1 - reach)) return false;
    return true;
}

/// Lattice sums of the kernel over the infinite lattice dx Z^d (origin included), evaluated directly from the kernel
/// (independently of the search and the pair loop), accumulated in long double:
///   S = dx^d sum_k W(|k| dx, h)                        (-> integral of W = 1)
///   G = -(dx^d / d) sum_k |k| dx W'(|k| dx, h)        (-> -(1/d) integral of r W' dV = integral of W = 1)
/// G is the lattice form of the identity  -integral x^a dW/dx^b dV = delta^ab,  which is what makes the SPH gradient
/// of a linear field exact in the continuum; on the lattice the cubic symmetry gives sum x^a x^b f(r) = delta^ab/d
/// sum r^2 f(r), so every gradient of a linear field picks up the same factor G.
struct LatticeSums {
    double s, g;
};
template <int Dim>
LatticeSums latticeSums(KernelType type, double h, double dx) {
    return visitKernel<Dim>(type, [&](auto kernel) {
        using K = decltype(kernel);
        const int reach = static_cast<int>(std::ceil(K::kappa * h / dx));
        long double sw = 0, sg = 0;
        std::array<int, Dim> k;
        k.fill(-reach);
        while (true) {
            long double k2 = 0;
            for (int d = 0; d < Dim; ++d)
                k2 += static_cast<long double>(k[d]) * k[d];
            const double r = dx * std::sqrt(static_cast<double>(k2));
            sw += K::W(r, h);
            sg += static_cast<long double>(r) * K::dWdr(r, h);
            int d = 0;
            while (d < Dim && ++k[d] > reach)
                k[d++] = -reach;
            if (d == Dim) break;
        }
        const long double vol = std::pow(static_cast<long double>(dx), Dim);
        return LatticeSums{static_cast<double>(vol * sw), static_cast<double>(-vol * sg / Dim)};
    });
}

int reachOf(KernelType type, double h, double dx) {
    return static_cast<int>(std::ceil(kappaOf(type) * h / dx));
}

/// Jittered periodic lattice on the unit cube with random masses, smoothing lengths (h in [1.1, 1.5] dx), densities,
/// pressures, sound speeds, velocities (|v_a| <= 0.3 c), internal energies and strain rates: every field the force
/// and energy passes read, all independent, so no symmetry of the state can hide a broken pair antisymmetry.
template <int Dim>
Scene<Dim> randomState(int n, KernelType kernel, std::uint64_t seed) {
    const double dx = 1.0 / n;
    Scene<Dim> s = lattice<Dim>(filled<Dim>(n), dx, allAxes<Dim>(true), 0.3, seed);
    s.kernel = kernel;
    Momentum m;
    m.artificialViscosity = ArtificialViscosity{};
    m.viscosity = 1;
    Energy e;
    e.artificialViscosity = ArtificialViscosity{};
    e.artificialHeat = ArtificialHeat{};
    e.viscosity = 1;
    s.declare(m, e, ContinuityDensity{}, StrainRate{});
    std::mt19937_64 rng(seed + 1000);
    auto u = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
    const double vol = std::pow(dx, Dim);
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        s.f(field::mass)[i] = u(0.5, 1.5) * vol;
        s.f(field::smoothing_length)[i] = u(1.1, 1.5) * dx;
        s.f(field::density)[i] = u(0.8, 1.2);
        s.f(field::pressure)[i] = u(0.5, 1.5);
        s.f(field::sound_speed)[i] = u(0.8, 1.2);
        s.f(field::internal_energy)[i] = u(1.0, 2.0);
        for (int d = 0; d < Dim; ++d)
            s.f(field::velocity, d)[i] = u(-0.3, 0.3);
        for (int k = 0; k < Dim * Dim; ++k)
            s.f(field::strain_rate, k)[i] = u(-1.0, 1.0);
    }
    s.findNeighbours();
    return s;
}

} // namespace

// ---- 1. Summation density on a periodic lattice -------------------------------------------------------------------

// rho_i = sum_j m W_ij with m = rho0 dx^d on a periodic lattice is rho0 S, S the lattice kernel sum (computed
// independently from the kernel). S differs from 1 by 1e-5..3e-2 (aliasing, see the kernel tests), so matching rho0 S
// to 1e-12 (round-off) rather than rho0 shows the pass sums exactly the lattice, self term included. Every particle
// of a periodic lattice sees the same neighbourhood, so the spread across particles is round-off too.
template <int Dim>
void checkSummationDensityOnPeriodicLattice(int n) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0, vol = std::pow(dx, Dim);
    for (KernelType kernel :
         {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2, KernelType::Gaussian}) {
        Scene<Dim> s = lattice<Dim>(filled<Dim>(n), dx, allAxes<Dim>(true));
        s.kernel = kernel;
        s.declare(SummationDensity{});
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            s.f(field::mass)[i] = rho0 * vol;
            s.f(field::smoothing_length)[i] = h;
        }
        s.findNeighbours();
        s.run(SummationDensity{});
        const double expected = rho0 * vol / vol * latticeSums<Dim>(kernel, h, dx).s;
        const double* rho = s.f(field::density);
        double worst = 0, lo = rho[0], hi = rho[0];
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            worst = std::max(worst, std::abs(rho[i] - expected) / expected);
            lo = std::min(lo, rho[i]);
            hi = std::max(hi, rho[i]);
        }
        std::printf("summation density %dD %-14s: S - 1 = %+.3e, max |rho/(rho0 S) - 1| = %.1e, spread %.1e\n", Dim,
                    std::string(kernelName(kernel)).c_str(), expected / rho0 - 1, worst, (hi - lo) / expected);
        EXPECT_LT(worst, kRoundOff) << kernelName(kernel);
        EXPECT_LT((hi - lo) / expected, kRoundOff) << kernelName(kernel);
        EXPECT_GT(std::abs(expected / rho0 - 1), 100 * kRoundOff) << "the lattice sum must be distinguishable from 1";
    }
}

TEST(SummationDensityPass, PeriodicLatticeIsMassOverVolumeTimesLatticeSum) {
    checkSummationDensityOnPeriodicLattice<1>(16);
    checkSummationDensityOnPeriodicLattice<2>(12);
    checkSummationDensityOnPeriodicLattice<3>(10); // kappa h = 3.9 dx < L/2 = 5 dx for the quintic and Gaussian
}

// ---- 2. Normalised density at free edges ------------------------------------------------------------------------

// With a uniform initial density rho0, rho_i = sum m_j W_ij / sum (m_j / rho0) W_ij = rho0 for any positions, masses
// and h: the kernel deficiency at a free edge cancels between numerator and denominator (measured <= 1.1e-15, i.e.
// <= 5 eps). Round-off: each sum of
// N + 1 positive terms (N the row length, self term included) has relative error <= N eps, the two divisions m/rho
// and num/den add 2 eps: tolerance (2 N + 4) eps relative (~1e-14 for N ~ 20, ~1e-13 worst case in 3-D).
// The plain summation density at the edge particle (mid-face) sees half a kernel: 0.68-0.92 of the bulk value in the
// kernel tests, measured here 0.71-0.79 at h = 1.3 dx, so < 0.95 rho0; the bulk particle is rho0 S as in test 1.
template <int Dim>
void checkNormalisedDensityAtFreeEdges(int n) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0, vol = std::pow(dx, Dim);
    for (KernelType kernel : {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2}) {
        Scene<Dim> s = lattice<Dim>(filled<Dim>(n), dx, allAxes<Dim>(false));
        s.kernel = kernel;
        s.declare(NormalisedDensity{}, SummationDensity{});
        std::size_t edge = 0, bulk = 0;
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            s.f(field::mass)[i] = rho0 * vol;
            s.f(field::smoothing_length)[i] = h;
            s.f(field::density)[i] = rho0;
            bool isEdge = s.site[i][Dim - 1] == 0, isBulk = true;
            for (int d = 0; d < Dim; ++d) {
                isBulk = isBulk && s.site[i][d] == n / 2;
                if (d < Dim - 1) isEdge = isEdge && s.site[i][d] == n / 2;
            }
            if (isEdge) edge = i;
            if (isBulk) bulk = i;
        }
        ASSERT_TRUE(interior(s, bulk, filled<Dim>(n), reachOf(kernel, h, dx)));
        s.findNeighbours();
        const double tol = (2.0 * static_cast<double>(s.maxRow()) + 4.0) * kEps;
        s.run(NormalisedDensity{});
        const double* rho = s.f(field::density);
        double worst = 0;
        for (std::size_t i = 0; i < s.p.size(); ++i)
            worst = std::max(worst, std::abs(rho[i] / rho0 - 1));
        EXPECT_LE(worst, tol) << kernelName(kernel);
        const double normalisedEdge = rho[edge];

        s.run(SummationDensity{});
        const double S = latticeSums<Dim>(kernel, h, dx).s;
        std::printf("normalised density %dD %-14s: max |rho/rho0 - 1| = %.1e (tol %.1e); summation: edge %.4f rho0, "
                    "bulk %.6f rho0\n",
                    Dim, std::string(kernelName(kernel)).c_str(), worst, tol, rho[edge] / rho0, rho[bulk] / rho0);
        EXPECT_NEAR(normalisedEdge, rho0, tol * rho0);
        EXPECT_LT(rho[edge], 0.95 * rho0) << kernelName(kernel) << ": the plain sum is deficient at a free edge";
        EXPECT_NEAR(rho[bulk], rho0 * S, kRoundOff * rho0) << kernelName(kernel);
    }
}

TEST(NormalisedDensityPass, RestoresUniformDensityAtFreeEdgesWhereSummationIsDeficient) {
    checkNormalisedDensityAtFreeEdges<1>(20);
    checkNormalisedDensityAtFreeEdges<2>(12);
    checkNormalisedDensityAtFreeEdges<3>(9); // the centre site 4 has the quintic's 4 sites on either side
}

// The same identity for a jittered lattice with random masses and smoothing lengths, every h rule: the ratio does not
// depend on the kernel weights at all when rho_j = rho0. Tolerance (2 N + 4) eps as above.
TEST(NormalisedDensityPass, ReproducesUniformDensityForAnyPositionsMassesAndSmoothingLengths) {
    const double rho0 = 1.7;
    Scene<2> s = randomState<2>(16, KernelType::WendlandC4, 7);
    s.box.periodic = {false, false}; // free edges: the state's random fields stay, the pairs across the box go
    s.findNeighbours();
    const double tol = (2.0 * static_cast<double>(s.maxRow()) + 4.0) * kEps;
    for (std::size_t k = 0; k < kAllHSym.size(); ++k) {
        s.hsym = kAllHSym[k];
        for (std::size_t i = 0; i < s.p.size(); ++i)
            s.f(field::density)[i] = rho0;
        s.run(NormalisedDensity{});
        for (std::size_t i = 0; i < s.p.size(); ++i)
            ASSERT_NEAR(s.f(field::density)[i], rho0, tol * rho0) << kHSymNames[k] << ", particle " << i;
    }
}

// ---- 3. Continuity density -------------------------------------------------------------------------------------

// A uniform translation has v_ij = 0 exactly for every pair, so both forms give exactly 0 (not merely round-off),
// at free edges and for random masses, densities and h too.
template <int Dim>
void checkTranslationGivesNoDensityChange() {
    Scene<Dim> s = randomState<Dim>(8, KernelType::CubicSpline, 3);
    s.box.periodic = allAxes<Dim>(false);
    s.findNeighbours();
    for (std::size_t i = 0; i < s.p.size(); ++i)
        for (int d = 0; d < Dim; ++d)
            s.f(field::velocity, d)[i] = 0.37 - 0.11 * d;
    for (ContinuityForm form : {ContinuityForm::Mass, ContinuityForm::RhoWeighted}) {
        ContinuityDensity pass;
        pass.form = form;
        s.run(pass);
        for (std::size_t i = 0; i < s.p.size(); ++i)
            ASSERT_EQ(s.f(field::density_rate)[i], 0.0) << "particle " << i;
    }
}

TEST(ContinuityDensityPass, UniformTranslationGivesExactlyZeroRate) {
    checkTranslationGivesNoDensityChange<1>();
    checkTranslationGivesNoDensityChange<2>();
    checkTranslationGivesNoDensityChange<3>();
}

// Poisson prediction of G - 1 for the 1-D cubic spline (the M4 B-spline, W^(k) = sinc^4(k h / 2)): the lattice sum
// dx sum_j g(x_j) of g = -x dW/dx is sum_n g^(2 pi n / dx), g^(k) = d/dk (k W^(k)) = F(u) with u = k h / 2,
// F(u) = d/du (sin^4 u / u^3) = 4 sin^3 u cos u / u^3 - 3 sin^4 u / u^4, so G - 1 = 2 sum_{n >= 1} F(pi n h / dx).
// |F| <= 7 / u^3, so the remainder after nMax terms is below 7 / (pi h/dx)^3 / nMax^2.
double cubicSplineGradientAliasing1D(double hOverDx, int nMax, double& remainder) {
    double sum = 0;
    for (int n = nMax; n >= 1; --n) { // smallest terms first
        const double u = std::numbers::pi * n * hOverDx, s = std::sin(u), c = std::cos(u);
        sum += 4 * s * s * s * c / (u * u * u) - 3 * s * s * s * s / (u * u * u * u);
    }
    remainder = 7.0 / std::pow(std::numbers::pi * hOverDx, 3) / (double(nMax) * nMax);
    return 2 * sum;
}

// A linear field v = A x: v_ij . grad_i W_ij = (A x_ij) . x_ij W'/r. On the lattice sum_j x^a x^b f(r) = delta^ab/d
// sum_j r^2 f(r) (cubic symmetry), so at an interior particle (full support inside the lattice) both forms give
//   drho_i/dt = -rho0 tr(A) G          exactly up to round-off,
// with G the first-moment lattice sum of the gradient (latticeSums). The antisymmetric and trace-free parts of A
// (rotation, shear) drop out by symmetry. So the error against the continuum -rho0 div v is exactly -rho0 tr(A)(G - 1),
// the lattice-sum deviation of the gradient. Measured at h = 1.3 dx, G - 1 = +2.2e-2 / +1.1e-2 (cubic spline, 1-D /
// 2-D), +1.4e-3 / +6.1e-4 (quintic), +1.0e-2 / -2.6e-2 (Wendland C2), -1.3e-3 / -1.4e-3 (Gaussian, whose truncation
// jump adds a boundary term to the integration by parts): 3-10x the deviation of the plain sum S, because r W' weights
// the outer, less well resolved part of the kernel. For the 1-D cubic spline G is also predicted by Poisson summation
// (below) and agrees to 1e-11. The tolerance on the exact relation is 1e-12 rho0 |A| (round-off: v_i - v_j carries
// eps |A| L with L/dx <= 40, over <= 30 terms; measured ~1.5e-15).
template <int Dim>
void checkLinearVelocityField(int n, const std::array<std::array<double, Dim>, Dim>& A) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0, vol = std::pow(dx, Dim);
    double trace = 0, scale = 0;
    for (int a = 0; a < Dim; ++a) {
        trace += A[a][a];
        for (int b = 0; b < Dim; ++b)
            scale = std::max(scale, std::abs(A[a][b]));
    }
    for (KernelType kernel :
         {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2, KernelType::Gaussian}) {
        Scene<Dim> s = lattice<Dim>(filled<Dim>(n), dx, allAxes<Dim>(false));
        s.kernel = kernel;
        ContinuityDensity weighted; // both forms run below: the rho-weighted one also declares the density it reads
        weighted.form = ContinuityForm::RhoWeighted;
        s.declare(ContinuityDensity{}, weighted);
        const auto x = s.p.positions();
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            s.f(field::mass)[i] = rho0 * vol;
            s.f(field::smoothing_length)[i] = h;
            s.f(field::density)[i] = rho0;
            for (int a = 0; a < Dim; ++a) {
                double v = 0;
                for (int b = 0; b < Dim; ++b)
                    v += A[a][b] * x[b][i];
                s.f(field::velocity, a)[i] = v;
            }
        }
        s.findNeighbours();
        const LatticeSums ls = latticeSums<Dim>(kernel, h, dx);
        const double exact = -rho0 * trace * ls.g, continuum = -rho0 * trace;
        const int reach = reachOf(kernel, h, dx);
        for (ContinuityForm form : {ContinuityForm::Mass, ContinuityForm::RhoWeighted}) {
            ContinuityDensity pass;
            pass.form = form;
            s.run(pass);
            double worst = 0;
            int checked = 0;
            for (std::size_t i = 0; i < s.p.size(); ++i) {
                if (!interior(s, i, filled<Dim>(n), reach)) continue;
                const double drho = s.f(field::density_rate)[i];
                worst = std::max(worst, std::abs(drho - exact));
                EXPECT_LE(std::abs(drho - continuum),
                          rho0 * std::abs(trace) * std::abs(ls.g - 1) + kRoundOff * rho0 * scale);
                ++checked;
            }
            ASSERT_GT(checked, 0);
            EXPECT_LT(worst, kRoundOff * rho0 * scale) << kernelName(kernel) << " form " << static_cast<int>(form);
            if (form == ContinuityForm::Mass)
                std::printf("continuity %dD %-14s: G - 1 = %+.3e, max |drho - (-rho0 trA G)| = %.1e rho0 |A| over %d "
                            "interior particles\n",
                            Dim, std::string(kernelName(kernel)).c_str(), ls.g - 1, worst / (rho0 * scale), checked);
        }
        if (Dim == 1 && kernel == KernelType::CubicSpline) {
            double remainder = 0;
            const double predicted = cubicSplineGradientAliasing1D(h / dx, 100000, remainder);
            std::printf("  1-D cubic spline: Poisson prediction G - 1 = %+.6e (remainder < %.0e)\n", predicted,
                        remainder);
            EXPECT_NEAR(ls.g - 1, predicted, remainder + kRoundOff);
        }
    }
}

TEST(ContinuityDensityPass, LinearVelocityFieldGivesMinusRhoDivergenceTimesTheGradientLatticeSum) {
    checkLinearVelocityField<1>(40, {{{-0.7}}});
    // compression, shear and rotation at once: tr A = 0.3, the off-diagonal parts must drop out
    checkLinearVelocityField<2>(20, {{{-0.3, 0.8}, {-0.5, 0.6}}});
}

// The Eulerian frame's convective terms (physics/water/eulerian.hpp) of linear fields on a lattice with free edges:
// with the corrected gradient (L_i = B_i^{-1}) the gradient of a linear field is exact at every particle, edges
// included, so dv/dt gains exactly -(v . grad) v and drho/dt exactly -v . grad rho (to round-off); without it the
// interior's gradient carries the lattice sum G (as the continuity test above). The mass of a fixed node follows its
// density: dm/dt = (m / rho) drho/dt.
TEST(EulerianPass, ConvectiveTermsOfLinearFieldsAreExactWithTheCorrectedGradient) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0;
    const int n = 16;
    const double A[2][2] = {{0.2, -0.7}, {0.5, 0.1}}, v0[2] = {0.3, -0.4}; // v = v0 + A x
    const double gRho[2] = {2.0, -3.0};                                    // rho = rho0 + gRho . x
    for (bool corrected : {true, false}) {
        EulerianAdvection pass;
        pass.correctedGradient = corrected;
        GradientCorrection correction;
        Scene<2> s = lattice<2>({n, n}, dx, {false, false});
        s.kernel = KernelType::QuinticSpline;
        s.declare(correction, pass);
        const auto x = s.p.positions();
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            const double rho = rho0 + gRho[0] * x[0][i] + gRho[1] * x[1][i];
            s.f(field::density)[i] = rho;
            s.f(field::mass)[i] = rho * dx * dx;
            s.f(field::smoothing_length)[i] = h;
            for (int a = 0; a < 2; ++a)
                s.f(field::velocity, a)[i] = v0[a] + A[a][0] * x[0][i] + A[a][1] * x[1][i];
        }
        s.findNeighbours();
        s.run(correction);
        s.run(pass); // adds to the zero rates
        const double G = latticeSums<2>(s.kernel, h, dx).g;
        const int reach = reachOf(s.kernel, h, dx);
        int checked = 0;
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            if (!corrected && !interior(s, i, {n, n}, reach)) continue;
            const double v[2] = {s.f(field::velocity, 0)[i], s.f(field::velocity, 1)[i]};
            const double factor = corrected ? 1.0 : G;
            for (int a = 0; a < 2; ++a)
                EXPECT_NEAR(s.f(field::acceleration, a)[i], -factor * (v[0] * A[a][0] + v[1] * A[a][1]), 1e-12)
                    << "corrected " << corrected << ", particle " << i << ", component " << a;
            const double drho = -factor * (v[0] * gRho[0] + v[1] * gRho[1]);
            EXPECT_NEAR(s.f(field::density_rate)[i], drho, 1e-11) << "corrected " << corrected << ", particle " << i;
            EXPECT_NEAR(s.f(field::mass_rate)[i],
                        s.f(field::mass)[i] / s.f(field::density)[i] * s.f(field::density_rate)[i], 1e-15);
            ++checked;
        }
        EXPECT_GT(checked, corrected ? n * n - 1 : 4);
    }
}

// ---- 4. Equations of state -------------------------------------------------------------------------------------

// The pass evaluates a formula the test re-evaluates with the same operations: agreement to 4 ulp (a few roundings;
// EXPECT_DOUBLE_EQ) except for Tait, where (rho/rho0) is rounded once and raised to gamma = 7 (x7), plus pow's ulp.
// Physics beyond the formula: c is the isentropic sound speed, c^2 = (dp/drho)_s, checked by a central difference at
// relative step delta = 1e-5 along p ~ rho^gamma (the ideal gas on its adiabat e ~ rho^(gamma-1)): truncation
// (gamma-1)|gamma-2| delta^2 / 6 relative, round-off ~ 16 eps / (gamma delta); the tolerance is twice their sum.
TEST(EquationOfStatePass, IdealGasTaitIsothermalAndIsentropicSoundSpeed) {
    const int n = 30; // ten triples (rho (1 - delta), rho, rho (1 + delta)) on an adiabat, plus spares
    Scene<1> s;
    s.p = Particles<1>(3 * n);
    EquationOfState eos;
    eos.type = EosType::IdealGas;
    s.declare(eos);
    std::mt19937_64 rng(11);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    const double delta = 1e-5;
    auto fdTolerance = [&](double gamma) {
        return 2 * ((gamma - 1) * std::abs(gamma - 2) / 6 * delta * delta + 16 * kEps / (gamma * delta));
    };

    // ideal gas, gamma = 1.4
    eos.gamma = 1.4;
    for (int k = 0; k < n; ++k) {
        const double rho = 0.5 + 1.5 * u(rng), e = 0.1 + 3 * u(rng);
        for (int t = 0; t < 3; ++t) {
            const double f = 1 + (t - 1) * delta;
            s.f(field::density)[3 * k + t] = rho * f;
            s.f(field::internal_energy)[3 * k + t] = e * std::pow(f, eos.gamma - 1); // the adiabat through (rho, e)
        }
    }
    s.run(eos);
    for (int k = 0; k < n; ++k) {
        const std::size_t i = 3 * static_cast<std::size_t>(k) + 1;
        const double rho = s.f(field::density)[i], e = s.f(field::internal_energy)[i];
        const double p = s.f(field::pressure)[i], c = s.f(field::sound_speed)[i];
        EXPECT_DOUBLE_EQ(p, (1.4 - 1) * rho * e);
        EXPECT_DOUBLE_EQ(c, std::sqrt(1.4 * (1.4 - 1) * e));
        EXPECT_NEAR(c * c, 1.4 * p / rho, 8 * kEps * c * c); // c^2 = gamma p / rho; <= 7 roundings between the sides
        const double dpdrho = (s.f(field::pressure)[i + 1] - s.f(field::pressure)[i - 1]) /
                              (s.f(field::density)[i + 1] - s.f(field::density)[i - 1]);
        EXPECT_NEAR(dpdrho / (c * c), 1.0, fdTolerance(1.4)) << "ideal gas, triple " << k;
    }

    // Tait, gamma = 7: B = c0^2 rho0 / gamma; p(rho0) = 0 and c(rho0) = c0 exactly (ratio 1, pow(1, g) = 1)
    eos.type = EosType::Tait;
    eos.gamma = 7;
    eos.rho0 = 1000;
    eos.c0 = 25;
    const double B = eos.c0 * eos.c0 * eos.rho0 / eos.gamma;
    for (int k = 0; k < n; ++k) {
        const double rho = k == 0 ? eos.rho0 : eos.rho0 * (0.95 + 0.1 * u(rng));
        for (int t = 0; t < 3; ++t)
            s.f(field::density)[3 * k + t] = rho * (1 + (t - 1) * delta);
    }
    s.run(eos);
    EXPECT_EQ(s.f(field::pressure)[1], 0.0);
    EXPECT_EQ(s.f(field::sound_speed)[1], eos.c0);
    for (int k = 0; k < n; ++k) {
        const std::size_t i = 3 * static_cast<std::size_t>(k) + 1;
        const double rho = s.f(field::density)[i], ratio7 = std::pow(rho / eos.rho0, 7.0);
        const double c = s.f(field::sound_speed)[i];
        EXPECT_NEAR(s.f(field::pressure)[i], B * (ratio7 - 1), 16 * kEps * B * ratio7) << "Tait p, triple " << k;
        EXPECT_NEAR(c, eos.c0 * std::pow(rho / eos.rho0, 3.0), 8 * kEps * c) << "Tait c, triple " << k;
        const double dpdrho = (s.f(field::pressure)[i + 1] - s.f(field::pressure)[i - 1]) /
                              (s.f(field::density)[i + 1] - s.f(field::density)[i - 1]);
        EXPECT_NEAR(dpdrho / (c * c), 1.0, fdTolerance(7)) << "Tait, triple " << k;
    }

    // isothermal: p = c0^2 rho, c = c0 exactly
    eos.type = EosType::Isothermal;
    eos.c0 = 3;
    s.run(eos);
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        EXPECT_DOUBLE_EQ(s.f(field::pressure)[i], 9 * s.f(field::density)[i]);
        EXPECT_EQ(s.f(field::sound_speed)[i], 3.0);
    }
}

TEST(EquationOfStatePass, ValidateRejectsIdealGasGammaNotAboveOneNamingGamma) {
    EquationOfState eos;
    eos.type = EosType::IdealGas;
    for (double gamma : {1.0, 0.9, -2.0, std::numeric_limits<double>::quiet_NaN()}) {
        eos.gamma = gamma;
        try {
            eos.validate();
            ADD_FAILURE() << "validate() accepted gamma = " << gamma;
        } catch (const InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("gamma"), std::string::npos) << e.what();
        }
    }
    eos.gamma = 1.4;
    EXPECT_NO_THROW(eos.validate());
    eos.gamma = 1.0 + 1e-9;
    EXPECT_NO_THROW(eos.validate());
}

// ---- 5. Momentum -----------------------------------------------------------------------------------------------

// Uniform pressure on a periodic lattice: sum_j grad W_ij = 0 by the lattice's reflection symmetry, so a = 0. Each
// pair term is ~ m (2 p / rho^2) |W'| <~ p / (rho h): the tolerance 1e-12 p / (rho h) is the round-off budget of the
// header (a row of N <= ~80 terms, each off by a few tens of eps after the mirror-image cancellation).
template <int Dim>
void checkUniformPressureGivesNoForce(int n) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0, p0 = 2.5e5, vol = std::pow(dx, Dim);
    for (KernelType kernel : {KernelType::CubicSpline, KernelType::WendlandC2}) {
        Scene<Dim> s = lattice<Dim>(filled<Dim>(n), dx, allAxes<Dim>(true));
        s.kernel = kernel;
        s.declare(Momentum{});
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            s.f(field::mass)[i] = rho0 * vol;
            s.f(field::smoothing_length)[i] = h;
            s.f(field::density)[i] = rho0;
            s.f(field::pressure)[i] = p0;
        }
        s.findNeighbours();
        for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
            Momentum pass;
            pass.form = form;
            s.run(pass);
            double worst = 0;
            for (std::size_t i = 0; i < s.p.size(); ++i)
                for (int d = 0; d < Dim; ++d)
                    worst = std::max(worst, std::abs(s.f(field::acceleration, d)[i]));
            worst /= p0 / (rho0 * h);
            std::printf("uniform pressure %dD %-12s form %d: max |a| = %.1e p/(rho h)\n", Dim,
                        std::string(kernelName(kernel)).c_str(), static_cast<int>(form), worst);
            EXPECT_LT(worst, kRoundOff);
        }
    }
}

TEST(MomentumPass, UniformPressureOnAPeriodicLatticeGivesNoAcceleration) {
    checkUniformPressureGivesNoForce<1>(16);
    checkUniformPressureGivesNoForce<2>(12);
    checkUniformPressureGivesNoForce<3>(8);
}

// Zero pressure, no viscosity: every pair term is m_j * 0 * grad W = 0, so a = g bit for bit (any NaN or Inf in a
// kernel gradient would show up here as NaN).
TEST(MomentumPass, BodyForceAloneGivesExactlyG) {
    Scene<3> s = randomState<3>(8, KernelType::CubicSpline, 5);
    for (std::size_t i = 0; i < s.p.size(); ++i)
        s.f(field::pressure)[i] = 0;
    Momentum pass;
    pass.bodyForce = {0.5, -9.81, 0.25};
    for (HSymmetrisation hs : kAllHSym)
        for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
            s.hsym = hs;
            pass.form = form;
            s.run(pass);
            for (std::size_t i = 0; i < s.p.size(); ++i)
                for (int d = 0; d < 3; ++d)
                    ASSERT_EQ(s.f(field::acceleration, d)[i], pass.bodyForce[std::size_t(d)]);
        }
}

// Both pressure forms, the Monaghan viscosity and the physical viscous term are antisymmetric in (i, j) for every h
// rule (h_ij symmetric, or the averaged kernel), so sum_i m_i a_i = M g exactly in exact arithmetic, whatever the
// positions, masses, densities, pressures, velocities and strain rates. The totals are accumulated in long double
// here; the tolerance 1e-12 sum_i m_i |a_i| is the pass's round-off (per-row sums of O(10-100) terms that do not
// cancel much in a random state, then N particles summed).
template <int Dim>
void checkMomentumConservation(int n) {
    for (KernelType kernel : {KernelType::CubicSpline, KernelType::WendlandC2}) {
        Scene<Dim> s = randomState<Dim>(n, kernel, 17 + Dim);
        double worstRatio = 0;
        for (std::size_t k = 0; k < kAllHSym.size(); ++k) {
            s.hsym = kAllHSym[k];
            for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average})
                for (int variant = 0; variant < 2; ++variant) { // pressure only; + AV + viscosity + g
                    Momentum pass;
                    pass.form = form;
                    if (variant == 1) {
                        pass.artificialViscosity = ArtificialViscosity{};
                        pass.viscosity = 0.05;
                        pass.bodyForce = {0.3, -0.7, 0.2};
                    }
                    s.run(pass);
                    const double* m = s.f(field::mass);
                    long double scale = 0, mass = 0;
                    std::array<long double, Dim> total{};
                    for (std::size_t i = 0; i < s.p.size(); ++i) {
                        mass += m[i];
                        for (int d = 0; d < Dim; ++d) {
                            const double a = s.f(field::acceleration, d)[i];
                            total[std::size_t(d)] += static_cast<long double>(m[i]) * a;
                            scale += m[i] * std::abs(a);
                        }
                    }
                    for (int d = 0; d < Dim; ++d) {
                        const double err = static_cast<double>(
                            std::abs(total[std::size_t(d)] - mass * pass.bodyForce[std::size_t(d)]));
                        worstRatio = std::max(worstRatio, err / static_cast<double>(scale));
                        EXPECT_LE(err, kRoundOff * static_cast<double>(scale))
                            << kernelName(kernel) << " " << kHSymNames[k] << " form " << static_cast<int>(form)
                            << " variant " << variant << " axis " << d;
                    }
                }
        }
        std::printf(
            "momentum %dD %-12s: max |sum m a - M g| / sum m |a| = %.1e over all h rules, forms, AV/viscosity\n", Dim,
            std::string(kernelName(kernel)).c_str(), worstRatio);
    }
}

// Morris's viscous term on a quadratic shear, u = y^2 (Laplacian 2, so a_x = 2 nu exactly in the continuum), interior
// particles of a lattice: with the guard off (viscous_eta = 0) the pair sum is -2 nu V sum_j (W'/r) y_j^2, which by
// the lattice's symmetry is 2 nu G, G the gradient lattice sum above (-> 1): exact to round-off against a sum taken
// from the kernel alone. With Morris's eta = 0.1 every pair's weight is r^2 / (r^2 + 0.01 h^2) of that, the nearest
// neighbours' most (2.2 % at r = dx = h / 1.5): the viscosity comes out 0.6 to 1.3 % weak at every resolution
// (printed); the test asserts it is below G by more than 0.5 %, the bias that viscous_eta = 0 removes.
TEST(MomentumPass, MorrisLaplacianOfAQuadraticShearIsExactWithoutTheGuard) {
    const double dx = 0.1, rho0 = 1000.0, mu = 10.0, nu = mu / rho0;
    const std::array<int, 2> n{16, 30};
    for (KernelType kernel : {KernelType::QuinticSpline, KernelType::WendlandC2}) {
        for (double hFactor : {1.0, 1.5}) {
            const double h = hFactor * dx;
            Momentum guarded;
            guarded.viscosity = mu;
            guarded.viscousForm = ViscousForm::Morris;
            Momentum exact = guarded;
            exact.viscousEta = 0;
            Scene<2> s = lattice<2>(n, dx, {true, false});
            s.kernel = kernel;
            s.declare(exact);
            const auto x = s.p.positions();
            for (std::size_t i = 0; i < s.p.size(); ++i) {
                s.f(field::mass)[i] = rho0 * dx * dx;
                s.f(field::smoothing_length)[i] = h;
                s.f(field::density)[i] = rho0;
                s.f(field::pressure)[i] = 0;
                s.f(field::velocity, 0)[i] = x[1][i] * x[1][i];
                s.f(field::velocity, 1)[i] = 0;
            }
            s.findNeighbours();
            const double G = latticeSums<2>(kernel, h, dx).g;
            const int reach = reachOf(kernel, h, dx);
            double ratioGuarded = 0;
            for (const Momentum* m : {&exact, &guarded}) {
                s.run(*m);
                for (std::size_t i = 0; i < s.p.size(); ++i) {
                    if (!interior(s, i, n, reach)) continue;
                    const double ax = s.f(field::acceleration, 0)[i], ay = s.f(field::acceleration, 1)[i];
                    EXPECT_NEAR(ay, 0.0, kRoundOff * 2 * nu * 100) << i; // y^2 ~ 10: the terms' size
                    if (m == &exact)
                        EXPECT_NEAR(ax, 2 * nu * G, kRoundOff * 2 * nu * 100)
                            << kernelName(kernel) << " h = " << hFactor << " dx, particle " << i;
                    else
                        ratioGuarded = ax / (2 * nu);
                }
            }
            std::printf("Morris Laplacian %-14s h = %.1f dx: G - 1 = %+.2e; with eta = 0.1: %+.2e\n",
                        std::string(kernelName(kernel)).c_str(), hFactor, G - 1, ratioGuarded - 1);
            // The lattice's own moment error: small for the quintic (1.6e-4 at h = 1.5 dx), larger for Wendland C2
            // (-2.4e-2 at h = dx, -2.6e-3 at 1.5 dx; printed), whose gradient is known to need h >= 1.5 dx or so.
            if (kernel == KernelType::QuinticSpline) {
                EXPECT_LT(std::abs(G - 1), 1e-3);
            }
            EXPECT_LT(ratioGuarded, G - 0.005) << kernelName(kernel) << " h = " << hFactor << " dx";
        }
    }
}

TEST(MomentumPass, TotalForceIsMassTimesGravityToRoundOffForEveryFormAndHRule) {
    checkMomentumConservation<1>(32);
    checkMomentumConservation<2>(16);
    checkMomentumConservation<3>(8);
}

// ---- 6. Artificial viscosity and heat ---------------------------------------------------------------------------

// Pi_ij = 0 for receding or sliding pairs (v_ij . x_ij >= 0), and > 0 for approaching ones, where both terms
// -alpha cbar phi and beta phi^2 are positive (phi < 0): it only resists compression. Compared with Liu & Liu's
// eq. 4.66 written out: no cancellation, ~6 roundings each side, tolerance 16 eps relative.
TEST(ArtificialViscosityTerm, ZeroWhenRecedingPositiveWhenApproaching) {
    const ArtificialViscosity pi{1.0, 2.0, 0.1};
    std::mt19937_64 rng(23);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    for (int k = 0; k < 1000; ++k) {
        const double r2 = 0.01 + u(rng), h = 0.1 + u(rng), ci = 0.5 + u(rng), cj = 0.5 + u(rng);
        const double rhoi = 0.5 + u(rng), rhoj = 0.5 + u(rng), vdotx = 0.01 + u(rng);
        EXPECT_EQ(pi(vdotx, r2, h, ci, cj, rhoi, rhoj), 0.0);
        EXPECT_EQ(pi(0.0, r2, h, ci, cj, rhoi, rhoj), 0.0);
        const double value = pi(-vdotx, r2, h, ci, cj, rhoi, rhoj);
        const double phi = h * -vdotx / (r2 + 0.01 * h * h);
        const double expected = (-1.0 * 0.5 * (ci + cj) * phi + 2.0 * phi * phi) / (0.5 * (rhoi + rhoj));
        EXPECT_GT(value, 0.0);
        EXPECT_NEAR(value, expected, 16 * kEps * expected);
    }
}

// In the passes: a uniform expansion v = a x (a > 0) has v_ij . x_ij = a r^2 > 0 for every pair, so adding the
// artificial viscosity changes neither acceleration nor de/dt by a single bit; a uniform compression (a < 0) makes
// every pair approach, and the viscous heating 1/2 sum_j m_j Pi_ij v_ij . grad W_ij (v_ij . grad W = a r W' > 0) is
// strictly positive at every particle.
TEST(ArtificialViscosityTerm, InactiveUnderExpansionHeatsUnderCompression) {
    const double dx = 0.1, h = 1.3 * dx;
    Scene<2> s = lattice<2>({12, 12}, dx, {false, false}, 0.2, 29);
    Momentum withAv, without;
    withAv.artificialViscosity = ArtificialViscosity{};
    Energy eWithAv, eWithout;
    eWithAv.artificialViscosity = ArtificialViscosity{};
    s.declare(withAv, eWithAv);
    const auto x = s.p.positions();
    for (std::size_t i = 0; i < s.p.size(); ++i) {
        s.f(field::mass)[i] = dx * dx;
        s.f(field::smoothing_length)[i] = h;
        s.f(field::density)[i] = 1;
        s.f(field::pressure)[i] = 1;
        s.f(field::sound_speed)[i] = 1;
        s.f(field::internal_energy)[i] = 2.5;
    }
    s.findNeighbours();
    for (double a : {0.4, -0.4}) {
        for (std::size_t i = 0; i < s.p.size(); ++i)
            for (int d = 0; d < 2; ++d)
                s.f(field::velocity, d)[i] = a * (x[d][i] - 0.6);
        s.run(without);
        s.run(eWithout);
        const std::vector<double> ax(s.f(field::acceleration, 0), s.f(field::acceleration, 0) + s.p.size());
        const std::vector<double> de(s.f(field::internal_energy_rate), s.f(field::internal_energy_rate) + s.p.size());
        s.run(withAv);
        s.run(eWithAv);
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            if (a > 0) {
                ASSERT_EQ(s.f(field::acceleration, 0)[i], ax[i]) << "particle " << i;
                ASSERT_EQ(s.f(field::internal_energy_rate)[i], de[i]) << "particle " << i;
            } else {
                ASSERT_GT(s.f(field::internal_energy_rate)[i], de[i]) << "particle " << i;
            }
        }
    }
}

// Artificial heat H_i, isolated as the difference of two energy runs (with and without it) on the same random state
// (AV on, random velocities, so the g2 |phi| term is active): each pair term is antisymmetric, so sum_i m_i H_i = 0.
// The difference carries the round-off of both runs: tolerance 1e-12 sum_i m_i (|de_i^heat| + |de_i^noheat|).
// Also the discrete second law: sum_i m_i e_i H_i = 1/2 sum_ij m_i m_j K_ij (e_i - e_j)^2 with K_ij <= 0 (x . grad W
// <= 0), so it is negative; a particle hotter than all its neighbours loses heat (every pair term < 0) and one colder
// than all gains it.
template <int Dim>
void checkArtificialHeat(int n) {
    Scene<Dim> s = randomState<Dim>(n, KernelType::CubicSpline, 31 + Dim);
    const std::size_t hot = 0, cold = s.p.size() / 2; // far apart
    s.f(field::internal_energy)[hot] = 5.0;           // the others lie in [1, 2]
    s.f(field::internal_energy)[cold] = 0.2;
    ASSERT_EQ(std::count(s.list.neighbours(hot).begin(), s.list.neighbours(hot).end(), cold), 0);
    Energy plain, heated;
    plain.artificialViscosity = heated.artificialViscosity = ArtificialViscosity{};
    heated.artificialHeat = ArtificialHeat{};
    double worst = 0;
    for (std::size_t k = 0; k < kAllHSym.size(); ++k) {
        s.hsym = kAllHSym[k];
        for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
            plain.form = heated.form = form;
            s.run(plain);
            const std::vector<double> base(s.f(field::internal_energy_rate),
                                           s.f(field::internal_energy_rate) + s.p.size());
            s.run(heated);
            const double* m = s.f(field::mass);
            const double* e = s.f(field::internal_energy);
            const double* de = s.f(field::internal_energy_rate);
            long double total = 0, scale = 0, weighted = 0;
            for (std::size_t i = 0; i < s.p.size(); ++i) {
                const double H = de[i] - base[i];
                total += static_cast<long double>(m[i]) * H;
                scale += m[i] * (std::abs(de[i]) + std::abs(base[i]));
                weighted += static_cast<long double>(m[i]) * e[i] * H;
            }
            worst = std::max(worst, static_cast<double>(std::abs(total) / scale));
            EXPECT_LE(static_cast<double>(std::abs(total)), kRoundOff * static_cast<double>(scale))
                << kHSymNames[k] << " form " << static_cast<int>(form);
            EXPECT_LT(weighted, 0.0L) << kHSymNames[k];
            EXPECT_LT(de[hot] - base[hot], 0.0) << kHSymNames[k] << ": the hot particle must cool";
            EXPECT_GT(de[cold] - base[cold], 0.0) << kHSymNames[k] << ": the cold particle must warm";
        }
    }
    std::printf("artificial heat %dD: max |sum m H| / sum m (|de| + |de0|) = %.1e\n", Dim, worst);
}

TEST(ArtificialHeatTerm, ConservesEnergyAndFlowsFromHotToCold) {
    checkArtificialHeat<1>(32);
    checkArtificialHeat<2>(16);
    checkArtificialHeat<3>(8);
}

// ---- 7. Total energy: momentum + energy ------------------------------------------------------------------------

// With the same pressure form (and AV) in both passes, sum_i m_i v_i . a_i = -1/2 sum_ij m_i m_j (P_ij + Pi_ij)
// v_ij . grad_i W_ij (antisymmetry of grad W) and sum_i m_i de_i/dt = +1/2 of the same double sum, so the total energy
// rate vanishes identically (semi-discrete energy conservation of Liu & Liu's eq. 4.45 + 4.59); artificial heat adds
// sum m H = 0. Physical viscosity is left out here: its heating mu eps:eps / (2 rho) matches its work only at uniform
// density, and only in 3-D (see the two viscous tests below). No body force (it changes potential energy). Tolerance
// 1e-12 sum_i m_i (|v_i . a_i| + |de_i/dt|), the round-off of the two passes' row sums.
template <int Dim>
void checkEnergyConservation(int n) {
    Scene<Dim> s = randomState<Dim>(n, KernelType::CubicSpline, 41 + Dim);
    double worst = 0;
    for (std::size_t k = 0; k < kAllHSym.size(); ++k) {
        s.hsym = kAllHSym[k];
        for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
            Momentum mom;
            mom.form = form;
            mom.artificialViscosity = ArtificialViscosity{};
            s.run(mom);
            for (bool heat : {false, true}) {
                Energy en;
                en.form = form;
                en.artificialViscosity = ArtificialViscosity{};
                if (heat) en.artificialHeat = ArtificialHeat{};
                s.run(en);
                const double* m = s.f(field::mass);
                long double total = 0, scale = 0;
                for (std::size_t i = 0; i < s.p.size(); ++i) {
                    double va = 0;
                    for (int d = 0; d < Dim; ++d)
                        va += s.f(field::velocity, d)[i] * s.f(field::acceleration, d)[i];
                    const double de = s.f(field::internal_energy_rate)[i];
                    total += static_cast<long double>(m[i]) * va + static_cast<long double>(m[i]) * de;
                    scale += m[i] * (std::abs(va) + std::abs(de));
                }
                worst = std::max(worst, static_cast<double>(std::abs(total) / scale));
                EXPECT_LE(static_cast<double>(std::abs(total)), kRoundOff * static_cast<double>(scale))
                    << kHSymNames[k] << " form " << static_cast<int>(form) << " heat " << heat;
            }
        }
    }
    std::printf("total energy rate %dD: max |sum m (v.a + de)| / sum m (|v.a| + |de|) = %.1e\n", Dim, worst);
}

TEST(EnergyPass, MomentumAndEnergyConserveTotalEnergyToRoundOff) {
    checkEnergyConservation<1>(32);
    checkEnergyConservation<2>(16);
    checkEnergyConservation<3>(8);
}

// The physical viscous terms with the strain rate from the StrainRate pass and a uniform density (random masses,
// jittered lattice): the viscous work is sum_i m_i v_i . a_i^visc = -sum_i (m_i mu / rho) eps_i : D_i with D_i the SPH
// velocity gradient that eps_i is built from (exactly, because rho_j = rho0), and eps : D = eps : eps / 2 +
// (1/3) tr D tr eps. In 3-D the -(2/3) delta tr D term makes eps trace-free, so the work is exactly minus the heating
// sum_i m_i mu/(2 rho) eps_i : eps_i and total energy is conserved to round-off (tolerance as above; measured 1e-17),
// pressure and AV terms included. (A non-uniform density breaks the identity at O(delta rho / rho): Liu & Liu's
// viscous form is not exactly conservative; measured 1.1e-2 of the heating for +-20% random densities.)
// The Morris form's pair coefficient K_ij is symmetric, so its heating is the exact work of its force at any
// density: it is checked with the random (non-uniform) densities of the state.
template <int Dim>
void checkViscousEnergyConservation(int n, ViscousForm vform = ViscousForm::StrainRate) {
    Scene<Dim> s = randomState<Dim>(n, KernelType::CubicSpline, 71 + Dim);
    if (vform == ViscousForm::StrainRate)
        for (std::size_t i = 0; i < s.p.size(); ++i)
            s.f(field::density)[i] = 1.0;
    double worst = 0;
    for (std::size_t k = 0; k < kAllHSym.size(); ++k) {
        s.hsym = kAllHSym[k];
        s.run(StrainRate{});
        for (PressureForm form : {PressureForm::Symmetric, PressureForm::Average}) {
            Momentum mom;
            Energy en;
            mom.form = en.form = form;
            mom.artificialViscosity = en.artificialViscosity = ArtificialViscosity{};
            mom.viscosity = en.viscosity = 0.02;
            mom.viscousForm = en.viscousForm = vform;
            s.run(mom);
            s.run(en);
            const double* m = s.f(field::mass);
            long double total = 0, scale = 0;
            for (std::size_t i = 0; i < s.p.size(); ++i) {
                double va = 0;
                for (int d = 0; d < Dim; ++d)
                    va += s.f(field::velocity, d)[i] * s.f(field::acceleration, d)[i];
                const double de = s.f(field::internal_energy_rate)[i];
                total += static_cast<long double>(m[i]) * va + static_cast<long double>(m[i]) * de;
                scale += m[i] * (std::abs(va) + std::abs(de));
            }
            worst = std::max(worst, static_cast<double>(std::abs(total) / scale));
            EXPECT_LE(static_cast<double>(std::abs(total)), kRoundOff * static_cast<double>(scale))
                << Dim << "-D, " << kHSymNames[k] << " form " << static_cast<int>(form);
        }
    }
    std::printf("viscous total energy rate %dD: max |sum m (v.a + de)| / sum m (|v.a| + |de|) = %.1e\n", Dim, worst);
}

TEST(EnergyPass, ViscousWorkEqualsViscousHeatingIn3DAtUniformDensity) {
    checkViscousEnergyConservation<3>(8);
}

// In 1-D and 2-D the strain rate keeps the 3-D trace term -(2/3) delta tr D, so it is the in-plane part of the strain
// of a plane (uniaxial) flow of a 3-D fluid, whose out-of-plane components eps_zz (and eps_yy in 1-D) =
// -(2/3) tr D = -tr eps / (3 - d) the heating mu/(2 rho) eps : eps must include. Without them (the defect this test
// found) the heating was exactly 2/3 of the viscous work in 1-D and ~8% short in 2-D for a compressive flow; the
// energy pass now adds (tr eps)^2 / (3 - d).
TEST(EnergyPass, ViscousWorkEqualsViscousHeatingIn1DAnd2DAtUniformDensity) {
    checkViscousEnergyConservation<1>(32);
    checkViscousEnergyConservation<2>(16);
}

TEST(EnergyPass, MorrisViscousWorkEqualsItsHeatingAtAnyDensity) {
    checkViscousEnergyConservation<1>(32, ViscousForm::Morris);
    checkViscousEnergyConservation<2>(16, ViscousForm::Morris);
    checkViscousEnergyConservation<3>(8, ViscousForm::Morris);
}

// ---- 8. Strain rate --------------------------------------------------------------------------------------------

// Shear v = (gamma y, 0) on a lattice periodic in x (v does not depend on x) with free edges in y. At a particle with
// full support, eps^xy = sum_j V_j gamma y_ji dW/dy_i = -gamma V sum y^2 W'/r = gamma G (lattice symmetry, G as in
// the continuity test); eps^xx and eps^yy (incl. the -2/3 div v term) are sums of x y f(r), zero by reflection
// symmetry. So eps^xy = eps^yx = gamma G to round-off, and the deviation from gamma is the gradient lattice-sum
// deviation G - 1 (measured, printed). Tolerance 1e-12 gamma (round-off, as for the continuity test).
TEST(StrainRatePass, LinearShearGivesGammaTimesTheGradientLatticeSum) {
    const double dx = 0.1, h = 1.3 * dx, rho0 = 1000.0, gamma = 0.8;
    const std::array<int, 2> n{16, 20};
    for (KernelType kernel : {KernelType::CubicSpline, KernelType::QuinticSpline, KernelType::WendlandC2}) {
        Scene<2> s = lattice<2>(n, dx, {true, false});
        s.kernel = kernel;
        s.declare(StrainRate{});
        const auto x = s.p.positions();
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            s.f(field::mass)[i] = rho0 * dx * dx;
            s.f(field::smoothing_length)[i] = h;
            s.f(field::density)[i] = rho0;
            s.f(field::velocity, 0)[i] = gamma * x[1][i];
        }
        s.findNeighbours();
        s.run(StrainRate{});
        const double G = latticeSums<2>(kernel, h, dx).g;
        const int reach = reachOf(kernel, h, dx);
        double worst = 0, edge = 0;
        for (std::size_t i = 0; i < s.p.size(); ++i) {
            const double xx = s.f(field::strain_rate, 0)[i], xy = s.f(field::strain_rate, 1)[i];
            const double yx = s.f(field::strain_rate, 2)[i], yy = s.f(field::strain_rate, 3)[i];
            if (s.site[i][1] == 0) edge = xy / gamma;
            if (!interior(s, i, n, reach)) continue;
            for (double err : {xy - gamma * G, yx - gamma * G, xx, yy})
                worst = std::max(worst, std::abs(err));
        }
        std::printf("strain rate %-14s: G - 1 = %+.3e, interior max error vs gamma G = %.1e gamma; edge eps_xy = "
                    "%.3f gamma\n",
                    std::string(kernelName(kernel)).c_str(), G - 1, worst / gamma, edge);
        EXPECT_LT(worst, kRoundOff * gamma) << kernelName(kernel);
    }
}

// v_ji = v_j - v_i is exactly 0 for a uniform flow, so the strain rate vanishes exactly everywhere, at free edges and
// corners too, where sum_j V_j grad W_ij != 0 (the form with v_j alone would give eps ~ v / h there).
template <int Dim>
void checkUniformFlowHasNoStrain() {
    Scene<Dim> s = randomState<Dim>(8, KernelType::WendlandC2, 53);
    s.box.periodic = allAxes<Dim>(false);
    s.findNeighbours();
    for (std::size_t i = 0; i < s.p.size(); ++i)
        for (int d = 0; d < Dim; ++d)
            s.f(field::velocity, d)[i] = 1.5 + d;
    s.run(StrainRate{});
    for (int k = 0; k < Dim * Dim; ++k)
        for (std::size_t i = 0; i < s.p.size(); ++i)
            ASSERT_EQ(s.f(field::strain_rate, k)[i], 0.0);
}

TEST(StrainRatePass, UniformFlowHasExactlyZeroStrainIncludingEdges) {
    checkUniformFlowHasNoStrain<1>();
    checkUniformFlowHasNoStrain<2>();
    checkUniformFlowHasNoStrain<3>();
}

// ---- 9. Smoothing length ---------------------------------------------------------------------------------------

// Mode density: the first call stores href = h rho^(1/d) and leaves h as it was (to 2 roundings); after rho changes,
// h rho^(1/d) = href: href / rho^(1/d) * rho^(1/d) is 2 roundings plus pow's ulp, far inside 1e-14. Physically
// h ~ rho^(-1/d): a density 2^d times larger halves h. Mode rate: dh/dt = -(1/d)(h/rho) drho/dt, the same
// expression (3 roundings, 4 ulp), on rates from a real continuity pass.
template <int Dim>
void checkSmoothingLength() {
    Scene<Dim> s = randomState<Dim>(8, KernelType::CubicSpline, 61);
    s.declare(SmoothingLengthUpdate{});
    const std::size_t n = s.p.size();
    double* h = s.f(field::smoothing_length);
    double* rho = s.f(field::density);
    const std::vector<double> h0(h, h + n);
    std::vector<double> invariant(n);
    for (std::size_t i = 0; i < n; ++i)
        invariant[i] = h0[i] * std::pow(rho[i], 1.0 / Dim);
    s.run(SmoothingLengthUpdate{});
    for (std::size_t i = 0; i < n; ++i)
        ASSERT_NEAR(h[i], h0[i], 2 * kEps * h0[i]) << "first call, particle " << i;
    std::mt19937_64 rng(67);
    std::uniform_real_distribution<double> u(0.5, 2.0);
    for (int round = 0; round < 3; ++round) {
        for (std::size_t i = 0; i < n; ++i)
            rho[i] *= u(rng);
        s.run(SmoothingLengthUpdate{});
        for (std::size_t i = 0; i < n; ++i)
            ASSERT_NEAR(h[i] * std::pow(rho[i], 1.0 / Dim), invariant[i], 1e-14 * invariant[i]) << "particle " << i;
    }
    const std::vector<double> h1(h, h + n);
    for (std::size_t i = 0; i < n; ++i)
        rho[i] *= std::pow(2.0, Dim);
    s.run(SmoothingLengthUpdate{});
    for (std::size_t i = 0; i < n; ++i)
        ASSERT_NEAR(h[i], 0.5 * h1[i], 1e-14 * h1[i]) << "particle " << i;

    // a fresh state: h above may have outgrown the periodic box
    Scene<Dim> r = randomState<Dim>(8, KernelType::CubicSpline, 71);
    SmoothingLengthUpdate rate;
    rate.mode = SmoothingLengthMode::Rate;
    r.declare(rate);
    r.run(ContinuityDensity{});
    r.run(rate);
    const double* hr = r.f(field::smoothing_length);
    const double* rhor = r.f(field::density);
    const double* drho = r.f(field::density_rate);
    const double* dh = r.f(field::smoothing_length_rate);
    std::size_t nonzero = 0;
    for (std::size_t i = 0; i < r.p.size(); ++i) {
        EXPECT_DOUBLE_EQ(dh[i], -(1.0 / Dim) * hr[i] / rhor[i] * drho[i]) << "particle " << i;
        nonzero += drho[i] != 0;
    }
    EXPECT_GT(nonzero, r.p.size() / 2);
}

TEST(SmoothingLengthPass, DensityModeKeepsHRhoPowerInvariantAndRateModeMatches) {
    checkSmoothingLength<1>();
    checkSmoothingLength<2>();
    checkSmoothingLength<3>();
}
