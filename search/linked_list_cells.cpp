#include "search/linked_list_cells.hpp"

namespace sph {

template <int Dim, class Real>
void LinkedListSearch<Dim, Real>::build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box) {
    validatePoints(points, box);
    points_ = points;
    box_ = box;
    Real rmax = 0;
    for (std::size_t i = 0; i < points.n; ++i)
        rmax = std::max(rmax, points.radius[i]);
    grid_ = CellGrid<Dim, Real>::make(points, box, cellWidth(points, rmax),
                                      2 * (points.frame ? points.frame->n : points.n) + 64);
    head_.assign(grid_.cellCount(), kEnd);
    next_.assign(points.n, kEnd);
    // Insert in reverse so each chain lists its particles in increasing index order.
    for (std::size_t i = points.n; i-- > 0;) {
        const std::size_t c = grid_.linear(grid_.cellOf(points, i));
        next_[i] = head_[c];
        head_[c] = static_cast<std::int64_t>(i);
    }
}

template <int Dim, class Real>
void LinkedListSearch<Dim, Real>::neighbours(NeighbourList& out, ListKind kind) {
    const auto& p = points_;
    assembler_.assemble(p.n, out, kind, [&](std::size_t i, ListAssembler::Buffer& buf) {
        const Real ri = p.radius[i];
        grid_.forEachNeighbourCell(grid_.cellOf(p, i), [&](std::size_t cell) {
            for (std::int64_t j = head_[cell]; j != kEnd; j = next_[static_cast<std::size_t>(j)]) {
                const auto uj = static_cast<std::size_t>(j);
                if (uj == i || (kind == ListKind::Half && uj < i)) continue;
                if (withinSupport(pairDistance2(box_, p, i, uj), ri, p.radius[uj]))
                    buf.push_back(static_cast<std::uint32_t>(uj));
            }
        });
    });
}

template class LinkedListSearch<1, double>;
template class LinkedListSearch<2, double>;
template class LinkedListSearch<3, double>;
template class LinkedListSearch<1, float>;
template class LinkedListSearch<2, float>;
template class LinkedListSearch<3, float>;

} // namespace sph
