#pragma once
/// @file
/// @brief Sorted-cell search: particles are counting-sorted by cell key (row-major, or Z-order/Morton of the cell
/// coordinates) into private contiguous coordinate arrays, so that the candidates of a particle are a few contiguous
/// ranges (with row-major keys, the three cells along axis 0 are one range). The distance test runs branch-free
/// over those ranges and the list is built in one parallel pass (see ListAssembler).
///
/// The permutation is exposed: applying it to the particle store (Particles::reorder(order())) makes a cell's
/// particles contiguous in the store too, after which the pair loops read near-sequential memory and the next
/// build finds the identity. See also: Ihmsen et al. 2011 (compact hashing / Z-order), GROMACS nbnxm.
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/aligned_allocator.hpp"
#include "core/box.hpp"
#include "search/candidate_scan.hpp"
#include "search/cell_grid.hpp"
#include "search/list_assembler.hpp"
#include "search/neighbour_list.hpp"
#include "search/point_set.hpp"

namespace sph {

/// @brief Order of the cells in memory.
enum class CellOrder { RowMajor, Morton };

template <int Dim, class Real = double>
class SortedCellSearch {
public:
    static constexpr const char* name = "sorted_cells";
    explicit SortedCellSearch(CellOrder order = CellOrder::RowMajor) : cellOrder_(order) {}

    /// @brief Sorts the points by cell into private arrays (the input need not outlive this call).
    void build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box);
    void neighbours(NeighbourList& out, ListKind kind = ListKind::Full);

    /// @brief order()[k] is the input index of the k-th particle in cell order: the permutation to hand to
    /// Particles::reorder for a spatially sorted store.
    std::span<const std::uint32_t> order() const { return order_; }
    /// @brief True when the input was already in cell order (order() is the identity).
    bool inputWasSorted() const { return identity_; }
    CellOrder cellOrder() const { return cellOrder_; }

    /// @brief Receives one row of the full list: particle i (store index) and its neighbours idx[0 .. count).
    using RowVisitor = void (*)(void* context, std::size_t i, const std::uint32_t* idx, std::size_t count);
    /// @brief Hands every row of the full list to visit, in parallel, without storing the list: the rows are those
    /// neighbours() would store, in the same order (so a pass gives the same bits either way). visit must be safe to
    /// call concurrently for different rows. Rows of input index >= rowLimit are neither scanned nor visited (the
    /// fixed wall particles of a pass that never uses their rows). Returns the number of pairs of the rows visited.
    std::size_t forEachRow(RowVisitor visit, void* context, std::size_t rowLimit = SIZE_MAX) const;

    /// @brief Bytes held by the search (sorted copies, cells, permutation, list-assembly buffers).
    std::size_t memoryBytes() const;

private:
    struct CellCache {
        std::size_t cell = SIZE_MAX;
        int count = 0;
        std::size_t total = 0;
        CandidateRange ranges[27]; // 3^(Dim-1) rows x 2 (periodic wrap), or 3^Dim Morton cells
    };
    template <bool Uniform, ScanIsa Isa>
    void fill(NeighbourList& out, ListKind kind);
    template <bool Uniform, ScanIsa Isa>
    std::size_t visitRows(RowVisitor visit, void* context, std::size_t rowLimit) const;
    template <bool Uniform, ScanIsa Isa>
    std::uint32_t* scanRow(const ScanQuery<Dim, Real>& base, std::size_t s, CellCache& cache, RowBuffer& buf) const;
    void rangesOf(const std::array<std::int64_t, Dim>& ci, CellCache& cache) const;
    ScanQuery<Dim, Real> baseQuery(ListKind kind) const;

    CellOrder cellOrder_;
    Box<Dim, Real> box_ = Box<Dim, Real>::unbounded();
    CellGrid<Dim, Real> grid_{};
    std::vector<std::uint32_t> rank_;    // linear cell index -> position of the cell in memory order
    std::vector<std::size_t> cellStart_; // by memory-order cell: first sorted particle, size cells + 1
    std::vector<std::uint32_t> order_;   // sorted position -> input index
    std::vector<std::uint32_t> cellKey_; // scratch: memory-order cell of each input particle
    std::array<AlignedVector<Real>, Dim> xs_;
    AlignedVector<Real> rs_;
    Real uniformRadius_ = 0;
    bool uniform_ = true;
    bool identity_ = true;
    std::size_t n_ = 0;
    ListAssembler assembler_;
};

} // namespace sph
