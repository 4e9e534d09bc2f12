// Pair counts of lattice boxes (scenes/lattice_pairs.hpp) against the pairs of the points themselves, counted one by
// one: a box, a container (a grown box minus its inside) with a block inside it, a periodic axis; and a uniform
// density (a random block) against the ball's volume.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "scenes/lattice_pairs.hpp"

using namespace sph::scene_detail;

namespace {

struct Point {
    double x[3];
    double r;
};

void addBox(std::vector<Point>& pts, const LatticeBox& b) {
    for (std::int64_t i = 0; i < b.n[0]; ++i)
        for (std::int64_t j = 0; j < b.n[1]; ++j)
            for (std::int64_t k = 0; k < b.n[2]; ++k)
                pts.push_back({{b.origin[0] + static_cast<double>(i) * b.step[0],
                                b.origin[1] + static_cast<double>(j) * b.step[1],
                                b.origin[2] + static_cast<double>(k) * b.step[2]},
                               b.radius});
}

// Ordered pairs i != j within max(R_i, R_j), the minimum image on axes of period > 0.
double brute(const std::vector<Point>& pts, const std::array<double, 3>& period) {
    double pairs = 0;
    for (std::size_t i = 0; i < pts.size(); ++i)
        for (std::size_t j = 0; j < pts.size(); ++j) {
            if (i == j) continue;
            double r2 = 0;
            for (int d = 0; d < 3; ++d) {
                double dx = pts[i].x[d] - pts[j].x[d];
                if (period[d] > 0) dx -= period[d] * std::round(dx / period[d]);
                r2 += dx * dx;
            }
            const double R = std::max(pts[i].r, pts[j].r);
            pairs += r2 < R * R ? 1 : 0;
        }
    return pairs;
}

LatticeBox box(std::array<double, 3> origin, std::array<std::int64_t, 3> n, double step, double radius) {
    LatticeBox b;
    b.origin = origin, b.n = n, b.step = {step, step, step}, b.radius = radius;
    return b;
}

} // namespace

TEST(LatticePairs, ABoxCountsItsPairsExactly) {
    const std::array<double, 3> none{0, 0, 0};
    for (int dim = 1; dim <= 3; ++dim) {
        LatticeBox b = box({0.05, 0.05, 0.05}, {9, dim >= 2 ? 7 : 1, dim >= 3 ? 5 : 1}, 0.1, 0.2 * 1.3);
        std::vector<Point> pts;
        addBox(pts, b);
        EXPECT_DOUBLE_EQ(countPairs(b, b, dim, none), brute(pts, none)) << dim << "-D";
    }
}

TEST(LatticePairs, AContainerAroundABlockOfAnotherRadius) {
    // 2-D: the grown box 10 x 8 minus the inside 6 x 6 (two layers on x both sides and y below), a fluid block of
    // 4 x 3 in the inside's corner with a larger support.
    const std::array<double, 3> none{0, 0, 0};
    const double s = 0.1;
    LatticeBox grown = box({0.05, 0.05, 0}, {10, 8, 1}, s, 0.25);
    LatticeBox inside = box({0.25, 0.25, 0}, {6, 6, 1}, s, 0.25);
    inside.weight = -1;
    LatticeBox fluid = box({0.25, 0.25, 0}, {4, 3, 1}, s, 0.32);
    std::vector<Point> pts;
    addBox(pts, fluid);
    for (std::int64_t i = 0; i < 10; ++i)
        for (std::int64_t j = 0; j < 8; ++j)
            if (!(i >= 2 && i < 8 && j >= 2))
                pts.push_back({{0.05 + static_cast<double>(i) * s, 0.05 + j * s, 0}, 0.25});
    const std::vector<LatticeBox> all{grown, inside, fluid};
    EXPECT_DOUBLE_EQ(countPairs(all, all, 2, none), brute(pts, none));
}

TEST(LatticePairs, APeriodicAxisWrapsThePairs) {
    const std::array<double, 3> period{1.0, 0, 0};
    LatticeBox b = box({0.05, 0.05, 0}, {10, 4, 1}, 0.1, 0.25);
    std::vector<Point> pts;
    addBox(pts, b);
    EXPECT_DOUBLE_EQ(countPairs(b, b, 2, period), brute(pts, period));
}

TEST(LatticePairs, AUniformDensityCountsTheBallsVolume) {
    // A random cloud of N points filling a periodic cube: every point sees the density N / V over the ball, so the
    // pairs are N^2 / V x (4/3) pi R^3; the quadrature of the ball (24 cells per axis) to a per cent.
    const std::array<double, 3> period{10, 10, 10};
    LatticeBox c;
    const double n = 8000, R = 1.3;
    c.cloud = true, c.origin = {0, 0, 0}, c.extent = {10, 10, 10}, c.step = {0.5, 0.5, 0.5}, c.radius = R; // 20^3
    const double expected = n * n / 1000 * 4.0 / 3.0 * M_PI * R * R * R;
    EXPECT_NEAR(countPairs(c, c, 3, period) / expected, 1.0, 0.01);
}
