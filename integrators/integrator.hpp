#pragma once
/// @file
/// @brief Explicit time integrators over a set of (value, rate) arrays. They know nothing of physics: the caller
/// hands them the arrays to advance (positions with the velocities as their rate; velocities with the
/// accelerations; internal energy, density, smoothing length with their rates when those are integrated), a
/// callback that re-evaluates every rate at the current values, and one that wraps positions into a periodic box.
///
/// - leap_frog:  Liu & Liu (2003) sec. 4.6: values stored at half steps, a half-step prediction for the force
///               evaluation, one evaluation per step; second order.
/// - velocity_verlet: kick-drift-kick (Swope et al. 1982), one evaluation per step; second order.
/// - predictor_corrector: Monaghan (1989) midpoint predictor-corrector, two evaluations; second order.
/// - rk4: classic fourth-order Runge-Kutta, four evaluations.
/// - adaptive_rk: Bogacki-Shampine 3(2) embedded pair (1989) with error control (FSAL: three new
///   evaluations per accepted step); the step adapts to rtol/atol.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "core/aligned_allocator.hpp"

namespace sph {

enum class IntegratorType { LeapFrog, VelocityVerlet, PredictorCorrector, RK4, AdaptiveRK };

inline constexpr std::string_view kIntegratorNames[] = {"leap_frog", "velocity_verlet", "predictor_corrector", "rk4",
                                                        "adaptive_rk"};
inline std::string_view integratorName(IntegratorType t) {
    return kIntegratorNames[static_cast<int>(t)];
}
/// @throws std::invalid_argument naming the allowed integrators
IntegratorType parseIntegratorType(std::string_view name);

/// @brief Error control of adaptive_rk: a step is accepted when max |y3 - y2| / (atol + rtol |y|) <= 1.
struct AdaptiveSettings {
    double rtol = 1e-6;
    double atol = 1e-9;
};

/// @brief One array advanced by the integrator: value' = rate. Pointers stay valid for one step.
template <class Real>
struct IntegratedArray {
    Real* value;
    const Real* rate;
    /// Added to the rate when set: the XSPH drift correction of a position component (value' = rate + extra).
    const Real* extra = nullptr;
    /// An acceleration whose half-step kick is added to the rate too (value' = rate + extra + dt/2 kick, dt the whole
    /// step): the background-pressure term of the transport velocity (physics/water/transport_velocity.hpp).
    const Real* kick = nullptr;
};

/// @brief What a step advances: the position components (rates = velocity components) and the other arrays.
template <class Real>
struct Integrand {
    std::size_t n = 0;
    /// Rows adaptive_rk's error estimate leaves out (not null: skip[i] != 0), a distributed run's halo: its values are
    /// its owners' to advance, and are replaced by theirs.
    const std::uint8_t* skip = nullptr;
    std::vector<IntegratedArray<Real>> positions;
    std::vector<IntegratedArray<Real>> others;
};

template <class Real>
class Integrator {
public:
    using Evaluate = std::function<void()>;
    using Wrap = std::function<void()>;

    explicit Integrator(IntegratorType type, AdaptiveSettings adaptive = {}) : type_(type), adaptive_(adaptive) {}

    IntegratorType type() const { return type_; }
    /// @brief Rate evaluations per step (adaptive_rk: per accepted step, without rejections).
    int evaluationsPerStep() const;

    /// @brief Advances by dt. `ratesCurrent` says whether the rate arrays already hold the rates of the current
    /// values (the integrator then does not evaluate them again). Returns the step actually taken: dt, except for
    /// adaptive_rk, which may take less (it never takes more) and proposes its next step in suggestedDt().
    double step(const Integrand<Real>& y, double dt, bool ratesCurrent, const Evaluate& evaluate, const Wrap& wrap);

    /// @brief The step adaptive_rk proposes next (0 before its first step; the dt given for the other schemes).
    double suggestedDt() const { return suggested_; }
    /// @brief Whether the rate arrays correspond to the values after the last step (so the next step may reuse them).
    bool ratesCurrentAfterStep() const;
    /// @brief Steps adaptive_rk rejected so far.
    std::size_t rejectedSteps() const { return rejected_; }
    /// @brief A distributed run's error estimate for adaptive_rk: called with this store's (the largest error over its
    /// rows), it returns the whole run's (the largest over the ranks, an exact reduction), so that every rank accepts
    /// or rejects the step and proposes the next alike. Unset: the store's own.
    using ErrorReducer = std::function<double(double)>;
    void setErrorReducer(ErrorReducer reduce) { reduce_ = std::move(reduce); }
    /// @brief Leap-frog keeps values at half steps: forget that history (after the caller changes the state).
    void reset() { started_ = false; }
    /// @brief Whether leap-frog has taken its first step (its values are then at half steps).
    bool started() const { return started_; }
    /// @brief Restores the state carried between steps (a checkpoint): started(), suggestedDt(), rejectedSteps().
    void restore(bool started, double suggested, std::size_t rejected) {
        started_ = started, suggested_ = suggested, rejected_ = rejected;
    }

private:
    using Buffer = AlignedVector<Real>;
    void ensureScratch(const Integrand<Real>& y, std::size_t copies);
    double explicitRungeKutta(const Integrand<Real>& y, double dt, bool ratesCurrent, const Evaluate& evaluate,
                              const Wrap& wrap);
    std::vector<IntegratedArray<Real>> all(const Integrand<Real>& y) const;

    IntegratorType type_;
    AdaptiveSettings adaptive_;
    bool started_ = false;
    double suggested_ = 0;
    std::size_t rejected_ = 0;
    ErrorReducer reduce_;
    // scratch_[c][a]: copy c of array a (saved values, stage rates)
    std::vector<std::vector<Buffer>> scratch_;
};

} // namespace sph
