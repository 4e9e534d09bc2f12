#pragma once
/// @file
/// @brief The lecture's fourth NNPS method, the "fast-running convex hull algorithm" (Liu & Liu 2003, sec. 4.4):
/// the minimal set of neighbours that surrounds a particle, found by the inverse-square mapping and a convex hull.
///
/// For particle i every candidate j (a neighbour within the support radius, from any search variant) is mapped to
///     x'_j = (x_j - x_i) / |x_j - x_i|^2,
/// and the shell of i is the set of j whose x'_j is a vertex of the convex hull of {0} and all the x'_j. This is a
/// different notion of neighbour from the support radius: it is i's Delaunay neighbours among its candidates. The
/// mapping is an inversion about x_i: a sphere through x_i becomes a plane, its inside the half-space away from 0,
/// so x'_j is a hull vertex exactly when some sphere through x_i and x_j holds no other candidate. The shell is small
/// and does not depend on h (4 on a square lattice, 6 on a cubic or hexagonal one, about 6 in a 2-D and 15 in a 3-D
/// random cloud) and it surrounds i even where the particles are irregular; a candidate exactly on the hull but not a
/// vertex (the diagonal of a square lattice cell, which lies on a circle through i with two edge neighbours) is not in
/// the shell. `surrounded` tells whether the shell encloses i (0 lies strictly inside the hull of the x'_j): false at
/// a free surface or a corner, where 0 is itself a vertex of the hull.
#include <cstdint>
#include <vector>

#include "core/box.hpp"
#include "search/neighbour_list.hpp"
#include "search/point_set.hpp"

namespace sph {

/// @brief Each particle's shell (search/convex_hull_shell.hpp) as a CSR list, each row in increasing index order,
/// and whether the shell surrounds the particle.
struct ConvexHullShell {
    NeighbourList shell;                  ///< row i: the shell of i (ListKind::Full)
    std::vector<std::uint8_t> surrounded; ///< 1 where the shell encloses i, 0 at a free surface or corner
};

/// @brief The shell of every point among its `candidates` (a full list of the same points, e.g. NeighbourSearch's),
/// distances taken as minimum images in `box`. In 1-D the hull is the nearest candidate on each side. The rows are
/// computed in parallel (OpenMP), each independently, so the result does not depend on the thread count.
/// @throws InvalidArgument if `candidates` is not a full list of these points; InvalidState naming the particle if
/// two candidates coincide with it, or if the hull library fails (its message attached).
template <int Dim, class Real>
ConvexHullShell convexHullShell(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box,
                                const NeighbourList& candidates);

} // namespace sph
