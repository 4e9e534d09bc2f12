#include "physics/common/shell_neighbours.hpp"

#include "search/convex_hull_shell.hpp"

namespace sph {

std::vector<FieldUse> ShellNeighbours::fields() const {
    return {{field::shell_count, FieldKind::Scalar, true}, {field::surrounded, FieldKind::Scalar, true}};
}

template <int Dim, class Real>
void ShellNeighbours::run(const PassContext<Dim, Real>& ctx) const {
    auto& p = ctx.particles;
    PointSet<Dim, Real> points{p.size(), std::as_const(p).positions(), nullptr}; // the radii are the list's
    const ConvexHullShell hull = convexHullShell(points, ctx.box, ctx.neighbours);
    Real* count = p.data(field::shell_count);
    Real* inside = p.data(field::surrounded);
    for (std::size_t i = 0; i < p.size(); ++i) {
        count[i] = static_cast<Real>(hull.shell.count(i));
        inside[i] = hull.surrounded[i];
    }
}

template void ShellNeighbours::run<1, double>(const PassContext<1, double>&) const;
template void ShellNeighbours::run<2, double>(const PassContext<2, double>&) const;
template void ShellNeighbours::run<3, double>(const PassContext<3, double>&) const;

} // namespace sph
