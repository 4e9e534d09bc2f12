#include "physics/walls/mirror_walls.hpp"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"
#include "core/text.hpp"

namespace sph {

namespace {

std::string describe(const MirrorPlane& w) {
    return "the mirror wall at position[" + std::to_string(w.axis) + "] = " + formatNumber(w.position) + " (" +
           (w.lowSide ? "a lower" : "an upper") + " face)";
}

} // namespace

template <int Dim, class Real>
void MirrorGhosts<Dim, Real>::validate(const MirrorWalls& walls, const Box<Dim, Real>& box,
                                       const Particles<Dim, Real>& p, std::size_t fluid, double reach) {
    for (std::size_t k = 0; k < walls.planes.size(); ++k) {
        const MirrorPlane& w = walls.planes[k];
        if (w.axis < 0 || w.axis >= Dim)
            throw InvalidArgument("mirror walls: wall " + std::to_string(k) + " has axis " + std::to_string(w.axis) +
                                  ", outside 0.." + std::to_string(Dim - 1) + " of this " + std::to_string(Dim) +
                                  "-D simulation");
        if (!std::isfinite(w.position))
            throw InvalidArgument("mirror walls: wall " + std::to_string(k) + " has a non-finite position");
        if (box.periodic[w.axis])
            throw InvalidArgument(describe(w) +
                                  " lies across a periodic axis of the domain: a wall closes the axis, "
                                  "so leave out its faces (container walls) or make the axis non-periodic");
        for (std::size_t q = 0; q < k; ++q)
            if (walls.planes[q].axis == w.axis && walls.planes[q].lowSide == w.lowSide)
                throw InvalidArgument(describe(w) + " faces the same way as " + describe(walls.planes[q]) +
                                      ": give at most one lower and one upper mirror wall per axis");
        // The ghosts lie up to `reach` behind the wall: a bounded (non-periodic) axis of the box must hold them.
        const double behind = w.lowSide ? w.position - reach : w.position + reach;
        if (box.bounded(w.axis) && (behind < double(box.lo[w.axis]) || behind > double(box.hi[w.axis])))
            throw InvalidArgument(describe(w) + ": its ghost particles reach " + formatNumber(behind) +
                                  " (the kernel support " + formatNumber(reach) +
                                  " behind the wall), outside the domain [" + formatNumber(double(box.lo[w.axis])) +
                                  ", " + formatNumber(double(box.hi[w.axis])) +
                                  "] on that axis; widen [domain] by the kernel support beyond the wall");
        const Real* x = p.data(field::position, w.axis);
        const auto ids = p.ids();
        for (std::size_t i = 0; i < fluid; ++i)
            if (w.lowSide ? double(x[i]) < w.position : double(x[i]) > w.position)
                throw InvalidArgument("mirror walls: fluid particle id " + std::to_string(ids[i]) + " at position[" +
                                      std::to_string(w.axis) + "] = " + formatNumber(double(x[i])) + " lies behind " +
                                      describe(w) + "; the fluid must start inside the container's inner faces");
    }
}

template <int Dim, class Real>
void MirrorGhosts<Dim, Real>::select(const MirrorWalls& walls, const Particles<Dim, Real>& p, std::size_t fluid,
                                     Real reach) {
    parent_.clear();
    plane_.clear();
    const auto x = p.positions();
    for (std::size_t i = 0; i < fluid; ++i) {
        // Per axis the nearer wall within reach (a particle past a wall, which the wall guard puts back, counts as on
        // it).
        std::array<std::int8_t, Dim> near;
        near.fill(-1);
        Real nearest[Dim];
        int axes = 0;
        for (std::size_t k = 0; k < walls.planes.size(); ++k) {
            const MirrorPlane& w = walls.planes[k];
            const Real s = w.lowSide ? x[w.axis][i] - Real(w.position) : Real(w.position) - x[w.axis][i];
            const Real dist = s > 0 ? s : Real(0);
            if (!(dist < reach)) continue;
            if (near[w.axis] < 0)
                ++axes;
            else if (!(dist < nearest[w.axis]))
                continue;
            near[w.axis] = static_cast<std::int8_t>(k);
            nearest[w.axis] = dist;
        }
        if (axes == 0) continue;
        // Every non-empty subset of the near walls: the single images and, in a corner, the double (triple) ones.
        for (int mask = 1; mask < (1 << Dim); ++mask) {
            std::array<std::int8_t, Dim> image;
            bool valid = true;
            for (int d = 0; d < Dim; ++d) {
                const bool use = (mask >> d) & 1;
                if (use && near[d] < 0) valid = false;
                image[d] = use ? near[d] : std::int8_t(-1);
            }
            if (!valid) continue;
            parent_.push_back(static_cast<std::uint32_t>(i));
            plane_.push_back(image);
        }
    }
}

template <int Dim, class Real>
void MirrorGhosts<Dim, Real>::append(const MirrorWalls& walls, Particles<Dim, Real>& p, std::size_t first) const {
    const std::size_t n = parent_.size();
    p.resize(first + n);
    const std::int64_t count = static_cast<std::int64_t>(n);
    const std::uint32_t* parent = parent_.data();
    const auto* image = plane_.data();
    for (const std::string& name : p.fieldNames()) {
        const FieldKind kind = p.kind(name);
        const int components = componentCount(kind, Dim);
        for (int c = 0; c < components; ++c) {
            Real* a = p.data(name, c);
            parallelFor(
                0, count,
                [&](std::int64_t gg) {
                    const auto g = static_cast<std::size_t>(gg);
                    const Real v = a[parent[g]];
                    Real out = v;
                    if (name == field::position) {
                        if (image[g][c] >= 0)
                            out = Real(2 * walls.planes[static_cast<std::size_t>(image[g][c])].position) - v;
                    } else if (name == field::velocity) {
                        // Each wall in turn: no-slip reverses the whole velocity, free-slip its normal component.
                        for (int d = 0; d < Dim; ++d)
                            if (image[g][d] >= 0 &&
                                (walls.planes[static_cast<std::size_t>(image[g][d])].slip == WallSlip::NoSlip ||
                                 d == c))
                                out = -out;
                    } else if (kind == FieldKind::Vector) {
                        if (image[g][c] >= 0) out = -out; // reflected
                    } else if (kind == FieldKind::Tensor) {
                        const int row = c / Dim, col = c % Dim; // R T R: the sign of each mirrored index
                        if ((image[g][row] >= 0) != (image[g][col] >= 0)) out = -out;
                    }
                    a[first + g] = out;
                },
                count > 4096);
        }
    }
}

template class MirrorGhosts<1, double>;
template class MirrorGhosts<2, double>;
template class MirrorGhosts<3, double>;
template class MirrorGhosts<1, float>;
template class MirrorGhosts<2, float>;
template class MirrorGhosts<3, float>;

} // namespace sph
