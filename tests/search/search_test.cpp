// Every neighbour-search variant must return exactly the neighbour set of the all-pairs reference, on every input
// family, in 1, 2 and 3 dimensions, with periodic axes and variable smoothing lengths, and for any thread count.
#include <gtest/gtest.h>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "search/neighbour_search.hpp"

namespace {

using sph::Box;
using sph::ListKind;
using sph::NeighbourList;
using sph::NeighbourSearch;
using sph::PointSet;
using sph::SearchType;

const std::vector<SearchType> kVariants = {SearchType::LinkedList,        SearchType::SortedCells,
                                           SearchType::SortedCellsMorton, SearchType::KdTree,
                                           SearchType::VerletList,        SearchType::MultilevelCells};

template <int Dim, class Real = double>
struct Cloud {
    std::array<std::vector<Real>, Dim> x;
    std::vector<Real> r;
    Box<Dim, Real> box = Box<Dim, Real>::unbounded();
    std::size_t size() const { return r.size(); }
    PointSet<Dim, Real> view() const {
        PointSet<Dim, Real> p;
        p.n = r.size();
        for (int d = 0; d < Dim; ++d)
            p.x[d] = x[d].data();
        p.radius = r.data();
        return p;
    }
    void push(std::array<Real, Dim> pos, Real radius) {
        for (int d = 0; d < Dim; ++d)
            x[d].push_back(pos[d]);
        r.push_back(radius);
    }
};

// Rows as sorted sets, so variants with different traversal orders compare equal.
std::vector<std::vector<std::uint32_t>> rowSets(const NeighbourList& list) {
    std::vector<std::vector<std::uint32_t>> rows(list.particleCount());
    for (std::size_t i = 0; i < rows.size(); ++i) {
        auto nb = list.neighbours(i);
        rows[i].assign(nb.begin(), nb.end());
        std::sort(rows[i].begin(), rows[i].end());
    }
    return rows;
}

template <int Dim, class Real>
NeighbourList run(SearchType t, const Cloud<Dim, Real>& c, ListKind kind = ListKind::Full) {
    NeighbourSearch<Dim, Real> s(t, Real(0.05) * (c.r.empty() ? Real(1) : c.r[0]));
    NeighbourList list;
    s.build(c.view(), c.box);
    s.neighbours(list, kind);
    return list;
}

template <int Dim, class Real>
void expectAllVariantsMatchAllPairs(const Cloud<Dim, Real>& c, const char* what) {
    const auto ref = rowSets(run(SearchType::AllPairs, c));
    std::size_t pairs = 0;
    for (const auto& row : ref)
        pairs += row.size();
    if (c.size() > 1) {
        EXPECT_GT(pairs, 3 * c.size()) << what << ": the input should give some neighbours (" << pairs << " pairs)";
    }
    const auto refHalf = rowSets(run(SearchType::AllPairs, c, ListKind::Half));
    for (SearchType t : kVariants) {
        EXPECT_EQ(rowSets(run(t, c)), ref) << what << ", variant " << sph::searchName(t) << ", Dim " << Dim;
        EXPECT_EQ(rowSets(run(t, c, ListKind::Half)), refHalf)
            << what << " (half list), variant " << sph::searchName(t) << ", Dim " << Dim;
    }
}

template <int Dim, class Real = double>
Cloud<Dim, Real> uniformRandom(std::size_t n, double neighbours, unsigned seed, bool periodic) {
    Cloud<Dim, Real> c;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<Real> u(0, 1);
    // Support radius for the requested mean neighbour count in the unit box.
    const Real unitBall = Dim == 1 ? 2 : Dim == 2 ? Real(M_PI) : Real(4 * M_PI / 3);
    const Real R = std::pow(Real(neighbours) / (Real(n) * unitBall), Real(1) / Dim);
    for (std::size_t i = 0; i < n; ++i) {
        std::array<Real, Dim> p{};
        for (int d = 0; d < Dim; ++d)
            p[d] = u(rng);
        c.push(p, R);
    }
    std::array<Real, Dim> lo{}, hi{};
    std::array<bool, Dim> per{};
    for (int d = 0; d < Dim; ++d) {
        lo[d] = 0;
        hi[d] = 1;
        per[d] = periodic;
    }
    c.box = Box<Dim, Real>::make(lo, hi, per);
    return c;
}

template <int Dim>
Cloud<Dim> jitteredLattice(int perAxis, double jitter, unsigned seed) {
    Cloud<Dim> c;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(-jitter, jitter);
    const double dx = 1.0 / perAxis;
    std::array<int, Dim> idx{};
    for (;;) {
        std::array<double, Dim> p{};
        for (int d = 0; d < Dim; ++d)
            p[d] = (idx[d] + 0.5 + u(rng)) * dx;
        c.push(p, (Dim == 1 ? 4.1 : 2.0) * dx);
        int d = 0;
        while (d < Dim && ++idx[d] == perAxis)
            idx[d++] = 0;
        if (d == Dim) break;
    }
    return c; // unbounded box: the search takes the extent of the points
}

// Gaussian blobs of different widths; h follows the local spacing, so it varies about tenfold.
template <int Dim>
Cloud<Dim> clustered(std::size_t n, unsigned seed) {
    Cloud<Dim> c;
    std::mt19937_64 rng(seed);
    const double widths[3] = {0.02, 0.07, 0.2};
    std::uniform_real_distribution<double> u(0.2, 0.8);
    for (int blob = 0; blob < 3; ++blob) {
        std::array<double, Dim> centre{};
        for (int d = 0; d < Dim; ++d)
            centre[d] = u(rng);
        std::normal_distribution<double> g(0, widths[blob]);
        for (std::size_t k = 0; k < n / 3; ++k) {
            std::array<double, Dim> p{};
            double r2 = 0;
            for (int d = 0; d < Dim; ++d) {
                const double off = g(rng);
                p[d] = centre[d] + off;
                r2 += off * off;
            }
            // radius grows with the distance from the centre, spanning a factor of ten per blob
            const double s = std::min(1.0, std::sqrt(r2) / (2.5 * widths[blob]));
            c.push(p, widths[blob] * 0.35 * (0.1 + 0.9 * s) * (Dim == 1 ? 1.0 : Dim == 2 ? 1.2 : 2.5));
        }
    }
    return c;
}

template <int Dim>
void familiesMatch() {
    const std::size_t n = Dim == 1 ? 400 : Dim == 2 ? 900 : 1500;
    expectAllVariantsMatchAllPairs(uniformRandom<Dim>(n, 20, 11 + Dim, false), "uniform random");
    expectAllVariantsMatchAllPairs(uniformRandom<Dim>(n, 20, 23 + Dim, true), "uniform random, periodic");
    expectAllVariantsMatchAllPairs(jitteredLattice<Dim>(Dim == 1 ? 300 : Dim == 2 ? 30 : 11, 0.3, 5), "lattice");
    expectAllVariantsMatchAllPairs(clustered<Dim>(n, 7 + Dim), "clustered, variable h");
}

} // namespace

TEST(Search, EveryVariantMatchesAllPairs1D) {
    familiesMatch<1>();
}

// The sorted-cell scan has AVX-512, AVX2 and portable paths (the best the CPU has is chosen at run time): every
// one of them must match all-pairs. (On a CPU without AVX-512 or AVX2 the cap changes nothing: the path runs above.)
TEST(Search, EveryScanInstructionSetMatchesAllPairs) {
    for (sph::ScanIsa isa : {sph::ScanIsa::Portable, sph::ScanIsa::Avx2}) {
        sph::setScanIsaLimit(isa);
        familiesMatch<1>();
        familiesMatch<2>();
        familiesMatch<3>();
        expectAllVariantsMatchAllPairs(uniformRandom<3, float>(1000, 20, 9, true), "float, periodic, capped scan");
        expectAllVariantsMatchAllPairs(uniformRandom<2, float>(700, 20, 10, false), "float, capped scan");
    }
    sph::setScanIsaLimit(sph::ScanIsa::Avx512);
}
TEST(Search, EveryVariantMatchesAllPairs2D) {
    familiesMatch<2>();
}
TEST(Search, EveryVariantMatchesAllPairs3D) {
    familiesMatch<3>();
}

TEST(Search, MixedPeriodicAxesAndFewCells) {
    // Periodic along x only, and a box so narrow that the periodic axis holds just 2 cells (no double counting).
    auto c = uniformRandom<3>(800, 25, 3, false);
    c.box.periodic = {true, false, false};
    expectAllVariantsMatchAllPairs(c, "periodic x only");
    auto narrow = uniformRandom<2>(300, 30, 4, true);
    for (auto& r : narrow.r)
        r = 0.3; // 1 / 0.3 -> 3 cells; 0.45 -> 2 cells
    expectAllVariantsMatchAllPairs(narrow, "periodic, 3 cells per axis");
    for (auto& r : narrow.r)
        r = 0.45;
    expectAllVariantsMatchAllPairs(narrow, "periodic, 2 cells per axis");
}

TEST(Search, FloatPrecisionMatchesAllPairs) {
    expectAllVariantsMatchAllPairs(uniformRandom<3, float>(1000, 20, 9, true), "float, periodic");
    expectAllVariantsMatchAllPairs(uniformRandom<2, float>(700, 20, 10, false), "float");
}

TEST(Search, ZeroAndOneParticle) {
    for (SearchType t : kVariants) {
        Cloud<3> empty;
        EXPECT_EQ(run(t, empty).particleCount(), 0u) << sph::searchName(t);
        EXPECT_EQ(run(t, empty).pairCount(), 0u);
        Cloud<3> one;
        one.push({0.5, 0.5, 0.5}, 0.1);
        const auto list = run(t, one);
        EXPECT_EQ(list.particleCount(), 1u) << sph::searchName(t);
        EXPECT_EQ(list.pairCount(), 0u) << sph::searchName(t);
    }
}

TEST(Search, AllParticlesInOneCell) {
    Cloud<2> c;
    std::mt19937 rng(1);
    std::uniform_real_distribution<double> u(0, 0.1);
    for (int i = 0; i < 200; ++i)
        c.push({u(rng), u(rng)}, 1.0);
    for (SearchType t : kVariants)
        EXPECT_EQ(run(t, c).pairCount(), 200u * 199u) << sph::searchName(t);
    expectAllVariantsMatchAllPairs(c, "one cell");
}

TEST(Search, PairsExactlyAtTheSupportRadiusAreExcluded) {
    // A lattice of spacing 0.125 (exact in binary) with R equal to the spacing: particles sit exactly on cell
    // borders and their nearest neighbours exactly at R, so the strict rule d < R gives no pair at all; with R
    // one ulp-ish larger every interior particle has exactly 2*Dim neighbours.
    Cloud<3> c;
    for (int i = 0; i < 8; ++i)
        for (int j = 0; j < 8; ++j)
            for (int k = 0; k < 8; ++k)
                c.push({i * 0.125, j * 0.125, k * 0.125}, 0.125);
    c.box = Box<3>::make({0, 0, 0}, {1, 1, 1});
    for (SearchType t : kVariants)
        EXPECT_EQ(run(t, c).pairCount(), 0u) << sph::searchName(t);
    for (auto& r : c.r)
        r = 0.125 * (1 + 1e-12);
    const std::size_t expected = 3 * 2 * 8 * 8 * 7; // lattice bonds, counted from both ends
    for (SearchType t : kVariants)
        EXPECT_EQ(run(t, c).pairCount(), expected) << sph::searchName(t);
    expectAllVariantsMatchAllPairs(c, "lattice at the support radius");
}

TEST(Search, ParticlesOutsideANonPeriodicBoxAreAClearError) {
    auto c = uniformRandom<2>(50, 10, 2, false);
    c.x[0][7] = 1.5;
    for (SearchType t : kVariants) {
        try {
            run(t, c);
            FAIL() << sph::searchName(t) << " accepted a particle outside the box";
        } catch (const sph::InvalidState& e) {
            EXPECT_NE(std::string(e.what()).find("particle 7"), std::string::npos) << e.what();
        }
    }
    auto p = uniformRandom<2>(50, 10, 2, true);
    p.x[1][3] = -0.01;
    EXPECT_THROW(run(SearchType::SortedCells, p), sph::InvalidState);
    auto wide = uniformRandom<2>(50, 10, 2, true);
    for (auto& r : wide.r)
        r = 0.6;
    EXPECT_THROW(run(SearchType::SortedCells, wide), sph::InvalidArgument); // R above half the periodic length
}

TEST(Search, ListsDoNotDependOnTheThreadCount) {
    const auto c = clustered<3>(3000, 99);
    const int saved = omp_get_max_threads();
    for (SearchType t : kVariants) {
        omp_set_num_threads(1);
        const auto one = run(t, c);
        omp_set_num_threads(2);
        const auto two = run(t, c);
        omp_set_num_threads(3);
        const auto three = run(t, c);
        EXPECT_EQ(one.offsets, two.offsets) << sph::searchName(t);
        EXPECT_TRUE(one.indices == two.indices) << sph::searchName(t); // same order, not just the same sets
        EXPECT_TRUE(one.indices == three.indices) << sph::searchName(t);
    }
    omp_set_num_threads(saved);
}

TEST(Search, VerletListRebuildsOnlyWhenTheSkinIsUsedUp) {
    auto c = uniformRandom<3>(2000, 30, 42, true);
    const double R = c.r[0];
    const double skin = 0.2 * R;
    sph::VerletListSearch<3> verlet(skin);
    sph::AllPairsSearch<3> ref;
    NeighbourList a, b;
    std::mt19937_64 rng(3);
    std::normal_distribution<double> g(0, 1);
    std::array<std::vector<double>, 3> dir;
    for (int d = 0; d < 3; ++d)
        for (std::size_t i = 0; i < c.size(); ++i)
            dir[d].push_back(g(rng));
    // Move every particle along a fixed unit direction by 0.02 R per step; the skin covers
    // 2 * displacement < 0.2 R, so the list survives 4 steps (0.08 R x 2 = 0.16 R) and is rebuilt at the 5th.
    for (int step = 0; step <= 7; ++step) {
        verlet.build(c.view(), c.box);
        ref.build(c.view(), c.box);
        verlet.neighbours(a);
        ref.neighbours(b);
        ASSERT_EQ(rowSets(a), rowSets(b)) << "step " << step;
        for (std::size_t i = 0; i < c.size(); ++i) {
            const double norm = std::sqrt(dir[0][i] * dir[0][i] + dir[1][i] * dir[1][i] + dir[2][i] * dir[2][i]);
            for (int d = 0; d < 3; ++d)
                c.x[d][i] = c.box.wrap(c.x[d][i] + 0.02 * R * dir[d][i] / norm, d);
        }
    }
    EXPECT_EQ(verlet.rebuildCount(), 2u);
}
