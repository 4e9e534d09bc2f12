#pragma once
/// @file
/// @brief A simulation: the particle store (only the fields the passes declare), a neighbour search, the pipeline
/// of passes the scene names, and an integrator with its time-step policy. The library never prints: the caller
/// drives step() and reads the state.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "core/box.hpp"
#include "core/error.hpp"
#include "core/particles.hpp"
#include "engine/particle_relaxation.hpp"
#include "integrators/integrator.hpp"
#include "integrators/time_step.hpp"
#include "kernels/kernel.hpp"
#include "physics/pass.hpp"
#include "physics/walls/mirror_walls.hpp"
#include "search/neighbour_search.hpp"

namespace sph {

struct HaloPlan;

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
    /// A moving particle with more neighbours than this many times the initial mean count (over the moving particles)
    /// is an explosion of the neighbour count: particles piling onto one spot (a pairing or compression blow-up) or a
    /// smoothing length running away. Legitimate growth stays well below 100: a shock compresses a few times (4x for
    /// gamma = 1.4 in 1-D); the evacuated centre of the Sedov blast at 24^3, whose h follows its falling density,
    /// reaches 22x. 0 = off.
    double neighbourExplosion = 100;
    /// The mean neighbour count of the moving particles falling below this fraction of its initial value is a
    /// collapse: the smoothing lengths shrinking away or the particles flying apart (e.g. 0.05: the Liu tube at 6x the
    /// stable step, with the energy check off, falls to 0.033 by step 6). 0 = off (the default).
    double neighbourCollapse = 0;

    /// @throws InvalidArgument for a negative bound or dtCollapse >= 1
    void validate() const;
};

/// @brief The last line of defence of a container: the inner faces of its walls, an axis-aligned box the moving
/// particles must stay inside (-inf / +inf where an axis has no wall, e.g. an open top). Whenever the integrator moves
/// the particles, one found beyond a face is put back onto it, its velocity into the wall is removed, and it is
/// counted (Simulation::wallCrossings()); with failOnCrossing the run stops instead (HealthCheckFailed, naming the
/// particle and the wall). A well-resolved wall treatment never lets it act: the count says whether it did.
struct WallGuard {
    std::array<double, 3> lo{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                             -std::numeric_limits<double>::infinity()};
    std::array<double, 3> hi{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                             std::numeric_limits<double>::infinity()};
    bool failOnCrossing = false;
    bool active(int dim) const {
        for (int d = 0; d < dim; ++d)
            if (lo[static_cast<std::size_t>(d)] > -std::numeric_limits<double>::infinity() ||
                hi[static_cast<std::size_t>(d)] < std::numeric_limits<double>::infinity())
                return true;
        return false;
    }
};

/// @brief A health check of the run failed (HealthChecks): the state cannot go on.
class HealthCheckFailed : public InvalidState {
public:
    enum class Cause { NonFinite, Domain, EnergyJump, DtCollapse, WallCrossing, NeighbourCount, Other };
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
    /// Run a momentum pass and the energy pass right after it (same pressure form) in one loop over the pairs
    /// (bit-identical to separate loops), and continuity_density, equation_of_state, momentum as the EOS then one loop
    /// over the pairs (physics/water/continuity_momentum.hpp: equal to separate loops to round-off; when these three
    /// are the whole pipeline on the sorted-cell search, without storing a neighbour list). Off only to measure the
    /// difference.
    bool fusePasses = true;
    /// A step whose last evaluation had fewer pair interactions than this (Simulation::pairCount) runs on one thread:
    /// below it the second thread's fork and join in every parallel region cost more than its share of the work
    /// (docs/performance.md, small scenes). The results do not depend on the thread count. 0: always every thread.
    std::size_t serialBelowPairs = 8000;
    IntegratorType integrator = IntegratorType::LeapFrog;
    AdaptiveSettings adaptive;
    TimeStepPolicy timestep;
    HealthChecks health;
    WallGuard walls; ///< the container's inner faces (none by default)
    /// Plane walls with Liu & Liu's type II ghost particles (physics/walls/mirror_walls.hpp), none by default. The
    /// ghosts exist only inside a rate evaluation: the store, the output and boundaryCount never hold them.
    MirrorWalls mirror;
    /// A distributed run's domain (distributed/distributed_simulation.hpp): the construction does not evaluate the
    /// rates (they need the halo, which the domain brings after it); invalidate() evaluates them before the first
    /// step. (An evaluation may write what the next one reads, e.g. grad-h's smoothing lengths, so it must be one.)
    bool deferFirstEvaluation = false;
    /// What the scene's particle packing did before the run (engine/particle_relaxation.hpp); empty when none ran.
    std::optional<RelaxationReport> relaxation;
};

/// @brief Totals over all particles (momentum components beyond Dim are zero).
struct Totals {
    double mass = 0;
    std::array<double, 3> momentum{0, 0, 0};
    double kinetic = 0;
    double internal = 0;
    /// The body force's potential energy of the moving particles, -sum m g . x (g of the momentum passes; 0 without
    /// one): with it, a dam break's total is conserved but for what viscosity dissipates.
    double potential = 0;
    double energy() const { return kinetic + internal + potential; }
};

/// @brief What a run carries between steps beyond its particle store: with the store (every field, in its order, with
/// the ids) it continues a run bit for bit (Simulation::restore; written and read by io/checkpoint.hpp).
struct CarriedState {
    double time = 0;
    std::int64_t steps = 0;
    std::int64_t evaluations = 0;
    std::int64_t wallCrossings = 0;
    bool ratesCurrent = false;      ///< the rate fields belong to the current values (velocity Verlet, adaptive_rk)
    bool integratorStarted = false; ///< leap-frog: the non-position values are at half steps
    double suggestedDt = 0;         ///< adaptive_rk's proposal for the next step
    std::int64_t rejectedSteps = 0; ///< adaptive_rk's rejections so far
    double firstDt = 0;             ///< the first step: the reference of the dt-collapse check
    double initialNeighbours = 0;   ///< the initial mean neighbour count: the reference of the neighbour checks
    double lastDt = 0;              ///< the last step taken
    std::vector<std::uint32_t>
        searchOrder; ///< cell order of the last search build: the next spatial re-sort applies it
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
    /// @brief Bytes held by the particle store, the neighbour list and the search (sorted-cell variant).
    std::size_t memoryBytes() const;
    /// @brief Neighbour pairs (full list) of the moving particles' rows in the last search (the fixed boundary
    /// particles' rows left out: the fused continuity + momentum walk does not search them; also when the pipeline ran
    /// without storing the list).
    std::size_t pairCount() const;
    /// @brief The neighbour count of particle i's row in the last search (0 for a row the last evaluation did not
    /// search: a fixed boundary particle's under the fused continuity + momentum walk).
    std::size_t neighbourCount(std::size_t i) const;
    /// @brief Total pass-evaluations of the pipeline so far (integrator stages included).
    std::int64_t evaluations() const { return evaluations_; }
    /// @brief The threads a step runs on now: 1 below SimulationSetup::serialBelowPairs, else omp_get_max_threads().
    int stepThreads() const;
    /// @brief How evaluate() runs the passes (engine/pipeline_plan.hpp), one line per walk or pass, for `sph info`.
    std::vector<std::string> describePlan() const;
    /// @brief When each rate evaluation would bring a domain's halo up to date (engine/halo_plan.hpp): the fields, at
    /// which points of the plan. Derived at construction from the passes' declarations.
    const HaloPlan& haloPlan() const;
    /// @brief The seam of a distributed run: called with k and the store at the k-th exchange of haloPlan() in every
    /// evaluation (k = 0 before the search, then before the plan item the exchange precedes), to bring the halo
    /// particles' fields it names up to date. An empty function (the default) is never called.
    using HaloExchanger = std::function<void(std::size_t exchange, Particles<Dim, Real>& particles)>;
    void setHaloExchanger(HaloExchanger exchanger);
    /// @brief A distributed run's domain (distributed/distributed_simulation.hpp): replaces the store by the domain's
    /// particles, its own and its halo (copies of other domains' particles within reach of its own), with the last
    /// boundaryCount of them fixed boundary particles, and keeps everything else the run carries (time, steps, the
    /// integrator's state: the store's fields are the particles' whole state). `halo` marks the halo particles (one
    /// entry per particle, or empty for none): they take part in every pass as neighbours, but the health scan, the
    /// stable-step estimate, the neighbour checks and totals() count the owned particles only, since a halo particle's
    /// own rows lack the neighbours beyond the domain. The next step rebuilds the neighbour search.
    /// @throws InvalidArgument if the fields differ from this simulation's live fields, boundaryCount exceeds the
    /// store or `halo` has the wrong length
    void replaceDomain(Particles<Dim, Real> particles, std::size_t boundaryCount, std::vector<std::uint8_t> halo);
    /// @brief A distributed run's frame of the search grid: called with the points before every search build; the
    /// frame it returns (the whole store's extent, largest radius and count, reduced over the domains) lays the cells,
    /// so every domain has the whole store's cells and rows. An empty function (the default) lays them by the store.
    using SearchFramer = std::function<SearchFrame<Dim, Real>(const PointSet<Dim, Real>& points)>;
    void setSearchFramer(SearchFramer framer);
    /// @brief A distributed run's adaptive_rk error estimate (Integrator::setErrorReducer): given this domain's, the
    /// whole run's. The halo rows are left out of a domain's estimate.
    void setStepErrorReducer(std::function<double(double)> reduce);
    /// @brief A distributed run's reach of the mirror ghosts: called with this store's (its fluid's largest search
    /// radius, plus 10 % for the motion within a step) whenever the ghosts are chosen, it returns the whole run's (the
    /// largest over the domains), so that every domain chooses the ghosts one process would. Unset: the store's own.
    using MirrorReach = std::function<Real(Real reach)>;
    void setMirrorReach(MirrorReach reach);
    /// @brief The store index of each mirror ghost's parent, in the ghosts' order: inside an evaluation ghost k is
    /// particle (and search point) size() + k of the store. Empty without mirror walls.
    std::span<const std::uint32_t> mirrorParents() const;
    /// @brief The halo marks of replaceDomain (empty when the store is the whole run's).
    std::span<const std::uint8_t> haloMarks() const;
    /// @brief Moving particles stopped at a wall face so far (SimulationSetup::walls); 0 in a healthy run.
    std::int64_t wallCrossings() const { return wallCrossings_; }
    Totals totals() const;

    /// @brief The state carried between steps (io/checkpoint.hpp writes it with the particle store).
    CarriedState carriedState() const;
    /// @brief Continues from a checkpointed state: replaces the store (its fields, order and ids) and the carried
    /// state. The simulation must have been built from the same setup (same passes, so the same live fields); the next
    /// step() then does exactly what the checkpointed run's next step did.
    /// @throws InvalidArgument if the store's fields (names, kinds) differ from this simulation's live fields, or the
    /// search order does not fit the store
    void restore(Particles<Dim, Real> particles, const CarriedState& state);

private:
    void evaluate();
    Integrand<Real> integrand();
    void wrapPositions();
    void guardWalls(bool count);
    void checkFinite() const;
    void sortStore();
    void prepareMirror();                               // chooses the mirror ghosts of the next step(s)
    std::span<const std::uint32_t> searchOrder() const; // the cell order of the last build, of the real particles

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
    double meanNeighbours() const;
    void checkNeighbours() const;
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
    std::int64_t wallCrossings_ = 0;
    bool ratesCurrent_ = false;
    std::vector<std::uint32_t> restoredOrder_; // after restore(): the order the next re-sort applies (then cleared)
    // Health: the scan of the current state (valid while scanCurrent_); the stable-step estimates of the initial state
    // and the latest one before the step under way, and its dt (they explain a failure); the first step (the reference
    // of a collapse).
    Scan scan_;
    bool scanCurrent_ = false;
    StepLimit firstLimit_, stepLimit_;
    double stepDt_ = 0;
    double firstDt_ = 0;
    double initialNeighbours_ = 0; // mean neighbour count of the moving particles at t = 0
};

} // namespace sph
