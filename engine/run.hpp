#pragma once
/// @file
/// @brief Running a Simulation step by step with a callback: the loop a program embedding sph would otherwise write
/// (and the one `sph run` uses).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>
#include <utility>

#include "engine/simulation.hpp"

namespace sph {

/// @brief The default of runUntil's `nextStop`: no time to land on before the end.
struct NoStopBeforeEnd {
    double operator()() const { return std::numeric_limits<double>::infinity(); }
};

/// @brief True when time `t` is on or past `endTime`; times closer than 1e-12 of it count as on it (the round-off of
/// t += dt). Never true for an infinite end.
inline bool reachedEnd(double t, double endTime) {
    return std::isfinite(endTime) && t >= endTime - 1e-12 * std::abs(endTime);
}

/// @brief Steps `sim` until its time reaches `endTime` (the last step is cut short to land on it; +inf = no end),
/// `maxSteps` steps were taken here (0 = no limit), or `onStep` returns false. `onStep(const Simulation&)` is called
/// after every step; it may return void (never stops the run) or bool (false stops it). `nextStop()` gives the next
/// time a step must land on exactly (an output time; +inf for none): no step crosses it. Returns the steps taken here.
/// @throws whatever Simulation::step throws (HealthCheckFailed for an unstable run), with the state reached kept
template <int Dim, class Real, class OnStep, class NextStop = NoStopBeforeEnd>
std::int64_t runUntil(Simulation<Dim, Real>& sim, double endTime, OnStep&& onStep, std::int64_t maxSteps = 0,
                      NextStop&& nextStop = {}) {
    std::int64_t taken = 0;
    while (!reachedEnd(sim.time(), endTime) && (maxSteps <= 0 || taken < maxSteps)) {
        const double t = sim.time();
        const double toEnd = std::isfinite(endTime) ? endTime - t : std::numeric_limits<double>::infinity();
        sim.step(std::min(toEnd, nextStop() - t));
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
