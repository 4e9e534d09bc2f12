#include "search/multilevel_cells.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/parallel.hpp"

namespace sph {
namespace {

/// The smallest integer e with s0 * 2^e >= r, exactly (compares the binary mantissas, no logarithm).
template <class Real>
int levelExponent(Real r, Real s0) {
    int er = 0, es = 0;
    const Real mr = std::frexp(r, &er);
    const Real ms = std::frexp(s0, &es);
    return er - es + (ms >= mr ? 0 : 1);
}

/// s_0 minimising sum_i (s_L(i) / R_i)^Dim, the candidate volume per particle in units of its own support, over a
/// strided sample of the radii (deterministic, independent of the thread count). Between two sample radii the sum
/// grows with s_0, and at each it drops (that particle moves down a level), so the minimum sits at a sample radius:
/// 33 quantiles of the sample are tried (the caller then lifts s_0 to the top of its cluster).
template <int Dim, class Real>
Real chooseBase(std::vector<Real> sample) {
    const std::size_t m = sample.size();
    std::sort(sample.begin(), sample.end());
    Real best = sample.back();
    double bestCost = std::numeric_limits<double>::infinity();
    constexpr std::size_t kQuantiles = 32;
    for (std::size_t q = 0; q <= kQuantiles; ++q) {
        const Real s0 = sample[(m - 1) * q / kQuantiles];
        if (q > 0 && s0 == sample[(m - 1) * (q - 1) / kQuantiles]) continue;
        double cost = 0;
        for (std::size_t k = 0; k < m; ++k) {
            const Real r = sample[k];
            const double ratio = double(std::ldexp(s0, levelExponent(r, s0))) / double(r);
            double v = 1;
            for (int d = 0; d < Dim; ++d)
                v *= ratio;
            cost += v;
        }
        if (cost < bestCost) {
            bestCost = cost;
            best = s0;
        }
    }
    return best;
}

/// Cells of `grid` along axis d that a query must reach to see every point within `rad`: |x_i - x_j| < rad puts
/// the two cell coordinates at most ceil(rad / width) apart; a cell at least as wide as rad gives reach 1, as the
/// sorted-cell search assumes (so a radius equal to the width, to round-off, does not double the reach).
template <int Dim, class Real>
std::int64_t reachOf(const CellGrid<Dim, Real>& grid, Real rad, int d) {
    constexpr double shave = 1 - 4 * double(std::numeric_limits<Real>::epsilon());
    const double k = std::ceil(double(rad) * double(grid.inverseCellSize[d]) * shave);
    return std::max<std::int64_t>(1, static_cast<std::int64_t>(k));
}

/// The distinct cell coordinates lo..hi of an axis with n cells: wrapped when periodic (every cell once when the
/// span covers the axis), clipped otherwise.
void axisCoordinates(std::int64_t lo, std::int64_t hi, std::int64_t n, bool periodic, std::vector<std::int64_t>& out) {
    out.clear();
    if (periodic && hi - lo + 1 >= n) {
        for (std::int64_t q = 0; q < n; ++q)
            out.push_back(q);
        return;
    }
    for (std::int64_t q = lo; q <= hi; ++q) {
        if (periodic)
            out.push_back(((q % n) + n) % n);
        else if (q >= 0 && q < n)
            out.push_back(q);
    }
}

} // namespace

template <int Dim, class Real>
void MultilevelCellSearch<Dim, Real>::build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box) {
    validatePoints(points, box);
    if (points.n >= (std::size_t{1} << 32) - 1)
        throw InvalidArgument("MultilevelCellSearch: at most 2^32 - 2 particles are supported");
    box_ = box;
    n_ = points.n;
    levels_.clear();
    order_.resize(n_);
    cellKey_.resize(n_);
    identity_ = true;
    for (int d = 0; d < Dim; ++d)
        xs_[d].resize(n_);
    rs_.resize(n_);
    if (n_ == 0) {
        cellStart_.assign(1, 0);
        lowestCells_ = 0;
        base_ = 0;
        return;
    }

    // Levels: exponents e relative to s_0, at most 31 of them (tinier radii join the lowest, a cell wider than
    // needed: still correct).
    // A domain of a distributed run (points.frame with reduce) takes every statistic below over the whole store, so
    // that its levels and grids are the whole store's.
    const SearchFrame<Dim, Real>* whole = points.frame && points.frame->reduce ? points.frame : nullptr;
    auto reduced = [&](Real v, typename SearchFrame<Dim, Real>::Reduce op) {
        if (!whole) return v;
        double x = double(v);
        whole->reduce(std::span<double>(&x, 1), op);
        return Real(x);
    };
    using Op = typename SearchFrame<Dim, Real>::Reduce;
    Real rmin = points.radius[0], rmax = points.radius[0];
    for (std::size_t i = 0; i < n_; ++i) {
        rmin = std::min(rmin, points.radius[i]);
        rmax = std::max(rmax, points.radius[i]);
    }
    rmin = reduced(rmin, Op::Min), rmax = reduced(rmax, Op::Max);
    uniform_ = rmin == rmax;
    base_ = rmax;
    if (!uniform_) {
        // A strided sample of the radii, deterministic and independent of the thread count: of the whole store's,
        // by the points' indices in it, for a domain.
        const std::size_t total = whole ? whole->n : n_, m = std::min<std::size_t>(total, 256);
        std::vector<Real> sample(m);
        if (!whole) {
            for (std::size_t k = 0; k < m; ++k)
                sample[k] = points.radius[k * n_ / m];
        } else {
            std::vector<double> s(m, -std::numeric_limits<double>::infinity());
            for (std::size_t i = 0; i < n_; ++i) {
                if (whole->copies && whole->copies[i]) continue;
                const auto w = static_cast<std::size_t>(whole->wholeIndex[i]);
                for (std::size_t k = w * m / total; k <= std::min(m - 1, w * m / total + 1); ++k)
                    if (k * total / m == w) s[k] = double(points.radius[i]);
            }
            whole->reduce(s, Op::Max);
            for (std::size_t k = 0; k < m; ++k)
                sample[k] = Real(s[k]);
        }
        // The sample rarely holds the largest radius of a cluster of nearly equal ones: lift s_0 to the largest
        // radius within 3 % above it, so the cluster's top is not split off into the level above (8x the candidate
        // volume in 3-D, against at most 3 % more cell width for the rest).
        const Real s0 = chooseBase<Dim, Real>(std::move(sample));
        base_ = s0;
        for (std::size_t i = 0; i < n_; ++i)
            if (points.radius[i] > base_ && points.radius[i] <= s0 * Real(1.03)) base_ = points.radius[i];
        base_ = reduced(base_, Op::Max);
    }
    const int eTop = levelExponent(rmax, base_);
    const int eLow = std::max(levelExponent(rmin, base_), eTop - 30);
    const int slots = eTop - eLow + 1;
    exponent_.resize(n_);
    parallelFor(0, static_cast<std::int64_t>(n_), [&](std::int64_t i) {
        exponent_[i] = static_cast<std::int8_t>(std::max(levelExponent(points.radius[i], base_), eLow) - eLow);
    });
    std::vector<std::size_t> count(static_cast<std::size_t>(slots), 0);
    std::vector<Real> slotMax(static_cast<std::size_t>(slots), Real(0));
    for (std::size_t i = 0; i < n_; ++i) {
        const auto e = static_cast<std::size_t>(exponent_[i]);
        count[e] += !(whole && whole->copies && whole->copies[i]);
        slotMax[e] = std::max(slotMax[e], points.radius[i]);
    }
    if (whole) {
        std::vector<double> c(count.begin(), count.end()), r(slotMax.begin(), slotMax.end());
        whole->reduce(c, Op::Sum);
        whole->reduce(r, Op::Max);
        for (std::size_t e = 0; e < count.size(); ++e)
            count[e] = static_cast<std::size_t>(c[e]), slotMax[e] = Real(r[e]);
    }

    // One grid per non-empty level over the same box (the points' extent on open axes, found once: a zero extent
    // is fine there, the grid then has one cell along the axis).
    Box<Dim, Real> gridBox = box;
    for (int d = 0; d < Dim; ++d) {
        if (box.bounded(d)) continue;
        if (points.frame) {
            gridBox.lo[d] = points.frame->lo[d], gridBox.hi[d] = points.frame->hi[d];
            continue;
        }
        gridBox.lo[d] = gridBox.hi[d] = points.x[d][0];
        for (std::size_t i = 0; i < n_; ++i) {
            gridBox.lo[d] = std::min(gridBox.lo[d], points.x[d][i]);
            gridBox.hi[d] = std::max(gridBox.hi[d], points.x[d][i]);
        }
    }
    std::vector<int> levelOfSlot(static_cast<std::size_t>(slots), -1);
    std::size_t cells = 0;
    for (int e = 0; e < slots; ++e) {
        const auto se = static_cast<std::size_t>(e);
        if (!count[se]) continue;
        Level level;
        level.grid = CellGrid<Dim, Real>::make(points, gridBox, std::ldexp(base_, e + eLow), 2 * count[se] + 64);
        level.grid.splitAxis(0, 2); // as SortedCellSearch: rows along axis 0 span 2.5 cells of R, not 3
        level.cellBase = cells;
        level.rmax = slotMax[se];
        for (int d = 0; d < Dim; ++d)
            level.reach[static_cast<std::size_t>(d)] = reachOf(level.grid, level.rmax, d);
        cells += level.grid.cellCount();
        levelOfSlot[se] = static_cast<int>(levels_.size());
        levels_.push_back(level);
    }
    lowestCells_ = levels_.front().grid.cellCount();
    if (cells >= (std::size_t{1} << 32))
        throw InvalidArgument("MultilevelCellSearch: " + std::to_string(cells) + " cells exceed 2^32");

    // Counting sort by global cell: level after level, row-major within a level, stable inside a cell.
    parallelFor(0, static_cast<std::int64_t>(n_), [&](std::int64_t i) {
        const Level& level = levels_[static_cast<std::size_t>(levelOfSlot[static_cast<std::size_t>(exponent_[i])])];
        const auto si = static_cast<std::size_t>(i);
        cellKey_[si] = static_cast<std::uint32_t>(level.cellBase + level.grid.linear(level.grid.cellOf(points, si)));
    });
    cellStart_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n_; ++i)
        ++cellStart_[cellKey_[i] + 1];
    for (std::size_t c = 0; c < cells; ++c)
        cellStart_[c + 1] += cellStart_[c];
    {
        std::vector<std::size_t> cursor(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t i = 0; i < n_; ++i)
            order_[cursor[cellKey_[i]]++] = static_cast<std::uint32_t>(i);
    }
    for (std::size_t k = 0; k < n_ && identity_; ++k)
        identity_ = order_[k] == k;

    sortedCell_.resize(n_);
    parallelFor(0, static_cast<std::int64_t>(n_), [&](std::int64_t k) {
        const std::uint32_t i = order_[static_cast<std::size_t>(k)];
        sortedCell_[k] = cellKey_[i];
        rs_[k] = points.radius[i];
        for (int d = 0; d < Dim; ++d)
            xs_[d][k] = points.x[d][i];
    });
}

// Candidates of the query: on each level b, the cells within max(R_q, Rmax_b) of the cells the query occupies in b's
// grid. On the lowest level the query is the whole cell (its particles' coordinate bounds and largest radius), so
// the ranges hold for all of them and are computed once per cell; above it the query is the one particle `s`
// (cells of the finer levels are small against its support, and a coarse cell's bounds would widen its reach on
// them by a whole coarse cell). Radii grow with the level, so on the query's own level and above the reach is
// the target level's own (Level::reach); only finer levels need the query's radius.
template <int Dim, class Real>
void MultilevelCellSearch<Dim, Real>::rangesOf(std::size_t cell, std::size_t s, Cache& cache) const {
    std::size_t own = 0;
    while (own + 1 < levels_.size() && levels_[own + 1].cellBase <= cell)
        ++own;
    const bool wholeCell = own == 0;
    const std::size_t b0 = wholeCell ? cellStart_[cell] : s, b1 = wholeCell ? cellStart_[cell + 1] : s + 1;
    std::array<Real, Dim> xmin{}, xmax{};
    Real rq = 0;
    if (levels_.size() > 1) { // the bounds are needed only on other levels' grids
        for (std::size_t k = b0; k < b1; ++k)
            rq = std::max(rq, rs_[k]);
        for (int d = 0; d < Dim; ++d) {
            const Real* x = xs_[d].data();
            xmin[d] = xmax[d] = x[b0];
            for (std::size_t k = b0; k < b1; ++k) {
                xmin[d] = std::min(xmin[d], x[k]);
                xmax[d] = std::max(xmax[d], x[k]);
            }
        }
    }
    // The query cell's own coordinates (row-major, axis 0 fastest).
    std::array<std::int64_t, Dim> home{};
    {
        std::size_t rest = cell - levels_[own].cellBase;
        for (int d = 0; d < Dim; ++d) {
            const auto n = static_cast<std::size_t>(levels_[own].grid.count[d]);
            home[d] = static_cast<std::int64_t>(rest % n);
            rest /= n;
        }
    }
    cache.ranges.clear();
    cache.total = 0;
    for (std::size_t b = 0; b < levels_.size(); ++b) {
        const Level& level = levels_[b];
        const CellGrid<Dim, Real>& g = level.grid;
        for (int d = 0; d < Dim; ++d) {
            const auto sd = static_cast<std::size_t>(d);
            const std::int64_t k = b >= own ? level.reach[sd] : reachOf(g, rq, d);
            const std::int64_t lo = b == own ? home[d] : g.coordinate(xmin[d], d);
            const std::int64_t hi = b == own ? home[d] : g.coordinate(xmax[d], d);
            axisCoordinates(lo - k, hi + k, g.count[d], g.periodic[d], cache.axis[sd]);
        }
        const auto& a0 = cache.axis[0];
        const int n0 = static_cast<int>(a0.size());
        std::array<std::size_t, Dim> idx{}; // every axis lists at least the query's own cell
        for (;;) {
            std::array<std::int64_t, Dim> c{};
            for (int d = 1; d < Dim; ++d)
                c[d] = cache.axis[static_cast<std::size_t>(d)][idx[static_cast<std::size_t>(d)]];
            // Runs of consecutive axis-0 cells are adjacent in memory: one range each.
            for (int r = 0; r < n0;) {
                int e = r;
                while (e + 1 < n0 && a0[static_cast<std::size_t>(e + 1)] == a0[static_cast<std::size_t>(e)] + 1)
                    ++e;
                c[0] = a0[static_cast<std::size_t>(r)];
                const std::size_t first = level.cellBase + g.linear(c);
                const std::size_t last =
                    first + static_cast<std::size_t>(a0[static_cast<std::size_t>(e)] - a0[static_cast<std::size_t>(r)]);
                const std::size_t begin = cellStart_[first], end = cellStart_[last + 1];
                if (end > begin) {
                    cache.ranges.push_back({begin, end});
                    cache.total += end - begin;
                }
                r = e + 1;
            }
            int d = 1;
            while (d < Dim && ++idx[static_cast<std::size_t>(d)] == cache.axis[static_cast<std::size_t>(d)].size())
                idx[static_cast<std::size_t>(d++)] = 0;
            if (d >= Dim) break;
        }
    }
}

template <int Dim, class Real>
void MultilevelCellSearch<Dim, Real>::neighbours(NeighbourList& out, ListKind kind) {
    dispatchScan(uniform_, [&](auto uniform, auto isa) {
        this->template fill<decltype(uniform)::value, decltype(isa)::value>(out, kind);
    });
}

template <int Dim, class Real>
template <bool Uniform, ScanIsa Isa>
void MultilevelCellSearch<Dim, Real>::fill(NeighbourList& out, ListKind kind) {
    ScanQuery<Dim, Real> base{};
    for (int d = 0; d < Dim; ++d) {
        base.xs[d] = xs_[d].data();
        base.periodic[d] = box_.periodic[d];
        base.length[d] = box_.periodic[d] ? box_.length(d) : Real(0);
    }
    base.rs = rs_.data();
    base.order = identity_ ? nullptr : order_.data();
    base.half = kind == ListKind::Half;
    // Rows depend only on the query cell (through the cached ranges), never on which thread scans them.
    assembler_.assembleWithState(
        n_, out, kind, [] { return Cache{}; },
        [&](std::size_t s, RowBuffer& buf, Cache& cache) {
            const std::size_t cell = sortedCell_[s];
            const std::size_t key = cell < lowestCells_ ? cell : lowestCells_ + s; // see rangesOf
            if (key != cache.key) {
                rangesOf(cell, s, cache);
                cache.key = key;
            }
            ScanQuery<Dim, Real> q = base;
            for (int d = 0; d < Dim; ++d)
                q.xi[d] = xs_[d][s];
            q.ri = rs_[s];
            q.self = identity_ ? static_cast<std::uint32_t>(s) : order_[s];
            const int count = static_cast<int>(cache.ranges.size());
            std::uint32_t* w = buf.reserveMore(cache.total + 16);
            if constexpr (Isa == ScanIsa::Avx512)
                w = scanCandidatesAvx512<Dim, Real, Uniform>(q, cache.ranges.data(), count, w);
            else if constexpr (Isa == ScanIsa::Avx2)
                w = scanCandidatesAvx2<Dim, Real, Uniform>(q, cache.ranges.data(), count, w);
            else
                w = scanCandidatesScalar<Dim, Real, Uniform>(q, cache.ranges.data(), count, w);
            buf.commit(w);
        },
        identity_ ? nullptr : order_.data());
}

template <int Dim, class Real>
std::size_t MultilevelCellSearch<Dim, Real>::candidateCount() const {
    Cache cache;
    std::size_t total = 0;
    for (std::size_t cell = 0; cell < lowestCells_; ++cell) {
        const std::size_t members = cellStart_[cell + 1] - cellStart_[cell];
        if (!members) continue;
        rangesOf(cell, cellStart_[cell], cache);
        total += members * cache.total;
    }
    for (std::size_t s = lowestCells_ < cellStart_.size() ? cellStart_[lowestCells_] : n_; s < n_; ++s) {
        rangesOf(sortedCell_[s], s, cache);
        total += cache.total;
    }
    return total;
}

template <int Dim, class Real>
std::size_t MultilevelCellSearch<Dim, Real>::memoryBytes() const {
    std::size_t bytes = cellStart_.capacity() * sizeof(std::size_t) + order_.capacity() * sizeof(std::uint32_t) +
                        cellKey_.capacity() * sizeof(std::uint32_t) + sortedCell_.capacity() * sizeof(std::uint32_t) +
                        exponent_.capacity() + rs_.capacity() * sizeof(Real) + levels_.capacity() * sizeof(Level) +
                        assembler_.memoryBytes();
    for (const auto& x : xs_)
        bytes += x.capacity() * sizeof(Real);
    return bytes;
}

template class MultilevelCellSearch<1, double>;
template class MultilevelCellSearch<2, double>;
template class MultilevelCellSearch<3, double>;
template class MultilevelCellSearch<1, float>;
template class MultilevelCellSearch<2, float>;
template class MultilevelCellSearch<3, float>;

} // namespace sph
