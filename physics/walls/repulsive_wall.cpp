#include "physics/walls/repulsive_wall.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "core/parallel.hpp"
#include "physics/describe.hpp"

namespace sph {

// The wall points binned in cubes of side r0, sorted by cell key; a fluid particle looks in the 3^Dim cells around its
// own. Points within r0 of a periodic face are also entered shifted by one period, so no query needs to wrap.
struct RepulsiveWall::Grid {
    double cell = 1;
    std::array<double, 3> origin{0, 0, 0};
    std::array<std::int64_t, 3> extent{1, 1, 1};
    std::vector<std::int64_t> keys;            // sorted, one per point
    std::vector<std::array<double, 3>> sorted; // the points (with periodic images) in key order

    std::array<std::int64_t, 3> cellOf(const double* x, int dim) const {
        std::array<std::int64_t, 3> c{0, 0, 0};
        for (int d = 0; d < dim; ++d)
            c[static_cast<std::size_t>(d)] =
                static_cast<std::int64_t>(std::floor((x[d] - origin[static_cast<std::size_t>(d)]) / cell));
        return c;
    }
    std::int64_t key(const std::array<std::int64_t, 3>& c) const {
        return (c[2] * extent[1] + c[1]) * extent[0] + c[0];
    }
};

std::string RepulsiveWall::describe() const {
    return "D=" + formatNumber(strength) + " r0=" + formatNumber(range) + " n=" + std::to_string(n1) + "," +
           std::to_string(n2) + ", " + std::to_string(points ? points->size() : 0) + " wall points";
}

std::vector<FieldUse> RepulsiveWall::fields() const {
    return {{field::acceleration, FieldKind::Vector, false},
            rateOf(field::acceleration, FieldKind::Vector, field::velocity)};
}

void RepulsiveWall::validate() const {
    if (!(strength > 0 && std::isfinite(strength)))
        throw InvalidArgument("repulsive_wall: strength D = " + std::to_string(strength) +
                              " must be > 0 (of the order of the largest speed squared, e.g. 5 g H)");
    if (!(range > 0 && std::isfinite(range)))
        throw InvalidArgument("repulsive_wall: range r0 = " + std::to_string(range) +
                              " must be > 0 (the initial particle spacing, usually)");
    if (!(n1 > n2 && n2 > 0))
        throw InvalidArgument("repulsive_wall: the exponents need n1 > n2 > 0 (12 and 4), got " + std::to_string(n1) +
                              " and " + std::to_string(n2));
    if (!points || points->empty())
        throw InvalidArgument("repulsive_wall: no wall points (give a particle block with boundary = \"repulsive\")");
}

template <int Dim, class Real>
void RepulsiveWall::run(const PassContext<Dim, Real>& ctx) const {
    if (!grid_) {
        auto g = std::make_shared<Grid>();
        g->cell = range;
        std::vector<std::array<double, 3>> all = *points;
        for (int d = 0; d < Dim; ++d) { // periodic images of the points near a periodic face
            if (!ctx.box.periodic[d]) continue;
            const double lo = double(ctx.box.lo[d]), hi = double(ctx.box.hi[d]), period = hi - lo;
            const std::size_t count = all.size();
            for (std::size_t k = 0; k < count; ++k) {
                auto q = all[k];
                const auto dd = static_cast<std::size_t>(d);
                if (q[dd] - lo < range)
                    q[dd] += period, all.push_back(q);
                else if (hi - q[dd] < range)
                    q[dd] -= period, all.push_back(q);
            }
        }
        std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};
        for (int d = 0; d < Dim; ++d) {
            const auto dd = static_cast<std::size_t>(d);
            lo[dd] = hi[dd] = all[0][dd];
            for (const auto& q : all)
                lo[dd] = std::min(lo[dd], q[dd]), hi[dd] = std::max(hi[dd], q[dd]);
            g->origin[dd] = lo[dd] - 2 * range; // one empty cell either side: every query cell index stays >= 0
            g->extent[dd] = static_cast<std::int64_t>(std::floor((hi[dd] - g->origin[dd]) / range)) + 3;
        }
        std::vector<std::pair<std::int64_t, std::size_t>> order;
        for (std::size_t k = 0; k < all.size(); ++k)
            order.emplace_back(g->key(g->cellOf(all[k].data(), Dim)), k);
        std::sort(order.begin(), order.end());
        for (const auto& [key, k] : order)
            g->keys.push_back(key), g->sorted.push_back(all[k]);
        grid_ = std::move(g);
    }
    const Grid& g = *grid_;
    auto& p = ctx.particles;
    const auto x = std::as_const(p).positions();
    const auto a = p.vector(field::acceleration);
    const std::int64_t nf = static_cast<std::int64_t>(ctx.movingCount());
    const double r0 = range, D = strength;
    parallelFor(0, nf, [&](std::int64_t ii) {
        const auto i = static_cast<std::size_t>(ii);
        double xi[3] = {0, 0, 0};
        for (int d = 0; d < Dim; ++d)
            xi[d] = double(x[d][i]);
        const auto c = g.cellOf(xi, Dim);
        bool outside = false;
        for (int d = 0; d < Dim; ++d) {
            const auto dd = static_cast<std::size_t>(d);
            outside = outside || c[dd] < 1 || c[dd] + 1 >= g.extent[dd];
        }
        if (outside) return; // farther than r0 from every wall point
        double acc[3] = {0, 0, 0};
        std::array<std::int64_t, 3> q = c;
        const int span[3] = {1, Dim > 1 ? 1 : 0, Dim > 2 ? 1 : 0};
        for (int dz = -span[2]; dz <= span[2]; ++dz)
            for (int dy = -span[1]; dy <= span[1]; ++dy) {
                q[1] = c[1] + dy, q[2] = c[2] + dz;
                // The three cells along axis 0 are consecutive keys: one range.
                q[0] = c[0] - 1;
                const std::int64_t k0 = g.key(q), k1 = k0 + 2;
                auto it = std::lower_bound(g.keys.begin(), g.keys.end(), k0);
                for (; it != g.keys.end() && *it <= k1; ++it) {
                    const auto& w = g.sorted[static_cast<std::size_t>(it - g.keys.begin())];
                    double dx[3] = {0, 0, 0}, r2 = 0;
                    for (int d = 0; d < Dim; ++d)
                        dx[d] = xi[d] - w[static_cast<std::size_t>(d)], r2 += dx[d] * dx[d];
                    if (!(r2 < r0 * r0) || r2 <= 0) continue;
                    const double s2 = r0 * r0 / r2; // (r0/r)^2
                    const double f = D * (std::pow(s2, 0.5 * n1) - std::pow(s2, 0.5 * n2)) / r2;
                    for (int d = 0; d < Dim; ++d)
                        acc[d] += f * dx[d];
                }
            }
        for (int d = 0; d < Dim; ++d)
            a[d][i] += Real(acc[d]);
    });
}

template void RepulsiveWall::run<1, double>(const PassContext<1, double>&) const;
template void RepulsiveWall::run<2, double>(const PassContext<2, double>&) const;
template void RepulsiveWall::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
