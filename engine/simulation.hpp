#pragma once
/// @file
/// @brief A simulation: the particle store (only the fields the passes declare), a neighbour search, the pipeline
/// of passes the scene names, and an integrator with its time-step policy. The library never prints: the caller
/// drives step() and reads the state.
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/particles.hpp"
#include "integrators/integrator.hpp"
#include "integrators/time_step.hpp"
#include "kernels/kernel.hpp"
#include "physics/pass.hpp"
#include "search/neighbour_search.hpp"

namespace sph {

/// @brief Run-time health checks of Simulation::step(): each failure throws HealthCheckFailed, whose message names the
/// particle (by id), the quantity, the step and the likely cause (e.g. "the time step dt = 0.02 is 6x the stable-step
/// estimate of the initial state ...: lower time_step.dt or use time_step.mode = \"adaptive\""). Always checked: a
/// non-finite value in any field (after every step) and a particle outside the box on a bounded, non-periodic axis
/// (which the neighbour search cannot take). The two checks below can be tuned or switched off.
struct HealthChecks {
    /// Largest change of the total energy E = K + U in one step, relative to the energy scale of the state before the
    /// step, K + |U| + 1/2 sum m c^2 (the sound-speed term gives a fluid at rest a scale). A stable step changes E only
    /// by the integrator's error, or by the work of a body force, far below this; an unstable one multiplies it within
    /// a few steps (the Liu tube at 6x the stable step: 13 % in its second step). 0 = off.
    double energyJump = 0.1;
    /// The time-step policy (adaptive mode, or adaptive_rk) proposing a step shorter than this fraction of its first
    /// step is a collapse: a blow-up the step size is chasing. Checked before the step, so the state is still good.
    /// 0 = off.
    double dtCollapse = 1e-6;

    /// @throws InvalidArgument for a negative bound or dtCollapse >= 1
    void validate() const;
};

/// @brief A health check of the run failed (HealthChecks): the state cannot go on.
class HealthCheckFailed : public InvalidState {
public:
    enum class Cause { NonFinite, Domain, EnergyJump, DtCollapse, Other };
    HealthCheckFailed(Cause cause, const std::string& message) : InvalidState(message), cause_(cause) {}
    Cause cause() const { return cause_; }
    /// @brief Whether the state reached holds only finite values (every cause but NonFinite), so it can be written.
    bool stateFinite() const { return cause_ != Cause::NonFinite; }

private:
    Cause cause_;
};

/// @brief Everything a simulation is made of. The particles carry the initial state: at least `position`,
/// `mass` and `smoothing_length`, and whatever else the first pass reads that no earlier pass writes
/// (e.g. `internal_energy` for an ideal gas, `density` for continuity density). `velocity` is zero if absent.
template <int Dim, class Real = double>
struct SimulationSetup {
    std::string scene = "unnamed";
    Particles<Dim, Real> particles;
    Box<Dim, Real> box = Box<Dim, Real>::unbounded();
    KernelType kernel = KernelType::CubicSpline;
    HSymmetrisation hsym = HSymmetrisation::ArithmeticMean;
    SearchType search = SearchType::SortedCells;
    double verletSkin = 0; ///< skin of the Verlet list; 0 = 0.1 x the largest initial support radius
    int reorderEvery = 10; ///< spatially sort the store every this many steps (sorted-cell searches; 0 = never)
    std::vector<Pass> passes;
    /// The last boundaryCount particles are fixed boundary particles (the dynamic boundary of Crespo et al. 2007,
    /// Liu & Liu's virtual particles): they take part in every pass as neighbours, and their density, pressure and
    /// rates are computed, but the integrator never moves them or changes their velocity and energy. They close a
    /// domain without the density deficiency of a free edge. (The store is not spatially re-sorted when they exist.)
    std::size_t boundaryCount = 0;
    /// Run a momentum pass and the energy pass right after it (same pressure form) in one loop over the pairs.
    /// Bit-identical to separate loops; off only to measure the difference.
    bool fusePasses = true;
    IntegratorType integrator = IntegratorType::LeapFrog;
    AdaptiveSettings adaptive;
    TimeStepPolicy timestep;
    HealthChecks health;
};

/// @brief Totals over all particles (momentum components beyond Dim are zero).
struct Totals {
    double mass = 0;
    std::array<double, 3> momentum{0, 0, 0};
    double kinetic = 0;
    double internal = 0;
    double energy() const { return kinetic + internal; }
};

template <int Dim, class Real = double>
class Simulation {
public:
    /// @brief Allocates the fields the passes need, checks the pipeline is complete (every field a pass reads is
    /// set initially or written by an earlier pass) and evaluates the rates at t = 0.
    /// @throws InvalidArgument with the pass, the field and the fix when the pipeline cannot run
    explicit Simulation(SimulationSetup<Dim, Real> setup);
    ~Simulation();
    Simulation(Simulation&&) noexcept;

    /// @brief Advances one step of at most maxDt (the time-step policy decides; maxDt lets a caller land exactly
    /// on an output time). Returns the step taken.
    /// @throws HealthCheckFailed (an InvalidState) if a value became non-finite, a particle left the domain, the total
    /// energy jumped or the step collapsed (SimulationSetup::health); the message names the particle, the quantity,
    /// the step and the likely cause
    double step(double maxDt = std::numeric_limits<double>::infinity());

    /// @brief Recomputes the derived fields (density by summation, pressure, sound speed, ...) at the current
    /// positions without touching the integrated values or the rates the integrator carries, so the trajectory
    /// does not depend on when it is called. Call it before writing or analysing a state: after a leap-frog step
    /// the derived fields still belong to the last force evaluation, half a step back.
    void synchronise();

    /// @brief The step the policy would take now.
    double proposedDt() const;

    double time() const { return time_; }
    std::int64_t stepCount() const { return steps_; }
    const Particles<Dim, Real>& particles() const { return particles_; }
    /// @brief Mutable access (e.g. to perturb a state); call invalidate() afterwards.
    Particles<Dim, Real>& particles() {
        scanCurrent_ = false;
        return particles_;
    }
    /// @brief Re-evaluates the rates after the caller changed the particles.
    void invalidate();
    const SimulationSetup<Dim, Real>& setup() const { return setup_; }

    /// @brief The live fields (the union of the passes' declarations and what the integrator needs).
    std::vector<std::string> liveFields() const { return particles_.fieldNames(); }
    std::size_t memoryBytes() const;
    /// @brief Neighbour pairs (full list) of the last search.
    std::size_t pairCount() const;
    /// @brief Total pass-evaluations of the pipeline so far (integrator stages included).
    std::int64_t evaluations() const { return evaluations_; }
    Totals totals() const;

private:
    void evaluate();
    Integrand<Real> integrand();
    void wrapPositions();
    void checkFinite() const;
    void sortStore();

    // Health checks (HealthChecks): one O(N) scan per step gives finiteness, the energies and (when due) the
    // stable-step estimate of a state.
    struct StepLimit {
        double dt = std::numeric_limits<double>::infinity(); // the policy's CFL / force / viscous estimate
        std::int64_t id = -1;                                // the particle that sets it
        const char* kind = "";                               // "CFL", "force" or "viscous"
        std::int64_t step = -1;                              // the step it was computed at (-1: not computed)
    };
    struct Scan {
        double energy = 0; // K + U
        double scale = 0;  // K + |U| + 1/2 sum m c^2
        double vmax = 0;   // the largest speed, of particle fastestId
        std::int64_t fastestId = -1;
        std::int64_t nonFinite = -1; // store index of the first particle with a non-finite value (-1: none)
        StepLimit limit;
    };
    Scan scan(bool withLimit) const;
    bool limitDue() const;
    double policyDt(const StepLimit& limit) const;
    void checkPositions() const;
    [[noreturn]] void throwNonFinite(std::size_t i) const;
    void checkEnergy(const Scan& before, const Scan& after) const;
    std::string likelyCause() const;
    std::string describeParticle(std::int64_t id) const; // " (h = ..., |v| = ..., c = ..., |a| = ...)"
    std::string at() const;                              // "step N (t = ...)"

    SimulationSetup<Dim, Real> setup_;
    Particles<Dim, Real> particles_;
    struct Impl;
    std::unique_ptr<Impl> impl_;
    double time_ = 0;
    std::int64_t steps_ = 0;
    std::int64_t evaluations_ = 0;
    bool ratesCurrent_ = false;
    // Health: the scan of the current state (valid while scanCurrent_); the stable-step estimates of the initial state
    // and the latest one before the step under way, and its dt (they explain a failure); the first step (the reference
    // of a collapse).
    Scan scan_;
    bool scanCurrent_ = false;
    StepLimit firstLimit_, stepLimit_;
    double stepDt_ = 0;
    double firstDt_ = 0;
};

} // namespace sph
