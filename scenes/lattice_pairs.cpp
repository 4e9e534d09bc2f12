/// @file
/// @brief Pair counts of lattice boxes (scenes/lattice_pairs.hpp).
#include "scenes/lattice_pairs.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

namespace sph::scene_detail {
namespace {

// The images of b along an axis: itself, and one period either way on a periodic axis.
std::vector<double> images(double period) {
    if (period > 0) return {-period, 0.0, period};
    return {0.0};
}

// Per axis, the displacements x_b - x_a within (-R, R) and how many index pairs have each (one lattice step).
std::vector<std::pair<double, double>> axisDisplacements(const LatticeBox& a, const LatticeBox& b, std::size_t d,
                                                         double R, double period) {
    std::vector<std::pair<double, double>> out;
    const double s = a.step[d];
    for (const double shift : images(period)) {
        const double base = b.origin[d] - a.origin[d] + shift;
        const auto k0 = static_cast<std::int64_t>(std::ceil((-R - base) / s - 1e-9));
        const auto k1 = static_cast<std::int64_t>(std::floor((R - base) / s + 1e-9));
        for (std::int64_t k = k0; k <= k1; ++k) {
            const double m = static_cast<double>(std::max<std::int64_t>(
                0, std::min(a.n[d], b.n[d] - k) - std::max<std::int64_t>(0, -k))); // i and i + k both in range
            if (m > 0) out.emplace_back(base + static_cast<double>(k) * s, m);
        }
    }
    return out;
}

// Points exactly at the support radius count half: round-off in the positions decides them in the run.
double ballWeight(double r2, double R2) {
    if (r2 < R2 * (1 - 1e-9)) return 1;
    if (r2 < R2 * (1 + 1e-9)) return 0.5;
    return 0;
}

double latticePairs(const LatticeBox& a, const LatticeBox& b, int dim, const std::array<double, 3>& period, double R) {
    std::array<std::vector<std::pair<double, double>>, 3> ax;
    for (std::size_t d = 0; d < 3; ++d)
        ax[d] = d < static_cast<std::size_t>(dim) ? axisDisplacements(a, b, d, R, period[d])
                                                  : std::vector<std::pair<double, double>>{{0.0, 1.0}};
    const double R2 = R * R, tiny = 1e-18 * R2;
    double pairs = 0;
    for (const auto& [dx, mx] : ax[0])
        for (const auto& [dy, my] : ax[1]) {
            const double r2xy = dx * dx + dy * dy;
            if (r2xy > R2 * (1 + 1e-9)) continue;
            for (const auto& [dz, mz] : ax[2]) {
                const double r2 = r2xy + dz * dz;
                if (r2 <= tiny) continue; // the point itself (i = j)
                pairs += ballWeight(r2, R2) * mx * my * mz;
            }
        }
    return pairs;
}

// Uniform densities: per axis the pairs per unit displacement are the overlap of a's extent with b's shifted back.
double axisDensity(const LatticeBox& a, const LatticeBox& b, std::size_t d, double delta, double period) {
    auto extent = [&](const LatticeBox& x) {
        if (x.cloud) return std::pair{x.origin[d], x.origin[d] + x.extent[d]};
        const double lo = x.origin[d] - 0.5 * x.step[d];
        return std::pair{lo, lo + static_cast<double>(x.n[d]) * x.step[d]};
    };
    const auto [alo, ahi] = extent(a);
    const auto [blo, bhi] = extent(b);
    double sum = 0;
    for (const double shift : images(period))
        sum += std::max(0.0, std::min(ahi, bhi + shift - delta) - std::max(alo, blo + shift - delta));
    return sum / (a.step[d] * b.step[d]);
}

double densityPairs(const LatticeBox& a, const LatticeBox& b, int dim, const std::array<double, 3>& period, double R) {
    const int m = dim == 3 ? 24 : 64; // midpoint cells per axis over [-R, R]
    const double w = 2 * R / m;
    const std::size_t D = static_cast<std::size_t>(dim);
    std::array<std::vector<double>, 3> f;
    for (std::size_t d = 0; d < 3; ++d) {
        f[d].assign(static_cast<std::size_t>(m), d < D ? 0.0 : 1.0);
        if (d < D)
            for (int q = 0; q < m; ++q)
                f[d][static_cast<std::size_t>(q)] = axisDensity(a, b, d, -R + (q + 0.5) * w, period[d]);
    }
    auto centre = [&](int q) { return -R + (q + 0.5) * w; };
    const int my = dim >= 2 ? m : 1, mz = dim >= 3 ? m : 1;
    double pairs = 0;
    for (int i = 0; i < m; ++i)
        for (int j = 0; j < my; ++j)
            for (int k = 0; k < mz; ++k) {
                const double x = centre(i), y = dim >= 2 ? centre(j) : 0, z = dim >= 3 ? centre(k) : 0;
                if (x * x + y * y + z * z >= R * R) continue;
                pairs += f[0][static_cast<std::size_t>(i)] * f[1][static_cast<std::size_t>(dim >= 2 ? j : 0)] *
                         f[2][static_cast<std::size_t>(dim >= 3 ? k : 0)];
            }
    return pairs * std::pow(w, dim);
}

} // namespace

double countPairs(const LatticeBox& a, const LatticeBox& b, int dim, const std::array<double, 3>& period) {
    const double R = std::max(a.radius, b.radius);
    if (!(R > 0)) return 0;
    bool sameLattice = !a.cloud && !b.cloud;
    for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
        sameLattice = sameLattice && std::abs(a.step[d] - b.step[d]) <= 1e-9 * a.step[d];
    const double pairs = sameLattice ? latticePairs(a, b, dim, period, R) : densityPairs(a, b, dim, period, R);
    return a.weight * b.weight * pairs;
}

double countPairs(const std::vector<LatticeBox>& rows, const std::vector<LatticeBox>& all, int dim,
                  const std::array<double, 3>& period) {
    double pairs = 0;
    for (const LatticeBox& a : rows)
        for (const LatticeBox& b : all)
            pairs += countPairs(a, b, dim, period);
    return pairs;
}

} // namespace sph::scene_detail
