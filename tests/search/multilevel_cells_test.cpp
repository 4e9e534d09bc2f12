// The multi-level sorted-cell search (search/multilevel_cells.hpp) against the all-pairs reference where it differs
// from every other variant: radii spread over 10x and 100x, mixed at random or graded in space, so the particles
// fall into several levels and queries cross from fine levels to coarse ones and back.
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
using sph::PointSet;

template <int Dim, class Real>
struct Points {
    std::array<std::vector<Real>, Dim> x;
    std::vector<Real> r;
    Box<Dim, Real> box = Box<Dim, Real>::unbounded();
    PointSet<Dim, Real> view() const {
        PointSet<Dim, Real> p;
        p.n = r.size();
        for (int d = 0; d < Dim; ++d)
            p.x[d] = x[d].data();
        p.radius = r.data();
        return p;
    }
};

enum class Spread { Random, Graded };

// n points in the unit box; radii from rmin to ratio * rmin, log-uniform at random (Random) or growing with the
// distance from a corner (Graded, as h does across a blast wave). rmin is chosen for about `neighbours` neighbours
// at the smallest radius.
template <int Dim, class Real = double>
Points<Dim, Real> cloud(std::size_t n, double ratio, Spread spread, bool periodic, unsigned seed) {
    Points<Dim, Real> c;
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    const double unitBall = Dim == 1 ? 2 : Dim == 2 ? M_PI : 4 * M_PI / 3;
    const double rmax = 0.45; // below half the periodic length
    const double rmin = std::min(rmax / ratio, std::pow(6.0 / (double(n) * unitBall), 1.0 / Dim));
    for (std::size_t i = 0; i < n; ++i) {
        double dist2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double xd = u(rng);
            c.x[d].push_back(static_cast<Real>(xd));
            dist2 += xd * xd;
        }
        const double t = spread == Spread::Random ? u(rng) : std::min(1.0, std::sqrt(dist2 / Dim));
        c.r.push_back(static_cast<Real>(std::min(rmax, rmin * std::pow(ratio, t))));
    }
    std::array<Real, Dim> lo{}, hi{};
    std::array<bool, Dim> per{};
    for (int d = 0; d < Dim; ++d) {
        hi[d] = 1;
        per[d] = periodic;
    }
    c.box = Box<Dim, Real>::make(lo, hi, per);
    return c;
}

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
void expectMatchesAllPairs(const Points<Dim, Real>& c, const std::string& what, bool severalLevels = true) {
    sph::AllPairsSearch<Dim, Real> ref;
    sph::MultilevelCellSearch<Dim, Real> ml;
    ref.build(c.view(), c.box);
    ml.build(c.view(), c.box);
    if (severalLevels) {
        EXPECT_GE(ml.levelCount(), 3u) << what << ": the radii should span several levels";
    }
    for (const ListKind kind : {ListKind::Full, ListKind::Half}) {
        NeighbourList a, b;
        ref.neighbours(a, kind);
        ml.neighbours(b, kind);
        ASSERT_EQ(b.particleCount(), c.r.size());
        EXPECT_GT(a.pairCount(), c.r.size()) << what << ": the input should give neighbours";
        EXPECT_EQ(rowSets(b), rowSets(a))
            << what << (kind == ListKind::Half ? ", half list" : ", full list") << ", Dim " << Dim;
    }
}

template <int Dim>
void everyFamily(std::size_t n) {
    for (const double ratio : {10.0, 100.0})
        for (const Spread spread : {Spread::Random, Spread::Graded})
            for (const bool periodic : {false, true}) {
                const std::string what = "ratio " + std::to_string(ratio) +
                                         (spread == Spread::Random ? ", random radii" : ", graded radii") +
                                         (periodic ? ", periodic" : ", bounded");
                expectMatchesAllPairs(cloud<Dim>(n, ratio, spread, periodic, 17u + Dim), what);
            }
}

} // namespace

TEST(SearchMultilevel, MatchesAllPairs1D) {
    everyFamily<1>(600);
}
TEST(SearchMultilevel, MatchesAllPairs2D) {
    everyFamily<2>(1200);
}
TEST(SearchMultilevel, MatchesAllPairs3D) {
    everyFamily<3>(2000);
}

// The scan's portable and AVX2 paths too (AVX-512 runs above where the CPU has it), and single precision.
TEST(SearchMultilevel, EveryScanPathAndFloatMatchAllPairs) {
    for (const sph::ScanIsa isa : {sph::ScanIsa::Portable, sph::ScanIsa::Avx2, sph::ScanIsa::Avx512}) {
        sph::setScanIsaLimit(isa);
        expectMatchesAllPairs(cloud<3>(1500, 30, Spread::Random, true, 5), "3-D periodic, capped scan");
        expectMatchesAllPairs(cloud<3, float>(1500, 30, Spread::Graded, true, 6), "3-D float periodic");
        expectMatchesAllPairs(cloud<2, float>(1000, 100, Spread::Random, false, 7), "2-D float");
    }
    sph::setScanIsaLimit(sph::ScanIsa::Avx512);
}

// Only part of the axes periodic, and an open box (the search takes the points' extent).
TEST(SearchMultilevel, MixedPeriodicAndOpenAxes) {
    auto c = cloud<3>(2000, 20, Spread::Graded, false, 8);
    c.box.periodic = {false, true, false};
    expectMatchesAllPairs(c, "periodic along y only");
    c.box = Box<3>::unbounded();
    expectMatchesAllPairs(c, "open box");
}

// At uniform h there is one level, and the list is the sorted-cell list, row for row and in the same order.
TEST(SearchMultilevel, UniformRadiusIsTheSortedCellList) {
    for (const bool periodic : {false, true}) {
        const auto c = cloud<3>(3000, 1, Spread::Random, periodic, 9);
        sph::MultilevelCellSearch<3> ml;
        sph::SortedCellSearch<3> sc;
        ml.build(c.view(), c.box);
        sc.build(c.view(), c.box);
        EXPECT_EQ(ml.levelCount(), 1u);
        for (const ListKind kind : {ListKind::Full, ListKind::Half}) {
            NeighbourList a, b;
            ml.neighbours(a, kind);
            sc.neighbours(b, kind);
            EXPECT_EQ(a.offsets, b.offsets);
            EXPECT_TRUE(a.indices == b.indices);
        }
        expectMatchesAllPairs(c, "uniform", false);
    }
}

// Two radii an exact factor of 2 apart on a binary lattice: pairs exactly at either radius are excluded, one ulp
// inside they count, whichever of the two particles carries the larger radius.
TEST(SearchMultilevel, PairsAtTheSupportRadiusAcrossLevels) {
    Points<2, double> c;
    for (int i = 0; i < 16; ++i)
        for (int j = 0; j < 16; ++j) {
            c.x[0].push_back(i * 0.0625);
            c.x[1].push_back(j * 0.0625);
            c.r.push_back((i + j) % 5 == 0 ? 0.125 : 0.0625);
        }
    c.box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    expectMatchesAllPairs(c, "radii at lattice distances", false);
    for (auto& r : c.r)
        r *= 1 + 1e-12;
    expectMatchesAllPairs(c, "radii one ulp beyond lattice distances", false);
}

TEST(SearchMultilevel, ListDoesNotDependOnTheThreadCount) {
    const auto c = cloud<3>(4000, 50, Spread::Graded, true, 10);
    const int saved = omp_get_max_threads();
    std::vector<NeighbourList> lists;
    for (const int threads : {1, 2, 3}) {
        omp_set_num_threads(threads);
        sph::MultilevelCellSearch<3> ml;
        ml.build(c.view(), c.box);
        lists.emplace_back();
        ml.neighbours(lists.back());
    }
    omp_set_num_threads(saved);
    for (std::size_t k = 1; k < lists.size(); ++k) {
        EXPECT_EQ(lists[k].offsets, lists[0].offsets);
        EXPECT_TRUE(lists[k].indices == lists[0].indices); // the same order, not only the same sets
    }
}

TEST(SearchMultilevel, IsASceneSearch) {
    EXPECT_EQ(sph::parseSearchType("multilevel_cells"), sph::SearchType::MultilevelCells);
    EXPECT_EQ(sph::searchName(sph::SearchType::MultilevelCells), "multilevel_cells");
}
