#pragma once
/// @file
/// @brief A uniform grid of cells no smaller than the largest support radius, so every neighbour of a particle lies
/// in its own cell or one of the 3^Dim around it. Shared by the linked-list and sorted-cell searches.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/box.hpp"
#include "search/point_set.hpp"

namespace sph {

/// @brief The smallest cell width of a search over p whose largest support radius is rmax: the frame's largest radius
/// when p is a domain of a larger store (SearchFrame), 1 when there is no support.
template <int Dim, class Real>
Real cellWidth(const PointSet<Dim, Real>& p, Real rmax) {
    if (p.frame) rmax = p.frame->rmax;
    return rmax > 0 ? rmax : Real(1);
}

template <int Dim, class Real>
struct CellGrid {
    std::array<Real, Dim> origin{};
    std::array<Real, Dim> inverseCellSize{};
    std::array<std::int64_t, Dim> count{};
    std::array<bool, Dim> periodic{};
    /// How many cells away a neighbour can sit on each axis (1 when cells are at least R wide; k when axis cells
    /// are split k-fold, see splitAxis).
    std::array<int, Dim> reach = filled(1);

    static constexpr std::array<int, Dim> filled(int v) {
        std::array<int, Dim> a{};
        for (auto& x : a)
            x = v;
        return a;
    }

    std::size_t cellCount() const {
        std::size_t c = 1;
        for (int d = 0; d < Dim; ++d)
            c *= static_cast<std::size_t>(count[d]);
        return c;
    }

    /// @brief Lays cells over the box (over the points' extent on open axes, or their frame's), with cells at least
    /// `minCell` wide and at most about `maxCells` of them (cells grow when the support is tiny against the domain).
    static CellGrid make(const PointSet<Dim, Real>& p, const Box<Dim, Real>& box, Real minCell, std::size_t maxCells) {
        CellGrid g;
        std::array<Real, Dim> lo{}, hi{};
        for (int d = 0; d < Dim; ++d) {
            if (box.bounded(d)) {
                lo[d] = box.lo[d];
                hi[d] = box.hi[d];
            } else if (p.frame) {
                lo[d] = p.frame->lo[d];
                hi[d] = p.frame->hi[d];
            } else {
                lo[d] = p.n ? p.x[d][0] : Real(0);
                hi[d] = lo[d];
                for (std::size_t i = 0; i < p.n; ++i) {
                    lo[d] = std::min(lo[d], p.x[d][i]);
                    hi[d] = std::max(hi[d], p.x[d][i]);
                }
            }
            g.periodic[d] = box.periodic[d];
        }
        Real cell = minCell;
        for (;;) {
            std::size_t total = 1;
            for (int d = 0; d < Dim; ++d) {
                const Real L = hi[d] - lo[d];
                g.count[d] = std::max<std::int64_t>(1, static_cast<std::int64_t>(std::floor(L / cell)));
                total *= static_cast<std::size_t>(g.count[d]);
            }
            if (total <= std::max<std::size_t>(maxCells, 1)) break;
            cell *= Real(1.25);
        }
        for (int d = 0; d < Dim; ++d) {
            g.origin[d] = lo[d];
            const Real L = hi[d] - lo[d];
            // On periodic axes the cells tile the box exactly; elsewhere any width >= cell works.
            const Real width = g.periodic[d] ? L / static_cast<Real>(g.count[d]) : cell;
            g.inverseCellSize[d] = Real(1) / width;
        }
        return g;
    }

    /// @brief Splits the cells of axis d k-fold (each at least R/k wide, reach k): a particle's candidates along
    /// that axis then span (2 + 1/k) R instead of 3 R.
    void splitAxis(int d, int k) {
        count[d] *= k;
        inverseCellSize[d] *= static_cast<Real>(k);
        reach[d] *= k;
    }

    std::int64_t coordinate(Real x, int d) const {
        const auto c = static_cast<std::int64_t>((x - origin[d]) * inverseCellSize[d]);
        return std::clamp<std::int64_t>(c, 0, count[d] - 1);
    }

    /// @brief Row-major linear cell index, axis 0 fastest.
    std::size_t linear(const std::array<std::int64_t, Dim>& c) const {
        std::size_t k = 0;
        for (int d = Dim - 1; d >= 0; --d)
            k = k * static_cast<std::size_t>(count[d]) + static_cast<std::size_t>(c[d]);
        return k;
    }

    std::array<std::int64_t, Dim> cellOf(const PointSet<Dim, Real>& p, std::size_t i) const {
        std::array<std::int64_t, Dim> c{};
        for (int d = 0; d < Dim; ++d)
            c[d] = coordinate(p.x[d][i], d);
        return c;
    }

    static constexpr int kMaxReach = 2;
    using Coordinates = std::array<std::int64_t, 2 * kMaxReach + 1>;

    /// @brief The distinct neighbour coordinates of cell coordinate c on axis d (c-reach .. c+reach, wrapped on a
    /// periodic axis, clipped otherwise), in increasing order of offset.
    int neighbourCoordinates(std::int64_t c, int d, Coordinates& out) const {
        const std::int64_t n = count[d];
        const int r = reach[d];
        int k = 0;
        if (periodic[d] && n <= 2 * r + 1) {
            for (std::int64_t q = 0; q < n; ++q)
                out[static_cast<std::size_t>(k++)] = q;
            return k;
        }
        for (std::int64_t q = c - r; q <= c + r; ++q) {
            if (periodic[d])
                out[static_cast<std::size_t>(k++)] = (q + n) % n;
            else if (q >= 0 && q < n)
                out[static_cast<std::size_t>(k++)] = q;
        }
        return k;
    }

    /// @brief Calls f(linearCell) for every distinct cell neighbouring (or equal to) cell c.
    template <class F>
    void forEachNeighbourCell(const std::array<std::int64_t, Dim>& c, F&& f) const {
        std::array<Coordinates, Dim> nb{};
        std::array<int, Dim> nn{};
        for (int d = 0; d < Dim; ++d)
            nn[d] = neighbourCoordinates(c[d], d, nb[d]);
        std::array<int, Dim> idx{};
        for (;;) {
            std::array<std::int64_t, Dim> q{};
            for (int d = 0; d < Dim; ++d)
                q[d] = nb[d][static_cast<std::size_t>(idx[d])];
            f(linear(q));
            int d = 0;
            while (d < Dim && ++idx[d] == nn[d])
                idx[d++] = 0;
            if (d == Dim) break;
        }
    }
};

} // namespace sph
