#pragma once
/// @file
/// @brief What a pass is handed each time it runs, and how it declares the fields it reads and writes.
#include <algorithm>
#include <cstddef>
#include <string_view>
#include <utility>
#include <vector>

#include "core/box.hpp"
#include "core/fields.hpp"
#include "core/particles.hpp"
#include "kernels/kernel.hpp"
#include "physics/pair_loop.hpp"
#include "search/neighbour_list.hpp"

namespace sph {

/// @brief One field a pass touches. The simulation allocates the union of every pass's fields.
struct FieldUse {
    std::string_view name;
    FieldKind kind;
    bool written;
};

/// @brief The state a pass runs on.
template <int Dim, class Real>
struct PassContext {
    Particles<Dim, Real>& particles;
    const NeighbourList& neighbours;
    const Box<Dim, Real>& box;
    KernelType kernel;
    HSymmetrisation hsym;
    /// The particles [0, fluidCount) move; the rest are fixed wall particles (SimulationSetup::boundaryCount).
    std::size_t fluidCount = static_cast<std::size_t>(-1);
    /// The time step being taken (0 before the first): a pass whose rates depend on it (the transport velocity's
    /// v~ - v = dt/2 a_b) reads it here.
    double stepDt = 0;

    std::size_t movingCount() const { return std::min(fluidCount, particles.size()); }

    PairLoopInput<Dim, Real> pairInput() const {
        return {particles.size(), std::as_const(particles).positions(), particles.data(field::smoothing_length),
                &neighbours, &box};
    }
};

/// @brief Which rows a pair pass computes: every particle's, or only the moving particles' (for a rate that the fixed
/// wall particles never use: their density, velocity and energy are not integrated). Walls stay neighbours either way.
enum class Rows { All, Moving };

/// @brief Runs a pair pass body with the context's kernel and h rule (the kernel is chosen once per call).
template <int Dim, class Real, class Body>
void runPairPass(const PassContext<Dim, Real>& ctx, Body& body, Rows rows = Rows::All) {
    auto in = ctx.pairInput();
    if (rows == Rows::Moving) in.rows = ctx.movingCount();
    visitKernel<Dim>(ctx.kernel, [&](auto kernel) { runPairLoop<decltype(kernel)>(ctx.hsym, in, body); });
}

} // namespace sph
