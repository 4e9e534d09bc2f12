#pragma once
/// @file
/// @brief One interface over every search variant, chosen once per run (a closed std::variant, no virtual calls).
#include <iterator>
#include <string>
#include <string_view>
#include <variant>

#include "search/all_pairs.hpp"
#include "search/kd_tree.hpp"
#include "search/linked_list_cells.hpp"
#include "search/multilevel_cells.hpp"
#include "search/sorted_cells.hpp"
#include "search/verlet_list.hpp"

namespace sph {

enum class SearchType { AllPairs, LinkedList, SortedCells, SortedCellsMorton, KdTree, VerletList, MultilevelCells };

/// @brief The scene/CLI names of the variants, in SearchType order.
inline constexpr std::string_view kSearchNames[] = {
    "all_pairs", "linked_list", "sorted_cells", "sorted_cells_morton", "kd_tree", "verlet_list", "multilevel_cells"};

inline std::string_view searchName(SearchType t) {
    return kSearchNames[static_cast<int>(t)];
}

/// @throws InvalidArgument naming the allowed values.
inline SearchType parseSearchType(std::string_view name) {
    for (int k = 0; k < static_cast<int>(std::size(kSearchNames)); ++k)
        if (kSearchNames[k] == name) return static_cast<SearchType>(k);
    std::string allowed;
    for (auto n : kSearchNames)
        allowed += (allowed.empty() ? "" : ", ") + std::string(n);
    throw InvalidArgument("unknown neighbour search '" + std::string(name) + "' (allowed: " + allowed + ")");
}

/// @brief A neighbour search of the chosen variant. build() then neighbours(); for the sorted variants order()
/// gives the cell-order permutation of the last build (empty for the others).
template <int Dim, class Real = double>
class NeighbourSearch {
public:
    /// @param verletSkin skin of the Verlet list (ignored by the other variants)
    explicit NeighbourSearch(SearchType type, Real verletSkin = Real(0.1))
        : type_(type), impl_(make(type, verletSkin)) {}

    SearchType type() const { return type_; }
    void build(const PointSet<Dim, Real>& points, const Box<Dim, Real>& box) {
        std::visit([&](auto& s) { s.build(points, box); }, impl_);
    }
    void neighbours(NeighbourList& out, ListKind kind = ListKind::Full) {
        std::visit([&](auto& s) { s.neighbours(out, kind); }, impl_);
    }
    std::span<const std::uint32_t> order() const {
        if (auto* s = std::get_if<SortedCellSearch<Dim, Real>>(&impl_)) return s->order();
        return {};
    }

    /// @brief The sorted-cell search behind this one (nullptr for the other variants), for its row visitor.
    const SortedCellSearch<Dim, Real>* sortedCells() const { return std::get_if<SortedCellSearch<Dim, Real>>(&impl_); }
    /// @brief Bytes the search holds (sorted-cell variant; 0 for the others, which are not counted).
    std::size_t memoryBytes() const {
        const auto* s = sortedCells();
        return s ? s->memoryBytes() : 0;
    }

private:
    using Impl = std::variant<AllPairsSearch<Dim, Real>, LinkedListSearch<Dim, Real>, SortedCellSearch<Dim, Real>,
                              KdTreeSearch<Dim, Real>, VerletListSearch<Dim, Real>, MultilevelCellSearch<Dim, Real>>;
    static Impl make(SearchType t, Real skin) {
        switch (t) {
        case SearchType::AllPairs:
            return AllPairsSearch<Dim, Real>{};
        case SearchType::LinkedList:
            return LinkedListSearch<Dim, Real>{};
        case SearchType::SortedCells:
            return SortedCellSearch<Dim, Real>{CellOrder::RowMajor};
        case SearchType::SortedCellsMorton:
            return SortedCellSearch<Dim, Real>{CellOrder::Morton};
        case SearchType::KdTree:
            return KdTreeSearch<Dim, Real>{};
        case SearchType::VerletList:
            return VerletListSearch<Dim, Real>{skin};
        case SearchType::MultilevelCells:
            return MultilevelCellSearch<Dim, Real>{};
        }
        throw InvalidArgument("NeighbourSearch: unknown variant");
    }
    SearchType type_;
    Impl impl_;
};

} // namespace sph
