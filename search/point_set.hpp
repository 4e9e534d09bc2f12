#pragma once
/// @file
/// @brief What a neighbour search reads: positions and per-particle support radii, plus the one pair rule.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <span>
#include <string>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/particles.hpp"

namespace sph {

/// @brief The whole store a PointSet is part of, for a domain of a distributed run (distributed/): its extent on the
/// open axes, its largest support radius and its particle count. A cell search lays its grid by these instead of the
/// part's own, so a domain's cells, and the order of its rows, are the whole store's.
template <int Dim, class Real>
struct SearchFrame {
    std::array<Real, Dim> lo{}, hi{};
    Real rmax = 0;
    std::size_t n = 0;
    /// For the multilevel cells, whose levels come from statistics of the radii: `reduce(values, op)` replaces this
    /// part's values by the whole store's (op: the minimum, maximum or sum over the parts, element by element);
    /// `wholeIndex[i]` is point i's index in the whole store (its id) and `copies[i]` whether it is a copy of another
    /// part's point, which that part counts (null: none is).
    enum class Reduce { Min, Max, Sum };
    std::function<void(std::span<double> values, Reduce op)> reduce;
    const std::int64_t* wholeIndex = nullptr;
    const std::uint8_t* copies = nullptr;
};

/// @brief A read-only view of n points: Dim coordinate arrays and the support radius R_i of each point.
template <int Dim, class Real>
struct PointSet {
    std::size_t n = 0;
    std::array<const Real*, Dim> x{};
    const Real* radius = nullptr;
    const SearchFrame<Dim, Real>* frame = nullptr; ///< the whole store's frame (a distributed run's domain), or none

    /// @brief View over a particle store's positions with radii given separately (e.g. kappa * h).
    static PointSet of(const Particles<Dim, Real>& p, std::span<const Real> radius) {
        if (radius.size() != p.size())
            throw InvalidArgument("PointSet: " + std::to_string(radius.size()) + " radii for " +
                                  std::to_string(p.size()) + " particles");
        return {p.size(), p.positions(), radius.data()};
    }
};

/// @brief Squared minimum-image distance between points i and j. Every variant evaluates exactly this expression
/// (axis 0 first), so that all of them agree bit for bit on pairs at the support radius.
template <int Dim, class Real>
inline Real pairDistance2(const Box<Dim, Real>& box, const PointSet<Dim, Real>& p, std::size_t i, std::size_t j) {
    Real d2 = 0;
    for (int d = 0; d < Dim; ++d) {
        const Real dx = box.minimumImage(p.x[d][i] - p.x[d][j], d);
        d2 += dx * dx;
    }
    return d2;
}

/// @brief The pair rule: d2 < max(R_i, R_j)^2.
template <class Real>
inline bool withinSupport(Real d2, Real ri, Real rj) {
    const Real r = ri > rj ? ri : rj;
    return d2 < r * r;
}

/// The particle-by-particle check of validatePoints: throws for the first particle at fault; returns the largest
/// radius.
template <int Dim, class Real>
Real checkPointsOneByOne(const PointSet<Dim, Real>& p, const Box<Dim, Real>& box) {
    Real rmax = 0;
    for (std::size_t i = 0; i < p.n; ++i) {
        const Real r = p.radius[i];
        if (!(r > 0) || !std::isfinite(r))
            throw InvalidState("neighbour search: particle " + std::to_string(i) + " has support radius " +
                               std::to_string(r) + "; radii must be positive and finite");
        rmax = r > rmax ? r : rmax;
        for (int d = 0; d < Dim; ++d) {
            const Real xd = p.x[d][i];
            if (!std::isfinite(xd))
                throw InvalidState("neighbour search: particle " + std::to_string(i) +
                                   " has a non-finite coordinate "
                                   "on axis " +
                                   std::to_string(d));
            if (!box.bounded(d)) continue;
            const bool outside =
                box.periodic[d] ? (xd < box.lo[d] || xd >= box.hi[d]) : (xd < box.lo[d] || xd > box.hi[d]);
            if (outside)
                throw InvalidState("neighbour search: particle " + std::to_string(i) + " at x[" + std::to_string(d) +
                                   "] = " + std::to_string(xd) + " lies outside the box [" + std::to_string(box.lo[d]) +
                                   ", " + std::to_string(box.hi[d]) +
                                   (box.periodic[d] ? ") (periodic: wrap positions "
                                                      "with Box::wrap first)"
                                                    : "] (remove it or enlarge the box)"));
        }
    }
    return rmax;
}

/// @brief Checks the input every variant relies on; throws InvalidState naming the particle and the rule broken.
/// Positions must be finite; on a bounded axis inside [lo, hi] ([lo, hi) when periodic); radii positive and finite;
/// on a periodic axis the largest radius below half the box length (so the minimum image is the only image).
template <int Dim, class Real>
void validatePoints(const PointSet<Dim, Real>& p, const Box<Dim, Real>& box) {
    // The common case first, without branches (vectorised): every radius positive and finite, every coordinate
    // within its bounded axis (non-finite ones fail the comparisons), the largest radius. Only when something fails
    // does the loop below look for the first particle at fault and say what is wrong.
    std::int64_t ok = -1;
    Real rmax4[4] = {0, 0, 0, 0};
    for (std::size_t i = 0; i < p.n; ++i) {
        const Real r = p.radius[i];
        ok &= (r > 0) & (r <= std::numeric_limits<Real>::max()) ? -1 : 0;
        rmax4[i % 4] = r > rmax4[i % 4] ? r : rmax4[i % 4];
    }
    for (int d = 0; d < Dim; ++d) {
        const Real* __restrict x = p.x[d];
        const Real lo = box.bounded(d) ? box.lo[d] : -std::numeric_limits<Real>::max();
        const Real hi = box.bounded(d) ? box.hi[d] : std::numeric_limits<Real>::max();
        if (box.bounded(d) && box.periodic[d])
            for (std::size_t i = 0; i < p.n; ++i)
                ok &= (x[i] >= lo) & (x[i] < hi) ? -1 : 0;
        else
            for (std::size_t i = 0; i < p.n; ++i)
                ok &= (x[i] >= lo) & (x[i] <= hi) ? -1 : 0;
    }
    Real rmax = std::max(std::max(rmax4[0], rmax4[1]), std::max(rmax4[2], rmax4[3]));
    if (ok == 0) rmax = checkPointsOneByOne(p, box);
    for (int d = 0; d < Dim; ++d)
        if (box.periodic[d] && !(2 * rmax < box.length(d)))
            throw InvalidArgument("neighbour search: support radius " + std::to_string(rmax) +
                                  " is not below half the periodic length " + std::to_string(box.length(d)) +
                                  " of axis " + std::to_string(d) + "; enlarge the box or reduce h");
}

} // namespace sph
