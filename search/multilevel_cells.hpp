#pragma once
/// @file
/// @brief Multi-level sorted-cell search for strongly varying smoothing lengths. Each particle goes to the level L
/// whose cell size s_L = s_0 2^L is the smallest at or above its support radius R_i; every level is a sorted-cell
/// grid of its own particles (row-major, axis-0 cells split in two, as in SortedCellSearch), and all levels share
/// one sorted copy of the coordinates, level after level. A query scans, on each level b, the cells within
/// max(R_q, Rmax_b) of its cell (R_q its own radius, the largest of its cell on the lowest level; Rmax_b the largest
/// radius of level b): since every R_j on level b is at most Rmax_b, that covers every j with r < R_i or r < R_j,
/// i.e. the pair rule r < max(R_i, R_j), with candidates spanning a few of the query's own support instead of the
/// largest one in the box. The distance test is the sorted-cell scan (candidate_scan.hpp), so the pair set is
/// bit-identical to every other variant's. s_0 is the sampled radius minimising the summed (s_L / R_i)^Dim, the
/// candidate volume per particle in units of its own support; at uniform h there is one level and the list is the
/// sorted-cell list. The idea of cells sized per smoothing-length class is that of the cell hierarchy of SWIFT
/// (Schaller et al. 2016), here flattened into independent grids.
#include <array>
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

template <int Dim, class Real = double>
class MultilevelCellSearch {
public:
    static constexpr const char* name = "multilevel_cells";

    /// @brief Sorts the points by level and cell into private arrays (the input need not outlive this call).
    void build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box);
    void neighbours(NeighbourList& out, ListKind kind = ListKind::Full);

    /// @brief order()[k] is the input index of the k-th particle in level-then-cell order.
    std::span<const std::uint32_t> order() const { return order_; }
    /// @brief Number of non-empty levels of the last build (1 at uniform h).
    std::size_t levelCount() const { return levels_.size(); }
    /// @brief The cell size s_0 of level 0 chosen by the last build (levels may lie below it: L < 0).
    Real baseCellSize() const { return base_; }
    /// @brief Candidates the last build's full list tests (every particle against its cell's ranges): divided by
    /// the pair count, the cost per neighbour found (a diagnostic, serial).
    std::size_t candidateCount() const;
    /// @brief Bytes held by the search (sorted copies, cells, permutation, list-assembly buffers).
    std::size_t memoryBytes() const;

private:
    struct Level {
        CellGrid<Dim, Real> grid;
        std::size_t cellBase = 0;              // first cell of the level in cellStart_
        Real rmax = 0;                         // largest support radius among the level's particles
        std::array<std::int64_t, Dim> reach{}; // cells within rmax on each axis
    };
    /// The candidate ranges of the last query a thread saw: a cell of the lowest level (consecutive sorted particles
    /// share it), or one particle above it.
    struct Cache {
        std::size_t key = SIZE_MAX;
        std::size_t total = 0;
        std::vector<CandidateRange> ranges;
        std::array<std::vector<std::int64_t>, Dim> axis; // scratch: the cell coordinates scanned on each axis
    };
    template <bool Uniform, ScanIsa Isa>
    void fill(NeighbourList& out, ListKind kind);
    void rangesOf(std::size_t cell, std::size_t s, Cache& cache) const;

    Box<Dim, Real> box_ = Box<Dim, Real>::unbounded();
    Real base_ = 0;
    std::vector<Level> levels_;
    std::size_t lowestCells_ = 0;           // cells of the lowest level (they come first)
    std::vector<std::size_t> cellStart_;    // by global cell (levels one after the other): first sorted particle
    std::vector<std::uint32_t> order_;      // sorted position -> input index
    std::vector<std::uint32_t> cellKey_;    // scratch: input index -> global cell
    std::vector<std::uint32_t> sortedCell_; // sorted position -> global cell
    std::vector<std::int8_t> exponent_;     // scratch: the level exponent L of each input particle
    std::array<AlignedVector<Real>, Dim> xs_;
    AlignedVector<Real> rs_;
    bool uniform_ = true;
    bool identity_ = true;
    std::size_t n_ = 0;
    ListAssembler assembler_;
};

} // namespace sph
