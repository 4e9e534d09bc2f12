#include "distributed/distributed_simulation.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <numeric>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/text.hpp"
#include "distributed/agreement.hpp"
#include "distributed/partition.hpp"
#include "distributed/store_records.hpp"
#include "engine/halo_plan.hpp"

namespace sph {
namespace {

using namespace distributed_detail;

// (The domain's store is read through std::as_const: Simulation::particles() without it marks the health scan stale,
// and the next step would scan twice.)

// Adds the wall time between its start (construction, start()) and its stop (destruction, stop()) to `total`.
class Stopwatch {
public:
    explicit Stopwatch(double& total) : total_(total) { start(); }
    ~Stopwatch() { stop(); }
    Stopwatch(const Stopwatch&) = delete;
    Stopwatch& operator=(const Stopwatch&) = delete;
    void start() { from_ = std::chrono::steady_clock::now(), running_ = true; }
    void stop() {
        if (running_) total_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - from_).count();
        running_ = false;
    }

private:
    double& total_;
    std::chrono::steady_clock::time_point from_;
    bool running_ = false;
};

// `sorted` (in id order) and `other` (any order: sorted here) merged into `out` in id order. The same order as sorting
// the two together (the ids are distinct), in linear time but for the smaller part's sort.
void mergeById(const std::vector<std::pair<std::int64_t, std::int64_t>>& sorted,
               std::vector<std::pair<std::int64_t, std::int64_t>>& other,
               std::vector<std::pair<std::int64_t, std::int64_t>>& out) {
    std::sort(other.begin(), other.end());
    out.resize(sorted.size() + other.size());
    std::merge(sorted.begin(), sorted.end(), other.begin(), other.end(), out.begin());
}

bool searchKeepsIdOrder(SearchType t) {
    // The cell searches list a cell's particles in store order and all_pairs the whole store in it (the multilevel
    // cells with their levels from the whole store's radii: SearchFrame::reduce); a k-d tree does not.
    return t == SearchType::SortedCells || t == SearchType::SortedCellsMorton || t == SearchType::LinkedList ||
           t == SearchType::AllPairs || t == SearchType::MultilevelCells;
}

} // namespace

template <int Dim>
struct DistributedSimulation<Dim>::Links {
    std::vector<std::vector<std::uint32_t>> sendTo;   // per rank: the owned particles (store indices) in its halo
    std::vector<std::vector<std::uint32_t>> recvFrom; // per rank: the halo particles it owns, in its sending order
    std::size_t halo = 0;
};

template <int Dim>
template <class F>
auto DistributedSimulation<Dim>::collectively(F&& f) -> decltype(f()) {
    return sph::collectively(comm_, std::forward<F>(f), &agreedFailure_);
}

template <int Dim>
DistributedSimulation<Dim>::DistributedSimulation(SimulationSetup<Dim> setup, MPI_Comm comm,
                                                  DistributedSettings settings)
    : comm_(comm), settings_(settings), box_(setup.box), links_(std::make_unique<Links>()) {
    start(std::move(setup), nullptr);
}

template <int Dim>
DistributedSimulation<Dim>::DistributedSimulation(SimulationSetup<Dim> setup, const CarriedState& state, MPI_Comm comm,
                                                  DistributedSettings settings)
    : comm_(comm), settings_(settings), box_(setup.box), links_(std::make_unique<Links>()) {
    start(std::move(setup), &state);
}

template <int Dim>
void DistributedSimulation<Dim>::start(SimulationSetup<Dim> setup, const CarriedState* restored) {
    MPI_Comm_rank(comm_, &rank_);
    MPI_Comm_size(comm_, &ranks_);
    // What the setup alone decides: the same on every rank, so every rank refuses alike.
    if (!searchKeepsIdOrder(setup.search)) {
        // A Verlet list is the sorted cells' list kept between rebuilds, in its last rebuild's order, and a k-d tree
        // lists a row in its tree's order: neither order can be shared by the domains. The sorted cells find the
        // same pairs (every search compares distances at the support radius alike), rows summed in cell order.
        const std::string asked(searchName(setup.search));
        setup.search = SearchType::SortedCells;
        notes_.push_back("search.type = \"" + asked +
                         "\" runs as \"sorted_cells\" on several ranks (the same pairs; "
                         "the rows summed in another order than one process's " +
                         asked + ": round-off differences)");
    }
    if (!(settings_.rebalanceImbalance > 1) || !(settings_.haloMargin >= 0))
        throw InvalidArgument("distributed run: rebalance imbalance must be > 1 and the halo margin >= 0");
    Particles<Dim>& all = setup.particles;
    const std::size_t n = all.size(), moving = n - setup.boundaryCount;
    {
        std::int64_t maxMoving = -1, minFixed = std::numeric_limits<std::int64_t>::max();
        for (std::size_t i = 0; i < moving; ++i)
            maxMoving = std::max(maxMoving, all.ids()[i]);
        for (std::size_t i = moving; i < n; ++i)
            minFixed = std::min(minFixed, all.ids()[i]);
        if (setup.boundaryCount > 0 && !(maxMoving < minFixed))
            throw InvalidArgument("distributed run: the fixed boundary particles must have the largest ids (the "
                                  "domains keep their stores in id order, the fixed particles last)");
        firstFixedId_ = setup.boundaryCount > 0 ? minFixed : maxMoving + 1;
    }
    multilevel_ = setup.search == SearchType::MultilevelCells;
    if (multilevel_ && !setup.mirror.empty())
        throw InvalidArgument("distributed run: mirror walls with search.type = \"multilevel_cells\" are not "
                              "supported on several ranks (the levels' statistics do not count the ghosts yet); use "
                              "\"sorted_cells\"");
    if (multilevel_)
        for (std::size_t i = 0; i < n; ++i)
            if (all.ids()[i] != static_cast<std::int64_t>(i))
                throw InvalidArgument("distributed run: search.type = \"multilevel_cells\" needs the particles' ids to "
                                      "be their places in the store, 0 .. N-1 (particle " +
                                      std::to_string(i) + " has id " + std::to_string(all.ids()[i]) +
                                      "): its levels sample the radii by place");
    const double kappa = visitKernel<Dim>(setup.kernel, [](auto k) { return decltype(k)::kappa; });
    searchScale_ = kappa * searchScaleOf(setup.passes);
    setup.reorderEvery = 0; // id order (see the file's comment)
    // The energy check compares a step's change with the energy scale: of the whole run, not of a domain (one
    // without the blast of a Sedov problem would see the blast's energy arrive as a jump).
    energyJump_ = setup.health.energyJump;
    setup.health.energyJump = 0;

    collectively([&] {
        // The first partition: every rank cuts its share of the whole store, then keeps what its domain holds.
        const std::size_t lo = n * static_cast<std::size_t>(rank_) / static_cast<std::size_t>(ranks_),
                          hi = n * static_cast<std::size_t>(rank_ + 1) / static_cast<std::size_t>(ranks_);
        std::array<std::span<const double>, Dim> x;
        for (int d = 0; d < Dim; ++d)
            x[static_cast<std::size_t>(d)] = all.component(field::position, d).subspan(lo, hi - lo);
        const std::vector<double> weight(hi - lo, 1.0);
        partition_ = std::make_unique<Partition<Dim>>(comm_, x, weight);
        std::vector<std::uint32_t> mine;
        std::array<double, Dim> at{};
        for (std::size_t i = 0; i < n; ++i) {
            for (int d = 0; d < Dim; ++d)
                at[static_cast<std::size_t>(d)] = box_.bounded(d) && box_.periodic[d]
                                                      ? box_.wrap(all.component(field::position, d)[i], d)
                                                      : all.component(field::position, d)[i];
            if (partition_->insideOwnDomain(at, at) || partition_->owner(at) == rank_)
                mine.push_back(static_cast<std::uint32_t>(i));
        }
        std::uint64_t least = mine.size();
        MPI_Allreduce(MPI_IN_PLACE, &least, 1, MPI_UINT64_T, MPI_MIN, comm_);
        if (least == 0)
            throw InvalidArgument("distributed run: a rank's domain holds no particle (" + std::to_string(n) +
                                  " particles on " + std::to_string(ranks_) + " ranks): run on fewer ranks");
        std::sort(mine.begin(), mine.end(),
                  [&](std::uint32_t a, std::uint32_t b) { return all.ids()[a] < all.ids()[b]; });
        std::size_t fixed = 0;
        for (std::uint32_t i : mine)
            fixed += i >= moving;
        Particles<Dim> own = sameFields(all, mine.size());
        {
            Columns<Dim> to(own);
            Columns<Dim> from(all);
            for (std::size_t k = 0; k < mine.size(); ++k) {
                to.copyRow(k, from, mine[k]);
                own.ids()[k] = all.ids()[mine[k]];
            }
        }
        SimulationSetup<Dim> domainSetup = std::move(setup);
        domainSetup.particles = std::move(own);
        domainSetup.boundaryCount = fixed;
        domainSetup.deferFirstEvaluation = true; // evaluated below, with the halo
        sim_ = std::make_unique<Simulation<Dim>>(std::move(domainSetup));
    });
    // One rank has no halo to bring up to date, and its own store is the whole run's frame: it runs as one process.
    if (ranks_ > 1) {
        sim_->setHaloExchanger([this](std::size_t k, Particles<Dim>& p) { exchange(k, p); });
        sim_->setSearchFramer([this](const PointSet<Dim, double>& points) { return frame(points); });
        // adaptive_rk: its error estimate is the largest over every value, so over the ranks an exact maximum.
        sim_->setStepErrorReducer([this](double error) {
            MPI_Allreduce(MPI_IN_PLACE, &error, 1, MPI_DOUBLE, MPI_MAX, comm_);
            return error;
        });
        // Mirror walls: every domain chooses its ghosts by the whole run's reach (one process's ghosts of its owned
        // particles, so the frame counts them alike). A domain makes them from its own store, halo included.
        sim_->setMirrorReach([this](double reach) {
            MPI_Allreduce(MPI_IN_PLACE, &reach, 1, MPI_DOUBLE, MPI_MAX, comm_);
            return reach;
        });
    }
    collectively([&] {
        redistribute(Rebuild::First);
        if (!restored) {
            sim_->invalidate(); // the rates at t = 0 with the halo: the whole store's
            // Cut again by the neighbour counts the evaluation found; the domains take the evaluated state with them
            // (every field, the rates too), so nothing is evaluated twice (grad-h's h would change).
            if (ranks_ > 1) redistribute(Rebuild::Weigh);
            return;
        }
        // The checkpoint's store holds every field the run carries, rates included: the domain continues from it.
        CarriedState state = *restored;
        state.searchOrder.clear(); // the domains keep id order
        Particles<Dim> domain =
            std::as_const(*sim_).particles(); // (restore keeps the halo marks and the domain's boundary count)
        sim_->restore(std::move(domain), state);
    });
    times_ = {}; // times() counts the steps, not the start
}

template <int Dim>
CarriedState DistributedSimulation<Dim>::carriedState() const {
    CarriedState s = sim_->carriedState();
    s.searchOrder.clear();
    double references[2] = {s.firstDt, s.initialNeighbours}; // rank 0's, on every rank
    MPI_Bcast(references, 2, MPI_DOUBLE, 0, comm_);
    s.firstDt = references[0], s.initialNeighbours = references[1];
    return s;
}

template <int Dim>
DistributedSimulation<Dim>::~DistributedSimulation() = default;

template <int Dim>
double DistributedSimulation<Dim>::time() const {
    return sim_->time();
}

template <int Dim>
std::int64_t DistributedSimulation<Dim>::stepCount() const {
    return sim_->stepCount();
}

template <int Dim>
std::size_t DistributedSimulation<Dim>::ownedCount() const {
    const auto halo = sim_->haloMarks();
    return std::as_const(*sim_).particles().size() - static_cast<std::size_t>(std::count(halo.begin(), halo.end(), 1));
}

template <int Dim>
double DistributedSimulation<Dim>::step(double maxDt) {
    const Stopwatch whole(times_.steps);
    Stopwatch reduce(times_.reductions);
    double dt = collectively([&] { return sim_->proposedDt(); });
    MPI_Allreduce(MPI_IN_PLACE, &dt, 1, MPI_DOUBLE, MPI_MIN, comm_); // exact: every rank takes the same step
    const std::array<double, 2> before = lastEnergy_[1] >= 0 ? lastEnergy_ : energyAndScale(); // the last step's end
    reduce.stop();
    const double taken = collectively([&] { return sim_->step(std::min(dt, maxDt)); });
    reduce.start();
    const std::array<double, 2> after = lastEnergy_ = energyAndScale();
    const double jump = std::abs(after[0] - before[0]) / before[1];
    if (energyJump_ > 0 && before[1] > 0 && jump > energyJump_)
        throw HealthCheckFailed(HealthCheckFailed::Cause::EnergyJump,
                                "step " + std::to_string(sim_->stepCount()) + " (t = " + formatNumber(sim_->time()) +
                                    "): the total energy (kinetic + internal) of all ranks jumped from " +
                                    formatNumber(before[0]) + " to " + formatNumber(after[0]) + " in one step, " +
                                    formatNumber(jump, 2) + " of the energy scale " + formatNumber(before[1]) +
                                    " (bound health.energy_jump = " + formatNumber(energyJump_) +
                                    "); the time step dt = " + formatNumber(taken) +
                                    " may be too long (lower time_step.dt or use time_step.mode = \"adaptive\")");
    reduce.stop();
    collectively([&] { redistribute(Rebuild::IfDue); });
    return taken;
}

// As the health scan sums them (engine/health_checks.cpp): K + U and K + |U| + 1/2 sum m c^2 of the owned particles,
// added over the ranks.
template <int Dim>
std::array<double, 2> DistributedSimulation<Dim>::energyAndScale() const {
    const Particles<Dim>& p = std::as_const(*sim_).particles();
    const auto halo = sim_->haloMarks();
    const double* m = p.data(field::mass);
    const auto v = p.vector(field::velocity);
    const double* e = p.hasField(field::internal_energy) ? p.data(field::internal_energy) : nullptr;
    const double* c = p.hasField(field::sound_speed) ? p.data(field::sound_speed) : nullptr;
    double sums[3] = {0, 0, 0}; // kinetic, internal, acoustic
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!halo.empty() && halo[i]) continue;
        double v2 = 0;
        for (int d = 0; d < Dim; ++d)
            v2 += v[d][i] * v[d][i];
        sums[0] += 0.5 * m[i] * v2;
        if (e) sums[1] += m[i] * e[i];
        if (c) sums[2] += 0.5 * m[i] * c[i] * c[i];
    }
    MPI_Allreduce(MPI_IN_PLACE, sums, 3, MPI_DOUBLE, MPI_SUM, comm_);
    return {sums[0] + sums[1], sums[0] + std::abs(sums[1]) + sums[2]};
}

template <int Dim>
void DistributedSimulation<Dim>::synchronise() {
    collectively([&] { sim_->synchronise(); });
    lastEnergy_ = {0, -1}; // the sound speed changed
}

// The whole store's frame from the owned particles of every rank (halo particles are someone's owned ones).
template <int Dim>
SearchFrame<Dim, double> DistributedSimulation<Dim>::frame(const PointSet<Dim, double>& points) const {
    const Stopwatch watch(times_.frames);
    // First, whether every rank's points can be searched: a rank whose search would refuse a position (a particle
    // out of the box, a non-finite value) stops here, before the frame's reductions, and the others stop at them
    // (failedElsewhere); the step then throws the failing rank's error on every rank.
    if (ranks_ > 1) { // (one rank: its own search refuses the position, and no rank waits)
        validatePoints(points, box_);
        failedElsewhere(comm_, agreedFailure_);
    }
    const auto halo = sim_->haloMarks();
    // Past the store's particles the points are the mirror ghosts (inside an evaluation): a ghost counts as its
    // parent does, owned or halo.
    const std::size_t real = halo.empty() ? points.n : halo.size();
    const auto parents = sim_->mirrorParents();
    auto ownedPoint = [&](std::size_t i) {
        if (halo.empty()) return true;
        return i < real ? !halo[i] : !halo[parents[i - real]];
    };
    SearchFrame<Dim, double> f;
    double lo[Dim + 1], hi[Dim + 1]; // hi[Dim]: the largest radius
    for (int d = 0; d <= Dim; ++d)
        lo[d] = std::numeric_limits<double>::infinity(), hi[d] = -std::numeric_limits<double>::infinity();
    std::uint64_t n = 0;
    for (std::size_t i = 0; i < points.n; ++i) {
        if (!ownedPoint(i)) continue;
        ++n;
        for (int d = 0; d < Dim; ++d)
            lo[d] = std::min(lo[d], points.x[static_cast<std::size_t>(d)][i]),
            hi[d] = std::max(hi[d], points.x[static_cast<std::size_t>(d)][i]);
        hi[Dim] = std::max(hi[Dim], points.radius[i]);
    }
    MPI_Allreduce(MPI_IN_PLACE, lo, Dim, MPI_DOUBLE, MPI_MIN, comm_);
    MPI_Allreduce(MPI_IN_PLACE, hi, Dim + 1, MPI_DOUBLE, MPI_MAX, comm_);
    MPI_Allreduce(MPI_IN_PLACE, &n, 1, MPI_UINT64_T, MPI_SUM, comm_);
    for (int d = 0; d < Dim; ++d)
        f.lo[static_cast<std::size_t>(d)] = lo[d], f.hi[static_cast<std::size_t>(d)] = hi[d];
    f.rmax = hi[Dim];
    f.n = n;
    if (multilevel_) { // the levels' statistics (search/multilevel_cells.cpp), over every rank
        f.reduce = [this](std::span<double> v, SearchFrame<Dim, double>::Reduce op) {
            const MPI_Op mpi = op == SearchFrame<Dim, double>::Reduce::Min   ? MPI_MIN
                               : op == SearchFrame<Dim, double>::Reduce::Max ? MPI_MAX
                                                                             : MPI_SUM;
            MPI_Allreduce(MPI_IN_PLACE, v.data(), static_cast<int>(v.size()), MPI_DOUBLE, mpi, comm_);
        };
        f.wholeIndex = std::as_const(*sim_).particles().ids().data();
        f.copies = halo.empty() ? nullptr : halo.data();
    }
    return f;
}

// The k-th exchange of the halo plan: every owner sends the fields it names of its particles in other domains' halos.
template <int Dim>
void DistributedSimulation<Dim>::exchange(std::size_t k, Particles<Dim>& p) {
    const Stopwatch watch(times_.exchanges);
    // A rank whose pass threw since the last collective call is in the step's agreement (collectively): stop too.
    if (ranks_ > 1) failedElsewhere(comm_, agreedFailure_);
    const HaloExchange& e = sim_->haloPlan().exchanges[k];
    const std::size_t firstFixed = p.size() - sim_->setup().boundaryCount;
    std::vector<std::pair<double*, bool>> columns; // (values, fixed particles only)
    for (const HaloField& f : e.fields)
        for (int c = 0; c < componentCount(f.kind, Dim); ++c)
            columns.emplace_back(p.data(f.name, c), f.fixedOnly);
    std::vector<std::vector<double>> send(static_cast<std::size_t>(ranks_));
    for (int q = 0; q < ranks_; ++q)
        for (const std::uint32_t i : links_->sendTo[static_cast<std::size_t>(q)])
            for (const auto& [v, fixedOnly] : columns)
                if (!fixedOnly || i >= firstFixed) send[static_cast<std::size_t>(q)].push_back(v[i]);
    std::vector<int> counts;
    const std::vector<double> got = allToAll(comm_, send, counts);
    std::size_t at = 0;
    for (int q = 0; q < ranks_; ++q)
        for (const std::uint32_t i : links_->recvFrom[static_cast<std::size_t>(q)])
            for (const auto& [v, fixedOnly] : columns)
                if (!fixedOnly || i >= firstFixed) v[i] = got[at++];
}

// Between steps: the owned particles that left the domain go to their new owner (after a new partition when the
// counts drifted apart), then every rank rebuilds its halo from the owners' whole records.
template <int Dim>
void DistributedSimulation<Dim>::redistribute(Rebuild when) {
    if (ranks_ == 1 && when == Rebuild::IfDue) return; // one domain: nothing leaves it, and it has no halo
    const Stopwatch watch(times_.rebuilds);
    const Particles<Dim>& p = std::as_const(*sim_).particles();
    const auto halo = sim_->haloMarks();
    auto owned = [&](std::size_t i) { return halo.empty() || !halo[i]; };
    const std::size_t n = p.size();
    if (when == Rebuild::IfDue && !rebuildDue()) return;
    if (when == Rebuild::IfDue) ++rebuilds_; // (traffic() counts what happens between steps)
    if (when != Rebuild::First) {
        // The work of a particle is its row: its neighbour count (+1, for the per-particle passes). The partition is
        // cut again, so weighted, when the largest domain's work exceeds the mean by the bound (and always once after
        // the first evaluation, the first cut having had no counts: a tank's wall particles, whose rows the fused
        // walk does not search, weigh 1 and its water 1 + ~50).
        std::vector<double> weight;
        double work[2] = {0, 0};
        for (std::size_t i = 0; i < n; ++i)
            if (owned(i)) weight.push_back(1.0 + double(sim_->neighbourCount(i))), work[0] += weight.back();
        work[1] = work[0];
        MPI_Allreduce(MPI_IN_PLACE, &work[0], 1, MPI_DOUBLE, MPI_MAX, comm_);
        MPI_Allreduce(MPI_IN_PLACE, &work[1], 1, MPI_DOUBLE, MPI_SUM, comm_);
        imbalance_ = work[1] > 0 ? work[0] * ranks_ / work[1] : 1;
        if (when == Rebuild::Weigh || work[0] > settings_.rebalanceImbalance * work[1] / ranks_) {
            std::vector<std::vector<double>> x(Dim);
            const auto at = p.positions();
            for (std::size_t i = 0; i < n; ++i)
                if (owned(i))
                    for (int d = 0; d < Dim; ++d)
                        x[static_cast<std::size_t>(d)].push_back(at[d][i]);
            std::array<std::span<const double>, Dim> xs;
            for (int d = 0; d < Dim; ++d)
                xs[static_cast<std::size_t>(d)] = x[static_cast<std::size_t>(d)];
            partition_ = std::make_unique<Partition<Dim>>(comm_, xs, weight);
            if (when != Rebuild::Weigh) ++rebalances_;
        }
    }
    Particles<Dim>& store = const_cast<Particles<Dim>&>(p); // read only: Columns wants mutable pointers
    const Columns<Dim> from(store);
    const std::size_t width = from.data.size();
    const auto xp = p.positions(); // (by name once: a lookup per particle would cost more than the loop)
    auto positionOf = [&](std::size_t i) {
        std::array<double, Dim> x{};
        for (int d = 0; d < Dim; ++d)
            x[static_cast<std::size_t>(d)] = xp[d][i];
        return x;
    };

    // 1. Migration.
    std::vector<std::uint32_t> kept;
    std::vector<std::vector<double>> records(static_cast<std::size_t>(ranks_));
    std::vector<std::vector<std::int64_t>> ids(static_cast<std::size_t>(ranks_));
    std::int64_t left = 0;
    for (std::size_t i = 0; i < n; ++i) {
        if (!owned(i)) continue;
        const std::array<double, Dim> at = positionOf(i);
        const int q = partition_->insideOwnDomain(at, at) ? rank_ : partition_->owner(at);
        if (q == rank_) {
            kept.push_back(static_cast<std::uint32_t>(i));
            continue;
        }
        from.pack(i, records[static_cast<std::size_t>(q)]);
        ids[static_cast<std::size_t>(q)].push_back(p.ids()[i]);
        ++left;
    }
    std::vector<int> counts;
    failedElsewhere(comm_, agreedFailure_); // a rank that failed since the last collective call (out of memory, ...)
    const std::vector<double> arrived = allToAll(comm_, records, counts);
    const std::vector<std::int64_t> arrivedIds = allToAll(comm_, ids, counts);
    MPI_Allreduce(MPI_IN_PLACE, &left, 1, MPI_INT64_T, MPI_SUM, comm_);
    if (when == Rebuild::IfDue) migrated_ += left;

    // The owned store, in id order.
    const std::size_t ownCount = kept.size() + arrivedIds.size();
    Particles<Dim> own = sameFields(p, ownCount);
    {
        const Columns<Dim> to(own);
        // (id, source: >= 0 kept index, < 0 arrived). The kept particles are in id order already (the store is):
        // the arrivals, sorted, are merged in.
        std::vector<std::pair<std::int64_t, std::int64_t>> keptOrder, arrivals, order;
        keptOrder.reserve(kept.size());
        for (std::uint32_t i : kept)
            keptOrder.emplace_back(p.ids()[i], static_cast<std::int64_t>(i));
        for (std::size_t k = 0; k < arrivedIds.size(); ++k)
            arrivals.emplace_back(arrivedIds[k], -1 - static_cast<std::int64_t>(k));
        mergeById(keptOrder, arrivals, order);
        for (std::size_t k = 0; k < order.size(); ++k) {
            const auto [id, source] = order[k];
            if (source >= 0)
                to.copyRow(k, from, static_cast<std::size_t>(source));
            else
                to.unpack(k, arrived.data() + static_cast<std::size_t>(-1 - source) * width);
            own.ids()[k] = id;
        }
    }

    // 2. The halo. A pair (i of rank q, j of this rank) interacts within s kappa max(h_i, h_j): within j's own reach
    // when h_j >= h_i, so j's reach box meets q's domain; else within i's reach, so x_j lies in q's reach extent (the
    // box of x_i +- reach_i over q's particles, one allgather). A reach is (1 + haloMargin) s kappa h, for the motion
    // and the growth of h within a step. Both tests are made for every periodic image of j (shifted by +-L on every
    // periodic axis its reach crosses).
    const auto h = own.component(field::smoothing_length);
    const auto xo = own.positions();
    const double grow = searchScale_ * (1 + settings_.haloMargin);
    std::vector<double> extents(static_cast<std::size_t>(2 * Dim * ranks_));
    {
        double mine[2 * Dim];
        for (int d = 0; d < Dim; ++d)
            mine[d] = std::numeric_limits<double>::infinity(), mine[Dim + d] = -std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < ownCount; ++i)
            for (int d = 0; d < Dim; ++d) {
                const double x = xo[d][i], r = grow * h[i];
                mine[d] = std::min(mine[d], x - r), mine[Dim + d] = std::max(mine[Dim + d], x + r);
            }
        failedElsewhere(comm_, agreedFailure_);
        MPI_Allgather(mine, 2 * Dim, MPI_DOUBLE, extents.data(), 2 * Dim, MPI_DOUBLE, comm_);
    }
    auto inExtent = [&](int q, const std::array<double, Dim>& x) {
        const double* e = extents.data() + 2 * Dim * q;
        for (int d = 0; d < Dim; ++d)
            if (!(x[static_cast<std::size_t>(d)] >= e[d] && x[static_cast<std::size_t>(d)] <= e[Dim + d])) return false;
        return true;
    };
    const Columns<Dim> ownColumns(own);
    for (auto& r : records)
        r.clear();
    for (auto& r : ids)
        r.clear();
    std::vector<std::vector<std::uint32_t>> sendTo(static_cast<std::size_t>(ranks_));
    std::vector<int> meet;
    int images = 1; // the shifts -1, 0, +1 period on every periodic axis (one image without any)
    for (int d = 0; d < Dim; ++d)
        if (box_.bounded(d) && box_.periodic[d]) images *= 3;
    for (std::size_t i = 0; i < ownCount; ++i) {
        const double reach = grow * h[i];
        std::array<double, Dim> x{};
        for (int d = 0; d < Dim; ++d)
            x[static_cast<std::size_t>(d)] = xo[d][i];
        meet.clear();
        for (int m = 0; m < images; ++m) {
            std::array<double, Dim> at = x;
            bool crosses = true; // an image across periodic faces; j's reach crosses them
            for (int d = 0, code = m; d < Dim; ++d) {
                if (!(box_.bounded(d) && box_.periodic[d])) continue; // (a digit of m per periodic axis)
                const int shift = code % 3 - 1;                       // -1, 0, +1 periods
                code /= 3;
                if (shift == 0) continue;
                crosses = crosses && (shift > 0 ? x[static_cast<std::size_t>(d)] - reach < box_.lo[d]
                                                : x[static_cast<std::size_t>(d)] + reach > box_.hi[d]);
                at[static_cast<std::size_t>(d)] += shift * (box_.hi[d] - box_.lo[d]);
            }
            if (crosses) { // j's own reach (outside the box, an image's reach would meet the outer domains falsely)
                std::array<double, Dim> lo = at, hi = at;
                for (int d = 0; d < Dim; ++d)
                    lo[static_cast<std::size_t>(d)] -= reach, hi[static_cast<std::size_t>(d)] += reach;
                if (!partition_->insideOwnDomain(lo, hi)) partition_->ranksMeeting(lo, hi, meet);
            }
            for (int q = 0; q < ranks_; ++q) // the others' reach
                if (q != rank_ && inExtent(q, at) && std::find(meet.begin(), meet.end(), q) == meet.end())
                    meet.push_back(q);
        }
        for (const int q : meet) {
            if (q == rank_) continue;
            ownColumns.pack(i, records[static_cast<std::size_t>(q)]);
            ids[static_cast<std::size_t>(q)].push_back(own.ids()[i]);
            sendTo[static_cast<std::size_t>(q)].push_back(static_cast<std::uint32_t>(i));
        }
    }
    const std::vector<double> haloRecords = allToAll(comm_, records, counts);
    const std::vector<std::int64_t> haloIds = allToAll(comm_, ids, counts);

    // 3. The domain's store: owned and halo merged in id order (the fixed particles, the largest ids, last).
    const std::size_t total = ownCount + haloIds.size();
    std::vector<std::pair<std::int64_t, std::int64_t>> ownOrder, haloOrder, order; // (id, >= 0 owned, < 0 halo)
    ownOrder.reserve(ownCount);
    for (std::size_t i = 0; i < ownCount; ++i) // in id order
        ownOrder.emplace_back(own.ids()[i], static_cast<std::int64_t>(i));
    haloOrder.reserve(haloIds.size());
    for (std::size_t k = 0; k < haloIds.size(); ++k)
        haloOrder.emplace_back(haloIds[k], -1 - static_cast<std::int64_t>(k));
    mergeById(ownOrder, haloOrder, order);
    Particles<Dim> domain = sameFields(p, total);
    std::vector<std::uint8_t> marks(total, 0);
    std::vector<std::uint32_t> ownedAt(ownCount), haloAt(haloIds.size());
    std::size_t fixed = 0;
    {
        const Columns<Dim> to(domain);
        for (std::size_t k = 0; k < total; ++k) {
            const auto [id, source] = order[k];
            if (source >= 0) {
                to.copyRow(k, ownColumns, static_cast<std::size_t>(source));
                ownedAt[static_cast<std::size_t>(source)] = static_cast<std::uint32_t>(k);
            } else {
                const auto r = static_cast<std::size_t>(-1 - source);
                to.unpack(k, haloRecords.data() + r * width);
                haloAt[r] = static_cast<std::uint32_t>(k);
                marks[k] = 1;
            }
            domain.ids()[k] = id;
            fixed += id >= firstFixedId_;
        }
    }
    links_->sendTo.assign(static_cast<std::size_t>(ranks_), {});
    links_->recvFrom.assign(static_cast<std::size_t>(ranks_), {});
    for (int q = 0; q < ranks_; ++q)
        for (const std::uint32_t i : sendTo[static_cast<std::size_t>(q)])
            links_->sendTo[static_cast<std::size_t>(q)].push_back(ownedAt[i]);
    for (std::size_t k = 0, q = 0; q < static_cast<std::size_t>(ranks_); ++q)
        for (int c = 0; c < counts[q]; ++c, ++k)
            links_->recvFrom[q].push_back(haloAt[k]);
    links_->halo = haloIds.size();
    if (haloIds.empty()) marks.clear(); // no halo: the checks need not look
    sim_->replaceDomain(std::move(domain), fixed, std::move(marks));
    // What the next steps' rebuildDue() measures against: the owned positions and smoothing lengths now.
    const Particles<Dim>& q = std::as_const(*sim_).particles();
    const auto qh = q.component(field::smoothing_length);
    for (int d = 0; d < Dim; ++d) {
        const auto x = q.component(field::position, d);
        builtAt_[static_cast<std::size_t>(d)].assign(x.begin(), x.end());
    }
    builtH_.assign(qh.begin(), qh.end());
    double hmin = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < q.size(); ++i)
        if (sim_->haloMarks().empty() || !sim_->haloMarks()[i]) hmin = std::min(hmin, qh[i]);
    MPI_Allreduce(MPI_IN_PLACE, &hmin, 1, MPI_DOUBLE, MPI_MIN, comm_);
    slack_ = settings_.haloMargin * searchScale_ * hmin;
}

// The halo holds every pair within (1 + haloMargin) s kappa max(h_i, h_j) of the positions at its last build. It still
// holds every pair within s kappa max(h_i, h_j) of the positions now while twice the largest displacement since then
// plus s kappa times the largest growth of h stays below haloMargin s kappa h_min (the smallest h then): until then
// the domains keep their particles and halos (an owned particle a little outside its domain is still its rank's), and
// nothing is moved between steps. One O(N) pass and one reduction a step.
template <int Dim>
bool DistributedSimulation<Dim>::rebuildDue() const {
    const Particles<Dim>& p = std::as_const(*sim_).particles();
    const auto halo = sim_->haloMarks();
    const auto h = p.component(field::smoothing_length);
    const auto x = p.positions();
    double moved2 = 0, grown = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (!halo.empty() && halo[i]) continue;
        double r2 = 0;
        for (int d = 0; d < Dim; ++d) {
            const double dx = box_.minimumImage(x[d][i] - builtAt_[static_cast<std::size_t>(d)][i], d);
            r2 += dx * dx;
        }
        moved2 = std::max(moved2, r2);
        grown = std::max(grown, h[i] - builtH_[i]);
    }
    double worst = 2 * std::sqrt(moved2) + searchScale_ * grown;
    MPI_Allreduce(MPI_IN_PLACE, &worst, 1, MPI_DOUBLE, MPI_MAX, comm_);
    return !(worst < slack_);
}

template <int Dim>
Particles<Dim> DistributedSimulation<Dim>::gather(int root) const {
    const Particles<Dim>& p = std::as_const(*sim_).particles();
    const auto halo = sim_->haloMarks();
    Particles<Dim>& store = const_cast<Particles<Dim>&>(p);
    const Columns<Dim> from(store);
    const int width = static_cast<int>(from.data.size());
    std::vector<double> records;
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < p.size(); ++i)
        if (halo.empty() || !halo[i]) from.pack(i, records), ids.push_back(p.ids()[i]);
    const int mine = static_cast<int>(ids.size());
    std::vector<int> counts(static_cast<std::size_t>(ranks_)), offsets(counts.size());
    MPI_Gather(&mine, 1, MPI_INT, counts.data(), 1, MPI_INT, root, comm_);
    std::vector<std::int64_t> allIds;
    std::vector<double> all;
    std::vector<int> valueCounts(counts.size()), valueOffsets(counts.size());
    if (rank_ == root) {
        int at = 0;
        for (std::size_t q = 0; q < counts.size(); ++q) {
            offsets[q] = at, valueOffsets[q] = at * width, valueCounts[q] = counts[q] * width;
            at += counts[q];
        }
        allIds.resize(static_cast<std::size_t>(at));
        all.resize(static_cast<std::size_t>(at) * static_cast<std::size_t>(width));
    }
    MPI_Gatherv(ids.data(), mine, MPI_INT64_T, allIds.data(), counts.data(), offsets.data(), MPI_INT64_T, root, comm_);
    MPI_Gatherv(records.data(), mine * width, MPI_DOUBLE, all.data(), valueCounts.data(), valueOffsets.data(),
                MPI_DOUBLE, root, comm_);
    if (rank_ != root) return sameFields(p, 0);
    std::vector<std::size_t> order(allIds.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return allIds[a] < allIds[b]; });
    Particles<Dim> whole = sameFields(p, order.size());
    const Columns<Dim> to(whole);
    for (std::size_t k = 0; k < order.size(); ++k) {
        to.unpack(k, all.data() + order[k] * static_cast<std::size_t>(width));
        whole.ids()[k] = allIds[order[k]];
    }
    return whole;
}

template <int Dim>
Totals DistributedSimulation<Dim>::totals() const {
    const Totals t = sim_->totals();
    const double mine[8] = {t.mass, t.momentum[0], t.momentum[1], t.momentum[2], t.kinetic, t.internal, t.potential, 0};
    std::vector<double> all(8 * static_cast<std::size_t>(ranks_));
    MPI_Allgather(mine, 8, MPI_DOUBLE, all.data(), 8, MPI_DOUBLE, comm_);
    Totals s;
    for (int q = 0; q < ranks_; ++q) { // rank order: the same sum on every rank
        const double* v = all.data() + 8 * q;
        s.mass += v[0], s.momentum[0] += v[1], s.momentum[1] += v[2], s.momentum[2] += v[3];
        s.kinetic += v[4], s.internal += v[5], s.potential += v[6];
    }
    return s;
}

template <int Dim>
std::size_t DistributedSimulation<Dim>::memoryBytes() const {
    std::uint64_t bytes = sim_->memoryBytes();
    for (const auto* lists : {&links_->sendTo, &links_->recvFrom})
        for (const auto& l : *lists)
            bytes += l.capacity() * sizeof(std::uint32_t);
    MPI_Allreduce(MPI_IN_PLACE, &bytes, 1, MPI_UINT64_T, MPI_SUM, comm_);
    return static_cast<std::size_t>(bytes);
}

template <int Dim>
DistributedTraffic DistributedSimulation<Dim>::traffic() const {
    std::int64_t halo = static_cast<std::int64_t>(links_->halo);
    MPI_Allreduce(MPI_IN_PLACE, &halo, 1, MPI_INT64_T, MPI_SUM, comm_);
    return {migrated_, rebalances_, halo, rebuilds_};
}

template class DistributedSimulation<1>;
template class DistributedSimulation<2>;
template class DistributedSimulation<3>;

} // namespace sph
