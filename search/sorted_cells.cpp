#include "search/sorted_cells.hpp"

#include <algorithm>
#include <cstdint>
#include <numeric>

#include "core/parallel.hpp"

namespace sph {
namespace {

/// Interleaves the bits of the cell coordinates (Z-order curve, Morton 1966).
template <int Dim>
std::uint64_t mortonKey(const std::array<std::int64_t, Dim>& c) {
    std::uint64_t key = 0;
    constexpr int bits = 63 / Dim;
    for (int b = 0; b < bits; ++b)
        for (int d = 0; d < Dim; ++d)
            key |= ((static_cast<std::uint64_t>(c[d]) >> b) & 1u) << (b * Dim + d);
    return key;
}

} // namespace

template <int Dim, class Real>
void SortedCellSearch<Dim, Real>::build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box) {
    validatePoints(points, box);
    if (points.n >= (std::size_t{1} << 32) - 1)
        throw InvalidArgument("SortedCellSearch: at most 2^32 - 2 particles are supported");
    box_ = box;
    n_ = points.n;
    Real rmax = 0;
    uniform_ = true;
    for (std::size_t i = 0; i < n_; ++i) {
        rmax = std::max(rmax, points.radius[i]);
        uniform_ = uniform_ && points.radius[i] == points.radius[0];
    }
    uniformRadius_ = rmax;
    grid_ =
        CellGrid<Dim, Real>::make(points, box, cellWidth(points, rmax), 2 * (points.frame ? points.frame->n : n_) + 64);
    // Row-major rows along axis 0 are scanned as one range, so halving the cells there only trims the candidates
    // (2.5 R instead of 3 R per row); with Morton order every cell is its own range and splitting would not pay.
    if (cellOrder_ == CellOrder::RowMajor) grid_.splitAxis(0, 2);
    const std::size_t cells = grid_.cellCount();

    // Memory order of the cells: row-major is the identity; Morton sorts the cells by their Z-order key.
    rank_.resize(cells);
    std::iota(rank_.begin(), rank_.end(), 0u);
    if (cellOrder_ == CellOrder::Morton) {
        std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(cells);
        std::array<std::int64_t, Dim> c{};
        for (std::size_t k = 0; k < cells; ++k) {
            std::size_t rest = k;
            for (int d = 0; d < Dim; ++d) {
                c[d] = static_cast<std::int64_t>(rest % static_cast<std::size_t>(grid_.count[d]));
                rest /= static_cast<std::size_t>(grid_.count[d]);
            }
            keyed[k] = {mortonKey<Dim>(c), static_cast<std::uint32_t>(k)};
        }
        std::sort(keyed.begin(), keyed.end());
        for (std::size_t r = 0; r < cells; ++r)
            rank_[keyed[r].second] = static_cast<std::uint32_t>(r);
    }

    // Counting sort by cell (stable, so particles keep their input order inside a cell).
    cellKey_.resize(n_);
    cellStart_.assign(cells + 1, 0);
    for (std::size_t i = 0; i < n_; ++i) {
        const auto key = rank_[grid_.linear(grid_.cellOf(points, i))];
        cellKey_[i] = key;
        ++cellStart_[key + 1];
    }
    for (std::size_t c = 0; c < cells; ++c)
        cellStart_[c + 1] += cellStart_[c];
    order_.resize(n_);
    {
        std::vector<std::size_t> cursor(cellStart_.begin(), cellStart_.end() - 1);
        for (std::size_t i = 0; i < n_; ++i)
            order_[cursor[cellKey_[i]]++] = static_cast<std::uint32_t>(i);
    }
    identity_ = true;
    for (std::size_t k = 0; k < n_ && identity_; ++k)
        identity_ = order_[k] == k;

    for (int d = 0; d < Dim; ++d) {
        xs_[d].resize(n_);
        const Real* x = points.x[d];
        Real* xs = xs_[d].data();
        parallelFor(0, static_cast<std::int64_t>(n_), [&](std::int64_t k) { xs[k] = x[order_[k]]; });
    }
    rs_.resize(n_);
    parallelFor(0, static_cast<std::int64_t>(n_), [&](std::int64_t k) { rs_[k] = points.radius[order_[k]]; });
}

template <int Dim, class Real>
void SortedCellSearch<Dim, Real>::neighbours(NeighbourList& out, ListKind kind) {
    dispatchScan(uniform_, [&](auto uniform, auto isa) {
        this->template fill<decltype(uniform)::value, decltype(isa)::value>(out, kind);
    });
}

template <int Dim, class Real>
void SortedCellSearch<Dim, Real>::rangesOf(const std::array<std::int64_t, Dim>& ci, CellCache& cache) const {
    const std::size_t* cellStart = cellStart_.data();
    const CellGrid<Dim, Real>& grid = grid_;
    cache.count = 0;
    cache.total = 0;
    auto add = [&](std::size_t b, std::size_t e) {
        if (e > b) {
            cache.ranges[cache.count++] = {b, e};
            cache.total += e - b;
        }
    };
    if (cellOrder_ == CellOrder::RowMajor) {
        // Cells adjacent along axis 0 are adjacent in memory: one or two ranges per row of cells.
        typename CellGrid<Dim, Real>::Coordinates a0{};
        const int n0 = grid.neighbourCoordinates(ci[0], 0, a0);
        std::array<typename CellGrid<Dim, Real>::Coordinates, Dim> nb{};
        std::array<int, Dim> nn{};
        for (int d = 1; d < Dim; ++d)
            nn[d] = grid.neighbourCoordinates(ci[d], d, nb[d]);
        std::array<int, Dim> idx{};
        for (;;) {
            std::array<std::int64_t, Dim> c{};
            for (int d = 1; d < Dim; ++d)
                c[d] = nb[d][static_cast<std::size_t>(idx[d])];
            for (int k = 0; k < n0;) {
                int e = k;
                while (e + 1 < n0 && a0[static_cast<std::size_t>(e + 1)] == a0[static_cast<std::size_t>(e)] + 1)
                    ++e;
                c[0] = a0[static_cast<std::size_t>(k)];
                const std::size_t first = grid.linear(c);
                const std::size_t last =
                    first + static_cast<std::size_t>(a0[static_cast<std::size_t>(e)] - a0[static_cast<std::size_t>(k)]);
                add(cellStart[first], cellStart[last + 1]);
                k = e + 1;
            }
            int d = 1;
            while (d < Dim && ++idx[d] == nn[d])
                idx[d++] = 0;
            if (d >= Dim) break;
        }
    } else {
        grid.forEachNeighbourCell(ci, [&](std::size_t cell) {
            const std::uint32_t r = rank_[cell];
            add(cellStart[r], cellStart[r + 1]);
        });
    }
}

template <int Dim, class Real>
ScanQuery<Dim, Real> SortedCellSearch<Dim, Real>::baseQuery(ListKind kind) const {
    ScanQuery<Dim, Real> base{};
    for (int d = 0; d < Dim; ++d) {
        base.xs[d] = xs_[d].data();
        base.periodic[d] = box_.periodic[d];
        base.length[d] = box_.periodic[d] ? box_.length(d) : Real(0);
    }
    base.rs = rs_.data();
    base.order = identity_ ? nullptr : order_.data();
    base.half = kind == ListKind::Half;
    return base;
}

// The hits of sorted particle s, written at w (room for cache.total + 16 needed after rangesOf); returns the end.
template <int Dim, class Real>
template <bool Uniform, ScanIsa Isa>
std::uint32_t* SortedCellSearch<Dim, Real>::scanRow(const ScanQuery<Dim, Real>& base, std::size_t s, CellCache& cache,
                                                    RowBuffer& buf) const {
    ScanQuery<Dim, Real> q = base;
    std::array<std::int64_t, Dim> ci{};
    for (int d = 0; d < Dim; ++d) {
        q.xi[d] = base.xs[d][s];
        ci[d] = grid_.coordinate(q.xi[d], d);
    }
    q.ri = base.rs[s];
    q.self = identity_ ? static_cast<std::uint32_t>(s) : order_[s];
    const std::size_t cell = grid_.linear(ci);
    if (cell != cache.cell) {
        rangesOf(ci, cache);
        cache.cell = cell;
    }
    std::uint32_t* w = buf.reserveMore(cache.total + 16);
    if constexpr (Isa == ScanIsa::Avx512)
        w = scanCandidatesAvx512<Dim, Real, Uniform>(q, cache.ranges, cache.count, w);
    else if constexpr (Isa == ScanIsa::Avx2)
        w = scanCandidatesAvx2<Dim, Real, Uniform>(q, cache.ranges, cache.count, w);
    else
        w = scanCandidatesScalar<Dim, Real, Uniform>(q, cache.ranges, cache.count, w);
    return w;
}

template <int Dim, class Real>
template <bool Uniform, ScanIsa Isa>
void SortedCellSearch<Dim, Real>::fill(NeighbourList& out, ListKind kind) {
    const ScanQuery<Dim, Real> base = baseQuery(kind);
    // Consecutive sorted particles share their cell, so each thread caches the candidate ranges of the last cell.
    assembler_.assembleWithState(
        n_, out, kind, [] { return CellCache{}; },
        [&](std::size_t s, RowBuffer& buf, CellCache& cache) {
            buf.commit(scanRow<Uniform, Isa>(base, s, cache, buf));
        },
        identity_ ? nullptr : order_.data());
}

template <int Dim, class Real>
std::size_t SortedCellSearch<Dim, Real>::forEachRow(RowVisitor visit, void* context, std::size_t rowLimit) const {
    return dispatchScan(uniform_, [&](auto uniform, auto isa) {
        return this->template visitRows<decltype(uniform)::value, decltype(isa)::value>(visit, context, rowLimit);
    });
}

// Rows in sorted order, in chunks of consecutive particles (which share cells, so the range cache works), handed
// out dynamically: each row is the one the list would hold, whatever thread scans it.
template <int Dim, class Real>
template <bool Uniform, ScanIsa Isa>
std::size_t SortedCellSearch<Dim, Real>::visitRows(RowVisitor visit, void* context, std::size_t rowLimit) const {
    const ScanQuery<Dim, Real> base = baseQuery(ListKind::Full);
    const auto n = static_cast<std::int64_t>(n_);
    std::size_t pairs = 0;
    const int chunk = dynamicChunk(static_cast<std::int64_t>(std::min<std::size_t>(n_, rowLimit)));
    parallelRegion([&] {
        RowBuffer buf;
        CellCache cache;
        std::size_t mine = 0;
#pragma omp for schedule(dynamic, chunk)
        for (std::int64_t ss = 0; ss < n; ++ss) {
            const auto s = static_cast<std::size_t>(ss);
            const std::size_t i = identity_ ? s : order_[s];
            if (i >= rowLimit) continue;
            buf.clear();
            buf.commit(scanRow<Uniform, Isa>(base, s, cache, buf));
            visit(context, i, buf.data(), buf.size());
            mine += buf.size();
        }
#pragma omp atomic
        pairs += mine;
    });
    return pairs;
}

template <int Dim, class Real>
std::size_t SortedCellSearch<Dim, Real>::memoryBytes() const {
    std::size_t bytes = rank_.capacity() * sizeof(std::uint32_t) + cellStart_.capacity() * sizeof(std::size_t) +
                        order_.capacity() * sizeof(std::uint32_t) + cellKey_.capacity() * sizeof(std::uint32_t) +
                        rs_.capacity() * sizeof(Real) + assembler_.memoryBytes();
    for (const auto& x : xs_)
        bytes += x.capacity() * sizeof(Real);
    return bytes;
}

template class SortedCellSearch<1, double>;
template class SortedCellSearch<2, double>;
template class SortedCellSearch<3, double>;
template class SortedCellSearch<1, float>;
template class SortedCellSearch<2, float>;
template class SortedCellSearch<3, float>;

} // namespace sph
