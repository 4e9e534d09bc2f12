// The convex-hull shell (search/convex_hull_shell.hpp), the lecture's fourth NNPS method: against a brute-force
// construction of the same hull on random clouds (a mapped candidate is a hull vertex iff it lies in no simplex of
// the other mapped points and the origin: Caratheodory), the known shells of lattices, the Delaunay mean degree of a
// random cloud, the thread count, and its refusals.
#include <gtest/gtest.h>

#include <omp.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "core/error.hpp"
#include "search/convex_hull_shell.hpp"
#include "search/neighbour_search.hpp"

using namespace sph;

namespace {

template <int Dim>
struct Cloud {
    std::array<std::vector<double>, Dim> x;
    std::vector<double> radius;
    PointSet<Dim, double> points() const {
        PointSet<Dim, double> p;
        p.n = radius.size();
        for (int d = 0; d < Dim; ++d)
            p.x[d] = x[d].data();
        p.radius = radius.data();
        return p;
    }
    void add(const std::array<double, Dim>& q, double r) {
        for (int d = 0; d < Dim; ++d)
            x[d].push_back(q[d]);
        radius.push_back(r);
    }
};

// n points uniformly at random in the unit box, support radius r.
template <int Dim>
Cloud<Dim> randomCloud(std::size_t n, double r, std::uint64_t seed) {
    Cloud<Dim> c;
    std::mt19937_64 rng(seed); // as tests/search/search_test.cpp draws its clouds
    std::uniform_real_distribution<double> uniform(0, 1);
    for (std::size_t i = 0; i < n; ++i) {
        std::array<double, Dim> q{};
        for (int d = 0; d < Dim; ++d)
            q[static_cast<std::size_t>(d)] = uniform(rng);
        c.add(q, r);
    }
    return c;
}

template <int Dim>
Box<Dim, double> unitBox() {
    Box<Dim, double> box;
    for (int d = 0; d < Dim; ++d)
        box.lo[d] = 0, box.hi[d] = 1;
    return box;
}

template <int Dim>
ConvexHullShell shellOf(const Cloud<Dim>& c, const Box<Dim, double>& box, NeighbourList* candidatesOut = nullptr) {
    NeighbourSearch<Dim, double> search(SearchType::SortedCells);
    search.build(c.points(), box);
    NeighbourList candidates;
    search.neighbours(candidates, ListKind::Full);
    if (candidatesOut) *candidatesOut = candidates;
    return convexHullShell(c.points(), box, candidates);
}

// Whether q lies in the closed simplex of the Dim + 1 points s (barycentric coordinates >= -tol), or strictly inside
// (all > tol).
template <int Dim>
bool inSimplex(const std::vector<Eigen::Matrix<double, Dim, 1>>& s, const Eigen::Matrix<double, Dim, 1>& q,
               bool strict) {
    Eigen::Matrix<double, Dim, Dim> m;
    for (int k = 0; k < Dim; ++k)
        m.col(k) = s[static_cast<std::size_t>(k) + 1] - s[0];
    if (std::abs(m.determinant()) < 1e-12 * std::pow(m.norm(), Dim)) return false; // flat: contains no volume
    const Eigen::Matrix<double, Dim, 1> b = m.partialPivLu().solve(q - s[0]);
    const double b0 = 1 - b.sum(), tol = 1e-12;
    if (strict) return b0 > tol && (b.array() > tol).all();
    return b0 >= -tol && (b.array() >= -tol).all();
}

// Calls f(indices) for every (Dim + 1)-subset of 0 .. m-1 until f returns true; true if it did.
template <int Dim, class F>
bool anySimplex(std::size_t m, F&& f) {
    std::array<std::size_t, Dim + 1> k{};
    for (std::size_t a = 0; a <= Dim; ++a)
        k[a] = a;
    if (m < Dim + 1) return false;
    while (true) {
        if (f(k)) return true;
        int a = Dim;
        while (a >= 0 && k[static_cast<std::size_t>(a)] == m - (Dim + 1) + static_cast<std::size_t>(a))
            --a;
        if (a < 0) return false;
        ++k[static_cast<std::size_t>(a)];
        for (std::size_t b = static_cast<std::size_t>(a) + 1; b <= Dim; ++b)
            k[b] = k[b - 1] + 1;
    }
}

// The brute-force shell of particle i: the candidates whose mapped point lies in no simplex of the origin and the
// other mapped points; and whether the origin lies strictly inside a simplex of the mapped points.
template <int Dim>
std::pair<std::vector<std::uint32_t>, bool> bruteShell(const Cloud<Dim>& c, std::span<const std::uint32_t> row,
                                                       std::size_t i) {
    using V = Eigen::Matrix<double, Dim, 1>;
    std::vector<V> mapped{V::Zero()};
    for (std::uint32_t j : row) {
        V dx;
        for (int d = 0; d < Dim; ++d)
            dx[d] = c.x[static_cast<std::size_t>(d)][j] - c.x[static_cast<std::size_t>(d)][i];
        mapped.push_back(dx / dx.squaredNorm());
    }
    std::vector<std::uint32_t> shell;
    for (std::size_t v = 1; v < mapped.size(); ++v) {
        std::vector<V> others;
        for (std::size_t w = 0; w < mapped.size(); ++w)
            if (w != v) others.push_back(mapped[w]);
        const bool inside = anySimplex<Dim>(others.size(), [&](const auto& k) {
            std::vector<V> s;
            for (std::size_t a : k)
                s.push_back(others[a]);
            return inSimplex<Dim>(s, mapped[v], false);
        });
        if (!inside) shell.push_back(row[v - 1]);
    }
    std::sort(shell.begin(), shell.end());
    const bool surrounded = anySimplex<Dim>(mapped.size() - 1, [&](const auto& k) {
        std::vector<V> s;
        for (std::size_t a : k)
            s.push_back(mapped[a + 1]);
        return inSimplex<Dim>(s, V::Zero(), true);
    });
    return {shell, surrounded};
}

template <int Dim>
void expectBruteForceShells(std::size_t n, double r, std::size_t checked) {
    const Cloud<Dim> c = randomCloud<Dim>(n, r, 2024 + Dim);
    NeighbourList candidates;
    const ConvexHullShell hull = shellOf(c, unitBox<Dim>(), &candidates);
    std::size_t surrounded = 0;
    for (std::size_t i = 0; i < checked; ++i) {
        const auto [shell, inside] = bruteShell(c, candidates.neighbours(i), i);
        const auto got = hull.shell.neighbours(i);
        EXPECT_EQ(std::vector<std::uint32_t>(got.begin(), got.end()), shell) << "particle " << i;
        EXPECT_EQ(hull.surrounded[i] != 0, inside) << "particle " << i;
        surrounded += inside;
    }
    // Both kinds were compared: the particles near the box's faces are not surrounded, the others are.
    EXPECT_GT(surrounded, checked / 4);
    EXPECT_LT(surrounded, checked);
}

} // namespace

TEST(ConvexHullShell, MatchesABruteForceHullOnRandomClouds) {
    expectBruteForceShells<2>(400, 0.13, 400); // about 21 candidates a particle
    expectBruteForceShells<3>(600, 0.16, 120); // about 10
}

TEST(ConvexHullShell, LatticesGiveTheirDelaunayShells) {
    // dx = 0.25: exact coordinates, so a square cell's diagonal lies exactly on the hull's edge (not a vertex).
    const double dx = 0.25, r = 2.6 * dx;
    Cloud<2> square;
    for (int a = 0; a < 9; ++a)
        for (int b = 0; b < 9; ++b)
            square.add({a * dx, b * dx}, r);
    Box<2, double> box2;
    box2.lo = {-1, -1}, box2.hi = {3, 3};
    const ConvexHullShell s2 = shellOf(square, box2);
    const std::size_t centre = 4 * 9 + 4, edge = 4 * 9 + 0, corner = 0;
    const auto row = s2.shell.neighbours(centre);
    EXPECT_EQ(std::vector<std::uint32_t>(row.begin(), row.end()), (std::vector<std::uint32_t>{31, 39, 41, 49}));
    EXPECT_TRUE(s2.surrounded[centre]);
    EXPECT_FALSE(s2.surrounded[edge]) << "a particle on the lattice's edge is not enclosed";
    EXPECT_FALSE(s2.surrounded[corner]);
    EXPECT_EQ(s2.shell.count(edge), 3u); // its two neighbours along the edge and the one inwards
    EXPECT_EQ(s2.shell.count(corner), 2u);

    Cloud<3> cubic;
    for (int a = 0; a < 7; ++a)
        for (int b = 0; b < 7; ++b)
            for (int c = 0; c < 7; ++c)
                cubic.add({a * dx, b * dx, c * dx}, r);
    Box<3, double> box3;
    box3.lo = {-1, -1, -1}, box3.hi = {3, 3, 3};
    const ConvexHullShell s3 = shellOf(cubic, box3);
    EXPECT_EQ(s3.shell.count(3 * 49 + 3 * 7 + 3), 6u);
    EXPECT_TRUE(s3.surrounded[3 * 49 + 3 * 7 + 3]);

    // A hexagonal lattice: 6 neighbours at one distance, none on a circle through the particle with another.
    Cloud<2> hex;
    for (int b = 0; b < 9; ++b)
        for (int a = 0; a < 9; ++a)
            hex.add({(a + 0.5 * (b % 2)) * dx, b * dx * std::sqrt(0.75)}, r);
    const ConvexHullShell sh = shellOf(hex, box2);
    EXPECT_EQ(sh.shell.count(4 * 9 + 4), 6u);
    EXPECT_TRUE(sh.surrounded[4 * 9 + 4]);
}

TEST(ConvexHullShell, RandomCloudHasTheDelaunayMeanDegree) {
    // The mean number of Delaunay neighbours of a point of a 2-D Poisson cloud is 6 (Euler's formula); the shell of an
    // interior particle is its Delaunay neighbours among its candidates, so with candidates out to 3.5 mean spacings
    // (few Delaunay edges are longer) the mean over the interior is 6 within the sampling error, about 1.3 / sqrt(N).
    const std::size_t n = 4000;
    const Cloud<2> c = randomCloud<2>(n, 3.5 / std::sqrt(double(n)), 7);
    const ConvexHullShell hull = shellOf(c, unitBox<2>());
    double sum = 0;
    std::size_t interior = 0;
    for (std::size_t i = 0; i < n; ++i) {
        const double x = c.x[0][i], y = c.x[1][i];
        if (x < 0.1 || x > 0.9 || y < 0.1 || y > 0.9) continue; // away from the box's faces
        sum += static_cast<double>(hull.shell.count(i));
        ++interior;
        EXPECT_TRUE(hull.surrounded[i]) << i;
    }
    const double mean = sum / static_cast<double>(interior);
    std::printf("2-D random cloud: mean shell %.3f over %zu interior particles\n", mean, interior);
    EXPECT_NEAR(mean, 6.0, 4 * 1.3 / std::sqrt(static_cast<double>(interior)));
}

TEST(ConvexHullShell, OneDimensionalShellIsTheNearestOnEachSide) {
    Cloud<1> line;
    for (double x : {0.0, 0.1, 0.25, 0.3, 0.6})
        line.add({x}, 0.5);
    Box<1, double> box;
    box.lo = {0}, box.hi = {1};
    const ConvexHullShell s = shellOf(line, box);
    const auto row = s.shell.neighbours(2); // x = 0.25: 0.1 on the left, 0.3 on the right
    EXPECT_EQ(std::vector<std::uint32_t>(row.begin(), row.end()), (std::vector<std::uint32_t>{1, 3}));
    EXPECT_TRUE(s.surrounded[2]);
    EXPECT_EQ(s.shell.count(0), 1u);
    EXPECT_FALSE(s.surrounded[0]);
}

TEST(ConvexHullShell, DoesNotDependOnTheThreadCount) {
    const Cloud<3> c = randomCloud<3>(3000, 0.12, 11);
    omp_set_num_threads(1);
    const ConvexHullShell one = shellOf(c, unitBox<3>());
    omp_set_num_threads(2);
    const ConvexHullShell two = shellOf(c, unitBox<3>());
    EXPECT_EQ(one.shell.offsets, two.shell.offsets);
    EXPECT_TRUE(std::equal(one.shell.indices.begin(), one.shell.indices.end(), two.shell.indices.begin(),
                           two.shell.indices.end()));
    EXPECT_EQ(one.surrounded, two.surrounded);
}

TEST(ConvexHullShell, RefusesWhatHasNoShell) {
    Cloud<2> c = randomCloud<2>(50, 0.3, 3);
    NeighbourList half;
    NeighbourSearch<2, double> search(SearchType::SortedCells);
    search.build(c.points(), unitBox<2>());
    search.neighbours(half, ListKind::Half);
    EXPECT_THROW(convexHullShell(c.points(), unitBox<2>(), half), InvalidArgument);

    Cloud<2> twins = c;
    twins.add({c.x[0][5], c.x[1][5]}, 0.3); // on particle 5
    try {
        shellOf(twins, unitBox<2>());
        FAIL() << "accepted two particles at one position";
    } catch (const InvalidState& e) {
        EXPECT_NE(std::string(e.what()).find("two particles at one position"), std::string::npos) << e.what();
    }

    Cloud<2> line; // a row of particles in 2-D: the candidates span no area
    for (int a = 0; a < 10; ++a)
        line.add({0.1 * a, 0.5}, 0.25);
    try {
        shellOf(line, unitBox<2>());
        FAIL() << "accepted candidates on a line";
    } catch (const InvalidState& e) {
        EXPECT_NE(std::string(e.what()).find("lie on one line"), std::string::npos) << e.what();
    }
}
