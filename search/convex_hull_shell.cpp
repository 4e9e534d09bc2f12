/// @file
/// @brief convexHullShell: the inverse-square mapping per particle and the convex hull of the mapped candidates: in
/// 2-D Andrew's monotone chain, in 3-D Qhull (reentrant libqhull_r, Debian's libqhull-dev: robust merging of the
/// coplanar points a lattice produces, which a hand-written 3-D hull would have to reproduce).
#include "search/convex_hull_shell.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace sph {

namespace {

// One Qhull instance per thread, reused row after row (qh_new_qhull resets it; only its memory is freed per row).
class HullWorker {
public:
    HullWorker() : messages_(open_memstream(&text_, &size_)) {}
    HullWorker(const HullWorker&) = delete;
    HullWorker& operator=(const HullWorker&) = delete;
    ~HullWorker() {
        if (messages_) std::fclose(messages_);
        std::free(text_);
    }

    // The hull of `count` points of `dim` coordinates (point 0 the origin). Writes the indices (into the points) of
    // its vertices and the largest facet offset, the signed distance of the origin from the facets' planes (< 0:
    // inside). Returns Qhull's message on failure, "" on success.
    std::string hull(int dim, int count, double* coordinates, std::vector<int>& vertices, double& originDistance) {
        qhT context;
        qhT* qh = &context;
        qh_zero(qh, messages_);
        char options[] = "qhull"; // the defaults: merged facets (C-0), coplanar points not vertices
        const int code = qh_new_qhull(qh, dim, count, coordinates, False, options, nullptr, messages_);
        std::string error;
        if (code == 0) {
            vertices.clear();
            vertexT* vertex;
            FORALLvertices vertices.push_back(qh_pointid(qh, vertex->point));
            originDistance = -REALmax;
            facetT* facet;
            FORALLfacets originDistance = std::max(originDistance, static_cast<double>(facet->offset));
        } else {
            std::fflush(messages_);
            error.assign(text_ ? text_ : "", size_);
            while (!error.empty() && (error.back() == '\n' || error.back() == ' '))
                error.pop_back();
            if (error.empty()) error = "qhull exit code " + std::to_string(code);
        }
        qh_freeqhull(qh, !qh_ALL);
        int curlong = 0, totlong = 0;
        qh_memfreeshort(qh, &curlong, &totlong);
        std::rewind(messages_); // the next failure's message from the start
        return error;
    }

private:
    char* text_ = nullptr;
    std::size_t size_ = 0;
    std::FILE* messages_;
};

// The 2-D hull of `count` points (x, y pairs; point 0 the origin) by Andrew's monotone chain, in place of a Qhull
// instance (whose set-up is most of the cost of a hull of a dozen points). A point within round-off of the line of
// its neighbours on the hull (relative 1e-10: a lattice's cell diagonal) is not a vertex, as Qhull merges it. Writes
// the vertices and whether the origin is strictly inside; false if the points are collinear (no area).
bool planarHull(const double* xy, int count, std::vector<int>& order, std::vector<int>& vertices, bool& surrounded) {
    auto x = [&](int k) { return xy[2 * k]; };
    auto y = [&](int k) { return xy[2 * k + 1]; };
    // > 0 when o, a, b turn left by more than round-off of the lengths involved.
    auto left = [&](int o, int a, int b) {
        const double ax = x(a) - x(o), ay = y(a) - y(o), bx = x(b) - x(o), by = y(b) - y(o);
        const double cross = ax * by - ay * bx;
        return cross > 1e-10 * std::sqrt((ax * ax + ay * ay) * (bx * bx + by * by));
    };
    order.resize(static_cast<std::size_t>(count));
    for (int k = 0; k < count; ++k)
        order[static_cast<std::size_t>(k)] = k;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return x(a) < x(b) || (x(a) == x(b) && y(a) < y(b)); });
    vertices.clear();
    for (int pass = 0; pass < 2; ++pass) { // the lower chain left to right, then the upper one back
        const std::size_t start = vertices.size();
        for (int k = 0; k < count; ++k) {
            const int p = order[static_cast<std::size_t>(pass == 0 ? k : count - 1 - k)];
            while (vertices.size() >= start + 2 && !left(vertices[vertices.size() - 2], vertices.back(), p))
                vertices.pop_back();
            vertices.push_back(p);
        }
        vertices.pop_back(); // each chain's last point starts the other
    }
    if (vertices.size() < 3) return false;
    surrounded = true; // strictly inside: left of every edge of the counter-clockwise hull
    for (std::size_t k = 0; k < vertices.size() && surrounded; ++k)
        surrounded = vertices[k] != 0 && vertices[(k + 1) % vertices.size()] != 0 &&
                     left(vertices[k], vertices[(k + 1) % vertices.size()], 0);
    return true;
}

} // namespace

template <int Dim, class Real>
ConvexHullShell convexHullShell(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box,
                                const NeighbourList& candidates) {
    if (candidates.kind != ListKind::Full || candidates.particleCount() != points.n)
        throw InvalidArgument("convexHullShell: the candidates must be a full list of the " + std::to_string(points.n) +
                              " points (got a " + (candidates.kind == ListKind::Full ? "full" : "half") + " list of " +
                              std::to_string(candidates.particleCount()) + ")");
    const auto n = static_cast<std::int64_t>(points.n);
    std::vector<std::vector<std::uint32_t>> rows(points.n);
    ConvexHullShell out;
    out.surrounded.assign(points.n, 0);
    std::string failure;
    std::int64_t failed = n;
#pragma omp parallel
    {
        HullWorker worker;
        std::vector<double> mapped;
        std::vector<int> vertices, order;
#pragma omp for schedule(dynamic, 64)
        for (std::int64_t i = 0; i < n; ++i) {
            const auto row = candidates.neighbours(static_cast<std::size_t>(i));
            // The inverse-square mapping x'_j = (x_j - x_i) / |x_j - x_i|^2; point 0 is the origin (x_i itself).
            mapped.assign(static_cast<std::size_t>(Dim) * (row.size() + 1), 0.0);
            bool coincide = false;
            for (std::size_t k = 0; k < row.size(); ++k) {
                double dx[Dim];
                double r2 = 0;
                for (int d = 0; d < Dim; ++d) {
                    dx[d] = static_cast<double>(box.minimumImage(points.x[d][row[k]] - points.x[d][i], d));
                    r2 += dx[d] * dx[d];
                }
                coincide = coincide || r2 == 0;
                for (int d = 0; d < Dim; ++d)
                    mapped[static_cast<std::size_t>(Dim) * (k + 1) + static_cast<std::size_t>(d)] = dx[d] / r2;
            }
            std::vector<std::uint32_t>& shell = rows[static_cast<std::size_t>(i)];
            std::string error;
            if (coincide) {
                error = "a candidate lies on it (two particles at one position: the mapping is undefined)";
            } else if (Dim == 1) { // the nearest candidate on each side: the largest mapped coordinate of each sign
                std::size_t left = row.size(), right = row.size();
                for (std::size_t k = 0; k < row.size(); ++k) {
                    const double x = mapped[k + 1];
                    if (x < 0 && (left == row.size() || x < mapped[left + 1])) left = k;
                    if (x > 0 && (right == row.size() || x > mapped[right + 1])) right = k;
                }
                if (left < row.size()) shell.push_back(row[left]);
                if (right < row.size()) shell.push_back(row[right]);
                out.surrounded[static_cast<std::size_t>(i)] = left < row.size() && right < row.size();
            } else if (row.size() < static_cast<std::size_t>(Dim)) { // too few to span a hull: every one is a vertex
                shell.assign(row.begin(), row.end());
            } else if (Dim == 2) {
                bool inside = false;
                if (planarHull(mapped.data(), static_cast<int>(row.size() + 1), order, vertices, inside)) {
                    for (int v : vertices)
                        if (v > 0) shell.push_back(row[static_cast<std::size_t>(v - 1)]);
                    out.surrounded[static_cast<std::size_t>(i)] = inside;
                } else {
                    error = "it and its candidates lie on one line: a shell needs them to span the plane";
                }
            } else {
                double originDistance = 0;
                error = worker.hull(Dim, static_cast<int>(row.size() + 1), mapped.data(), vertices, originDistance);
                if (error.empty()) {
                    for (int v : vertices)
                        if (v > 0) shell.push_back(row[static_cast<std::size_t>(v - 1)]);
                    // Strictly inside: the origin clear of every facet's plane by more than round-off of the
                    // mapped coordinates (a free-surface particle has it on a facet or as a vertex: distance 0).
                    double scale = 0;
                    for (double c : mapped)
                        scale = std::max(scale, std::abs(c));
                    out.surrounded[static_cast<std::size_t>(i)] = originDistance < -1e-9 * scale;
                }
            }
            std::sort(shell.begin(), shell.end());
            if (!error.empty()) {
#pragma omp critical(sph_convex_hull_failure)
                if (i < failed) failed = i, failure = error; // the lowest index: the same message at any thread count
            }
        }
    }
    if (failed < n)
        throw InvalidState("convex hull shell of particle " + std::to_string(failed) + " (" +
                           std::to_string(candidates.count(static_cast<std::size_t>(failed))) +
                           " candidates): " + failure +
                           (failure.find("QH6154") != std::string::npos
                                ? " (its candidates lie on a line or a plane: a shell needs them to span the space)"
                                : ""));
    NeighbourList& list = out.shell;
    list.kind = ListKind::Full;
    list.offsets.assign(points.n + 1, 0);
    for (std::size_t i = 0; i < points.n; ++i)
        list.offsets[i + 1] = list.offsets[i] + rows[i].size();
    list.indices.resize(list.offsets.back());
    for (std::size_t i = 0; i < points.n; ++i)
        std::copy(rows[i].begin(), rows[i].end(), list.indices.begin() + static_cast<std::ptrdiff_t>(list.offsets[i]));
    return out;
}

template ConvexHullShell convexHullShell<1, double>(const PointSet<1, double>&, const Box<1, double>&,
                                                    const NeighbourList&);
template ConvexHullShell convexHullShell<2, double>(const PointSet<2, double>&, const Box<2, double>&,
                                                    const NeighbourList&);
template ConvexHullShell convexHullShell<3, double>(const PointSet<3, double>&, const Box<3, double>&,
                                                    const NeighbourList&);

} // namespace sph
