#pragma once
/// @file
/// @brief Running a Simulation step by step with a callback: the loop a program embedding sph would otherwise write.
#include <cmath>
#include <cstdint>
#include <limits>

#include "engine/simulation.hpp"

namespace sph {

/// @brief Steps `sim` until its time reaches `endTime` (the last step is cut short to land on it; +inf = no end),
/// `maxSteps` steps were taken (0 = no limit), or `onStep` returns false. `onStep(const Simulation&)` is called after
/// every step; it may return void (never stops the run) or bool (false stops it). Returns the steps taken here.
/// @throws whatever Simulation::step throws (HealthCheckFailed for an unstable run), with the state reached kept
template <int Dim, class Real, class OnStep>
std::int64_t runUntil(Simulation<Dim, Real>& sim, double endTime, OnStep&& onStep, std::int64_t maxSteps = 0) {
    // Times closer than this to the end count as on it (round-off of t += dt).
    const double tolerance = std::isfinite(endTime) ? 1e-12 * std::abs(endTime) : 0;
    std::int64_t taken = 0;
    while (sim.time() < endTime - tolerance && (maxSteps <= 0 || taken < maxSteps)) {
        sim.step(std::isfinite(endTime) ? endTime - sim.time() : std::numeric_limits<double>::infinity());
        ++taken;
        if constexpr (std::is_same_v<decltype(onStep(std::as_const(sim))), bool>) {
            if (!onStep(std::as_const(sim))) break;
        } else {
            onStep(std::as_const(sim));
        }
    }
    return taken;
}

} // namespace sph
