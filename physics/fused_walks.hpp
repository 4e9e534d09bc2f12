#pragma once
/// @file
/// @brief The closed set of fused walks (physics/walk.hpp says what each declares), in the order the plan tries them
/// at a pass: the one place a new walk is listed.
#include <cstddef>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "physics/common/momentum_energy.hpp"
#include "physics/pass.hpp"
#include "physics/walk.hpp"
#include "physics/water/continuity_momentum.hpp"

namespace sph {

using FusedWalks = std::tuple<MomentumEnergyWalk, ContinuityMomentumWalk>;

/// @brief The index of walk W in FusedWalks.
template <class W>
constexpr std::size_t walkIndex() {
    return []<std::size_t... I>(std::index_sequence<I...>) {
        std::size_t k = 0;
        static_cast<void>(((std::is_same_v<W, std::tuple_element_t<I, FusedWalks>> ? true : (++k, false)) || ...));
        return k;
    }
    (std::make_index_sequence<std::tuple_size_v<FusedWalks>>{});
}

/// @brief Calls f(std::type_identity<W>{}) for each walk in FusedWalks' order.
template <class F>
void forEachWalk(F&& f) {
    [&]<std::size_t... I>(std::index_sequence<I...>) {
        (f(std::type_identity<std::tuple_element_t<I, FusedWalks>>{}), ...);
    }
    (std::make_index_sequence<std::tuple_size_v<FusedWalks>>{});
}

/// @brief f(std::type_identity<W>{}) for the walk of this index, its result returned.
template <class F>
decltype(auto) visitWalk(std::size_t index, F&& f) {
    return [&]<std::size_t... I>(std::index_sequence<I...>)->decltype(auto) {
        using R = decltype(f(std::type_identity<std::tuple_element_t<0, FusedWalks>>{}));
        if constexpr (std::is_void_v<R>) {
            static_cast<void>(
                ((I == index && (f(std::type_identity<std::tuple_element_t<I, FusedWalks>>{}), true)) || ...));
        } else {
            R r{};
            static_cast<void>(
                ((I == index && (r = f(std::type_identity<std::tuple_element_t<I, FusedWalks>>{}), true)) || ...));
            return r;
        }
    }
    (std::make_index_sequence<std::tuple_size_v<FusedWalks>>{});
}

/// @brief Whether walk W can take its rows straight from the sorted cells (it declares rowsFromCells).
template <class W>
inline constexpr bool kWalksCells = requires {
    &W::rowsFromCells;
};

/// @brief The parts of walk W at these pass indices (trailing: PlanStep::none, or the index of its Trailing).
template <class W>
struct WalkParts {
    const typename W::First& first;
    const typename W::Second& second;
    const typename W::Trailing* trailing;

    WalkParts(const std::vector<Pass>& passes, std::size_t a, std::size_t b, std::size_t c)
        : first(std::get<typename W::First>(passes[a])), second(std::get<typename W::Second>(passes[b])),
          trailing(trailingAt(passes, c)) {}

private:
    static const typename W::Trailing* trailingAt(const std::vector<Pass>& passes, std::size_t c) {
        if constexpr (std::is_same_v<typename W::Trailing, NoTrailing>)
            return nullptr;
        else
            return c < passes.size() ? &std::get<typename W::Trailing>(passes[c]) : nullptr;
    }
};

} // namespace sph
