#pragma once
/// @file
/// @brief A simulation on the ranks of an MPI communicator (built with SPH_MPI=ON). Each rank owns the particles of
/// one domain of a recursive coordinate bisection (distributed/partition.hpp, Zoltan) and holds copies of the
/// particles of other domains within reach of its own (its halo); its Simulation runs on both, and the halo plan
/// (engine/halo_plan.hpp) says which fields of the halo its owners send at which point of every evaluation. Between
/// steps, once the particles have moved far enough to use up the halo's margin, the particles that left a domain
/// migrate to their new owner and the halo is rebuilt; the partition is cut again when the domains' particle counts
/// drift apart.
///
/// The same results for any number of ranks, to the bit: a domain's store holds its particles in id order (the fixed
/// boundary particles, which have the largest ids, last), the cells of its search are laid by the whole run's extent,
/// largest radius and count (SearchFrame, reduced over the ranks), so every owned particle's row lists its neighbours
/// in the order a single process with its store in id order lists them; the step every rank takes is the smallest of
/// their proposals, an exact reduction. A single process re-sorts its store spatially (reorder_every) unless it has
/// boundary particles; a distributed run keeps id order, so it equals a single process run with reorder_every = 0.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include "engine/simulation.hpp"

namespace sph {

template <int Dim>
class Partition;

struct DistributedSettings {
    /// The partition is cut again when the largest domain's work (its particles' neighbour counts + 1) exceeds the
    /// mean by this factor, at a rebuild of the halos; the cut weighs every particle by its work.
    double rebalanceImbalance = 1.2;
    /// The halo reaches (1 + haloMargin) times the largest search radius beyond a domain, so that it still holds
    /// every neighbour after the particles moved within a step (and the smoothing lengths grew, under grad-h).
    double haloMargin = 0.5;
};

/// @brief What a distributed run moved so far (all ranks' sums; collective to read).
struct DistributedTraffic {
    std::int64_t migrated = 0;      ///< particles that changed domain between steps
    std::int64_t rebalances = 0;    ///< times the partition was cut again
    std::int64_t haloParticles = 0; ///< halo particles held now, over all ranks
    std::int64_t rebuilds = 0;      ///< times the domains and halos were rebuilt between steps (migration included)
};

/// @brief What the domains did between steps so far: the same on every rank, read without communication.
struct DistributedEvents {
    std::int64_t migrated = 0;   ///< particles that changed domain
    std::int64_t rebalances = 0; ///< times the partition was cut again because the work drifted apart
    std::int64_t rebuilds = 0;   ///< times the domains and halos were rebuilt (migration included)
    double imbalance = 1;        ///< at the last rebuild: the largest domain's work over the mean, before any new cut
};

/// @brief Where this rank's steps went, in seconds of wall time, summed over the steps since construction (the start's
/// partition and first evaluation not counted; rank-local, not collective).
struct DistributedTimes {
    double steps = 0;      ///< inside step(): all of the below and the rest (the search, the walks, the integrator)
    double exchanges = 0;  ///< the halo exchanges of the evaluations (waiting for the other ranks included)
    double frames = 0;     ///< the search frame's reductions and the agreements before each search
    double rebuilds = 0;   ///< between steps: the migration, the new halos and the repartitions
    double reductions = 0; ///< the step's time-step and energy reductions and its agreements
};

template <int Dim>
class DistributedSimulation {
public:
    /// @brief Every rank of `comm` passes the same setup (the whole scene, e.g. each read the scene file); each keeps
    /// the particles of its domain. Collective.
    /// A Verlet list and a k-d tree run as sorted cells (notes() says so).
    /// @throws InvalidArgument (on every rank alike) for what a distributed run cannot do yet: mirror walls with
    /// multilevel cells; boundary particles whose ids are not the largest; multilevel cells with ids that
    /// are not the places 0 .. N-1; a rank left without particles
    DistributedSimulation(SimulationSetup<Dim> setup, MPI_Comm comm, DistributedSettings settings = {});
    /// @brief Continues a run (a checkpoint: io/checkpoint.hpp) on the ranks of `comm`, however many ranks wrote it:
    /// `setup` is the scene's, with its particles replaced by the checkpoint's whole store (every field, in id
    /// order); `state` is the checkpoint's carried state. The next step does what the checkpointed run's did.
    /// Collective.
    DistributedSimulation(SimulationSetup<Dim> setup, const CarriedState& state, MPI_Comm comm,
                          DistributedSettings settings = {});
    ~DistributedSimulation();

    /// @brief One step of every rank (Simulation::step; the smallest proposal of the ranks, at most maxDt), then the
    /// migration, the halo and, when due, a new partition. Collective.
    /// @throws HealthCheckFailed on every rank when one fails: the message of the lowest failing rank, naming it
    double step(double maxDt = std::numeric_limits<double>::infinity());
    /// @brief Simulation::synchronise on every rank. Collective.
    void synchronise();

    double time() const;
    std::int64_t stepCount() const;
    int rank() const { return rank_; }
    int ranks() const { return ranks_; }
    MPI_Comm communicator() const { return comm_; }
    /// @brief This rank's simulation: its store holds the owned particles and the halo (Simulation::haloMarks).
    const Simulation<Dim>& domain() const { return *sim_; }
    std::size_t ownedCount() const;
    /// @brief The whole store, every field, in id order, on rank `root` (an empty store elsewhere). Collective.
    Particles<Dim> gather(int root = 0) const;
    /// @brief What a checkpoint needs besides the gathered store (the same on every rank but the health checks'
    /// references, which are rank 0's).
    CarriedState carriedState() const;
    /// @brief Totals over all ranks (each rank's sums added in rank order). Collective.
    Totals totals() const;
    /// @brief What the run does otherwise than the setup says (a Verlet list run as sorted cells), one line each.
    const std::vector<std::string>& notes() const { return notes_; }
    /// @brief Collective.
    DistributedTraffic traffic() const;
    /// @brief Not collective (every rank holds the same counts).
    DistributedEvents events() const { return {migrated_, rebalances_, rebuilds_, imbalance_}; }
    /// @brief Not collective: this rank's.
    const DistributedTimes& times() const { return times_; }
    /// @brief Bytes held by every rank's store (owned and halo particles), neighbour list, search and halo lists,
    /// added over the ranks (Simulation::memoryBytes). Collective.
    std::size_t memoryBytes() const;

private:
    struct Links;                               // who sends which particles to whom
    enum class Rebuild { First, IfDue, Weigh }; // the first build; after a step, when due; cut by the work, now
    void redistribute(Rebuild when);
    void exchange(std::size_t k, Particles<Dim>& p);
    SearchFrame<Dim, double> frame(const PointSet<Dim, double>& points) const;
    template <class F>
    auto collectively(F&& f) -> decltype(f());
    std::array<double, 2> energyAndScale() const; // HealthChecks::energyJump's sums, over every rank
    void start(SimulationSetup<Dim> setup, const CarriedState* restored);
    bool rebuildDue() const; // the particles moved (or h grew) too far for the halo since it was built

    MPI_Comm comm_;
    int rank_ = 0, ranks_ = 1;
    DistributedSettings settings_;
    Box<Dim, double> box_;
    std::int64_t firstFixedId_ = 0;           // ids at or above it are the fixed boundary particles
    double searchScale_ = 1;                  // kappa times the passes' search scale: the reach of h
    double energyJump_ = 0;                   // HealthChecks::energyJump, checked here on the whole run's energy
    std::array<double, 2> lastEnergy_{0, -1}; // energyAndScale() at the last step's end (scale < 0: none)
    bool multilevel_ = false;                 // the multilevel cells: the frame also reduces their levels' statistics
    std::vector<std::string> notes_;          // notes()
    std::unique_ptr<Simulation<Dim>> sim_;
    std::unique_ptr<Partition<Dim>> partition_;
    std::unique_ptr<Links> links_;
    std::int64_t migrated_ = 0, rebalances_ = 0, rebuilds_ = 0;
    double imbalance_ = 1; // events().imbalance
    mutable DistributedTimes times_;
    std::array<std::vector<double>, Dim> builtAt_; // the store's positions at the last build of the domains
    std::vector<double> builtH_;                   // ... and smoothing lengths
    double slack_ = 0;                             // haloMargin s kappa h_min then
    mutable int agreedFailure_ = -1; // a rank that failed, found by failedElsewhere inside collectively (agreement.hpp)
};

} // namespace sph
