#include "search/verlet_list.hpp"

#include <algorithm>
#include <cmath>
#include <string>

namespace sph {

template <int Dim, class Real>
VerletListSearch<Dim, Real>::VerletListSearch(Real skin) : skin_(skin) {
    if (!(skin > 0) || !std::isfinite(skin))
        throw InvalidArgument("VerletListSearch: skin must be positive and finite, got " + std::to_string(skin));
}

template <int Dim, class Real>
bool VerletListSearch<Dim, Real>::stale(const PointSet<Dim, Real>& p, const Box<Dim, Real>& box) const {
    if (!built_ || p.n != r0_.size()) return true;
    for (int d = 0; d < Dim; ++d)
        if (box.lo[d] != box_.lo[d] || box.hi[d] != box_.hi[d] || box.periodic[d] != box_.periodic[d]) return true;
    Real maxDisp2 = 0, maxGrowth = 0;
#pragma omp parallel for reduction(max : maxDisp2, maxGrowth) schedule(static)
    for (std::size_t i = 0; i < p.n; ++i) {
        Real d2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const Real dx = box.minimumImage(p.x[d][i] - x0_[d][i], d);
            d2 += dx * dx;
        }
        maxDisp2 = std::max(maxDisp2, d2);
        maxGrowth = std::max(maxGrowth, p.radius[i] - r0_[i]);
    }
    // A small relative margin absorbs the round-off of the displacement itself.
    return 2 * std::sqrt(maxDisp2) + maxGrowth >= skin_ * Real(1 - 1e-6);
}

template <int Dim, class Real>
void VerletListSearch<Dim, Real>::build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box) {
    validatePoints(points, box);
    points_ = points;
    if (!stale(points, box)) return;
    box_ = box;
    inflated_.resize(points.n);
    r0_.resize(points.n);
    for (int d = 0; d < Dim; ++d)
        x0_[d].assign(points.x[d], points.x[d] + points.n);
    for (std::size_t i = 0; i < points.n; ++i) {
        r0_[i] = points.radius[i];
        inflated_[i] = points.radius[i] + skin_;
    }
    PointSet<Dim, Real> wide = points;
    wide.radius = inflated_.data();
    // The inflated radius may reach half a periodic length even when R does not: say so plainly.
    try {
        cells_.build(wide, box);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument(std::string("VerletListSearch (support radius + skin): ") + e.what());
    }
    cells_.neighbours(candidates_, ListKind::Full);
    ++rebuilds_;
    built_ = true;
}

template <int Dim, class Real>
void VerletListSearch<Dim, Real>::neighbours(NeighbourList& out, ListKind kind) {
    const auto& p = points_;
    const bool half = kind == ListKind::Half;
    assembler_.assemble(p.n, out, kind, [&](std::size_t i, RowBuffer& buf) {
        const Real ri = p.radius[i];
        const auto candidates = candidates_.neighbours(i);
        // Room for every candidate, then each written and kept by advancing the cursor (no branch per candidate).
        std::uint32_t* cursor = buf.reserveMore(candidates.size());
        for (std::uint32_t j : candidates) {
            *cursor = j;
            cursor += (!half || j >= i) & withinSupport(pairDistance2(box_, p, i, j), ri, p.radius[j]);
        }
        buf.commit(cursor);
    });
}

template class VerletListSearch<1, double>;
template class VerletListSearch<2, double>;
template class VerletListSearch<3, double>;
template class VerletListSearch<1, float>;
template class VerletListSearch<2, float>;
template class VerletListSearch<3, float>;

} // namespace sph
