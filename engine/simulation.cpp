#include "engine/simulation.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "core/text.hpp"
#include "engine/pipeline_plan.hpp"
#include "engine/simulation_impl.hpp"
#include "physics/fused_walks.hpp"

namespace sph {

namespace {

// While alive (and on), the parallel regions this thread starts run on one thread; the old count is restored after.
class OneThreadScope {
public:
    explicit OneThreadScope(bool on) : saved_(on ? omp_get_max_threads() : 0) {
        if (on) omp_set_num_threads(1);
    }
    ~OneThreadScope() {
        if (saved_ > 0) omp_set_num_threads(saved_);
    }
    OneThreadScope(const OneThreadScope&) = delete;
    OneThreadScope& operator=(const OneThreadScope&) = delete;

private:
    int saved_;
};

// How far from a mirror wall a fluid particle gets a ghost: the largest search radius of the fluid, and 10 % for the
// motion within a step (a fraction of h; the ghosts are chosen once per step).
template <int Dim, class Real>
Real mirrorReach(const Particles<Dim, Real>& p, std::size_t fluid, double kappa) {
    const Real* h = p.data(field::smoothing_length);
    Real hmax = 0;
    for (std::size_t i = 0; i < fluid; ++i)
        hmax = std::max(hmax, h[i]);
    return Real(1.1 * kappa) * hmax;
}

// What to add for a field read before anything sets it: the first pass type that writes it, and the others.
std::string missingFieldHint(std::string_view field) {
    if (field == field::density) return "; add a density pass before it or set an initial density";
    const auto writers = passesWriting(field);
    if (writers.empty()) return "";
    const bool vowel = std::string_view("aeiou").find(writers[0][0]) != std::string_view::npos;
    std::string hint = std::string("; add ") + (vowel ? "an " : "a ") + std::string(writers[0]) + " pass before it";
    if (writers.size() > 1)
        hint +=
            " (or another that writes it: " + join(std::vector<std::string_view>(writers.begin() + 1, writers.end())) +
            ")";
    return hint;
}

} // namespace

template <int Dim, class Real>
Simulation<Dim, Real>::Simulation(SimulationSetup<Dim, Real> setup)
    : setup_(std::move(setup)), particles_(std::move(setup_.particles)) {
    setup_.particles = Particles<Dim, Real>(0);
    setup_.timestep.validate();
    setup_.health.validate();
    for (const char* f : {"mass", "smoothing_length"})
        if (!particles_.hasField(f))
            throw InvalidArgument(std::string("simulation: the initial particles must set '") + f + "'");
    particles_.addField(field::velocity, FieldKind::Vector);
    configurePasses(setup_.passes); // what a pass takes from the others (the walls' viscous velocity)
    if (setup_.boundaryCount > particles_.size())
        throw InvalidArgument("simulation: boundaryCount = " + std::to_string(setup_.boundaryCount) + " exceeds the " +
                              std::to_string(particles_.size()) + " particles");

    // Walk the pipeline in order: every field a pass reads must be set initially or written by an earlier pass.
    std::set<std::string> available;
    for (const auto& f : particles_.fieldNames())
        available.insert(f);
    double mu = 0;
    for (std::size_t k = 0; k < setup_.passes.size(); ++k) {
        mu = std::max(mu, passViscosity(setup_.passes[k]));
        std::visit(
            [&](const auto& pass) {
                using P = std::decay_t<decltype(pass)>;
                if constexpr (requires { pass.validate(); }) pass.validate(); // every pass with parameters to check
                const auto uses = pass.fields();
                for (const auto& u : uses)
                    if (u.startsAtZero && !particles_.hasField(u.name)) {
                        particles_.addField(u.name, u.kind);
                        available.insert(std::string(u.name));
                    }
                for (const auto& u : uses) {
                    const std::string name(u.name);
                    const bool writtenHere = u.written;
                    // A field both read and written by this pass (normalised density, h update) must exist already.
                    bool readToo = !writtenHere;
                    for (const auto& v : uses)
                        if (v.name == u.name && !v.written) readToo = true;
                    if (name == field::smoothing_length_reference) readToo = false; // created by the pass itself
                    if (readToo && !available.count(name))
                        throw InvalidArgument("pass " + std::to_string(k) + " ('" + std::string(P::name) +
                                              "') reads '" + name +
                                              "', which the initial particles do not set and no earlier pass "
                                              "writes (available: " +
                                              join(available) + ")" + missingFieldHint(name));
                }
                for (const auto& u : uses) {
                    particles_.addField(u.name, u.kind);
                    if (u.written) available.insert(std::string(u.name));
                }
            },
            setup_.passes[k]);
    }
    const double kappa = visitKernel<Dim>(setup_.kernel, [](auto k) { return decltype(k)::kappa; });
    double skin = setup_.verletSkin;
    if (setup_.search == SearchType::VerletList && !(skin > 0)) {
        Real hmax = 0;
        for (Real h : particles_.scalar(field::smoothing_length))
            hmax = std::max(hmax, h);
        skin = 0.1 * kappa * double(hmax);
        if (!(skin > 0)) skin = 1e-3;
    }
    impl_ = std::unique_ptr<Impl>(new Impl{NeighbourSearch<Dim, Real>(setup_.search, Real(skin)), NeighbourList{},
                                           AlignedVector<Real>{}, Integrator<Real>(setup_.integrator, setup_.adaptive),
                                           kappa * searchScaleOf(setup_.passes), mu});
    impl_->integrated = integratedFields(setup_.passes); // refuses two drifts, or a drift of fixed particles
    impl_->plan = PipelinePlan::make(setup_.passes, setup_.kernel, setup_.hsym, impl_->search.sortedCells() != nullptr,
                                     setup_.fusePasses);
    impl_->halo = HaloPlan::make(setup_.passes, impl_->plan);
    if (!setup_.mirror.empty()) {
        // A pass that sets the fixed particles' values (a wall pass) would set the ghosts, which sit past the fluid.
        for (const Pass& q : setup_.passes) {
            const auto uses = std::visit([](const auto& p) { return p.fields(); }, q);
            if (std::ranges::any_of(uses, [](const FieldUse& u) { return u.boundaryOnly; }))
                throw InvalidArgument("mirror walls cannot be mixed with dummy walls: the " + std::string(passName(q)) +
                                      " pass sets every particle past the fluid, where the mirror ghosts sit; make "
                                      "every container boundary = \"mirror\" (and drop the " +
                                      std::string(passName(q)) + " pass) or every one \"dummy\"");
        }
        const std::size_t fluid = particles_.size() - setup_.boundaryCount;
        MirrorGhosts<Dim, Real>::validate(setup_.mirror, setup_.box, particles_, fluid,
                                          double(mirrorReach(particles_, fluid, impl_->kappa)));
    }
    wrapPositions();
    if (setup_.deferFirstEvaluation) return; // the caller's invalidate() evaluates
    prepareMirror();
    evaluate();
    ratesCurrent_ = true;
    initialNeighbours_ = meanNeighbours();
    checkFinite();
}

template <int Dim, class Real>
Simulation<Dim, Real>::~Simulation() = default;
template <int Dim, class Real>
Simulation<Dim, Real>::Simulation(Simulation&&) noexcept = default;

template <int Dim, class Real>
void Simulation<Dim, Real>::evaluate() {
    restoredOrder_.clear(); // this build's order is the current one
    // Mirror walls: the ghosts of this step join the store for this evaluation only, past the fixed boundary particles
    // (within the capacity prepareMirror reserved); the scope cuts them off again, also when a pass throws.
    const std::size_t real = particles_.size();
    const auto& exchanges = impl_->halo.exchanges;
    std::size_t exchange = 0, item = 0;
    auto exchangeBefore = [&](std::size_t at) {
        if (impl_->exchanger && exchange < exchanges.size() && exchanges[exchange].beforeItem == at &&
            !exchanges[exchange].within)
            impl_->exchanger(exchange++, particles_);
    };
    const std::function<void()> exchangeWithin = [&] { // inside item - 1, the one running
        if (impl_->exchanger && exchange < exchanges.size() && exchanges[exchange].within &&
            exchanges[exchange].beforeItem + 1 == item)
            impl_->exchanger(exchange++, particles_);
    };
    exchangeBefore(HaloExchange::atStart); // before the mirror ghosts, which each domain makes from its own store
    const bool mirror = !setup_.mirror.empty();
    if (mirror) impl_->ghosts.append(setup_.mirror, particles_, real);
    struct CutGhosts {
        Simulation* sim;
        std::size_t real;
        bool on;
        ~CutGhosts() {
            if (!on) return;
            sim->particles_.resize(real);
            NeighbourList& list = sim->impl_->list;
            if (list.offsets.size() > real + 1) {
                if (!list.indices.empty()) list.indices.resize(list.offsets[real]); // the rows are contiguous
                list.offsets.resize(real + 1);
            }
        }
    } cut{this, real, mirror};
    const std::size_t n = particles_.size();
    impl_->radius.resize(n);
    const Real* h = particles_.data(field::smoothing_length);
    const Real kappa = Real(impl_->kappa);
    for (std::size_t i = 0; i < n; ++i)
        impl_->radius[i] = kappa * h[i];
    auto points = PointSet<Dim, Real>::of(particles_, impl_->radius);
    if (impl_->framer) {
        impl_->frame = impl_->framer(points);
        points.frame = &impl_->frame;
    }
    impl_->search.build(points, setup_.box);
    if (mirror) {
        impl_->realOrder.clear();
        for (const std::uint32_t k : impl_->search.order())
            if (k < real) impl_->realOrder.push_back(k);
    }
    PassContext<Dim, Real> ctx{particles_,    impl_->list, setup_.box,
                               setup_.kernel, setup_.hsym, real - setup_.boundaryCount};
    ctx.stepDt = stepDt_;
    ctx.exchangeWithin = &exchangeWithin;
    const auto& passes = setup_.passes;
    const PipelinePlan& plan = impl_->plan;
    auto runPass = [&](std::size_t j) {
        exchangeBefore(item++);
        std::visit([&](const auto& p) { p.run(ctx); }, passes[j]);
    };
    auto runWalk = [&](const PlanStep& s, bool fromCells) {
        exchangeBefore(item++);
        visitWalk(s.walk, [&]<class W>(std::type_identity<W>) {
            const WalkParts<W> parts(passes, s.first, s.second, s.trailing);
            if constexpr (kWalksCells<W>)
                if (fromCells) {
                    impl_->visitedPairs = W::runOverCells(parts.first, parts.second, parts.trailing, ctx,
                                                          *impl_->search.sortedCells(), &impl_->list.offsets);
                    return;
                }
            W::run(parts.first, parts.second, parts.trailing, ctx);
        });
    };
    if (plan.listFree) {
        // No stored pairs: the rows come from the search (the same rows, the same bits). The list keeps only its
        // offsets (8 bytes per particle), so the row lengths stay checkable (checkNeighbours); no pass reads it.
        if (!impl_->list.indices.empty()) impl_->list.indices = AlignedVector<std::uint32_t>{};
        impl_->list.kind = ListKind::Full;
    } else {
        impl_->visitedPairs = 0;
        impl_->search.neighbours(impl_->list, ListKind::Full);
    }
    for (const PlanStep& s : plan.steps) {
        for (std::size_t j : s.before)
            runPass(j);
        if (s.fused())
            runWalk(s, plan.listFree);
        else
            runPass(s.first);
        for (std::size_t j : s.after)
            runPass(j);
    }
    ++evaluations_;
}

template <int Dim, class Real>
int Simulation<Dim, Real>::stepThreads() const {
    return setup_.serialBelowPairs > 0 && pairCount() < setup_.serialBelowPairs ? 1 : omp_get_max_threads();
}

template <int Dim, class Real>
std::vector<std::string> Simulation<Dim, Real>::describePlan() const {
    return impl_->plan.describe(setup_.passes, setup_.kernel, setup_.hsym);
}

template <int Dim, class Real>
const HaloPlan& Simulation<Dim, Real>::haloPlan() const {
    return impl_->halo;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::setHaloExchanger(HaloExchanger exchanger) {
    impl_->exchanger = std::move(exchanger);
}

template <int Dim, class Real>
void Simulation<Dim, Real>::replaceDomain(Particles<Dim, Real> particles, std::size_t boundaryCount,
                                          std::vector<std::uint8_t> halo) {
    if (particles.fieldNames() != particles_.fieldNames())
        throw InvalidArgument("Simulation::replaceDomain: the domain's fields {" + join(particles.fieldNames()) +
                              "} are not this simulation's {" + join(particles_.fieldNames()) + "}");
    if (boundaryCount > particles.size())
        throw InvalidArgument("Simulation::replaceDomain: boundaryCount = " + std::to_string(boundaryCount) +
                              " exceeds the domain's " + std::to_string(particles.size()) + " particles");
    if (!halo.empty() && halo.size() != particles.size())
        throw InvalidArgument("Simulation::replaceDomain: " + std::to_string(halo.size()) + " halo marks for " +
                              std::to_string(particles.size()) + " particles");
    particles_ = std::move(particles);
    setup_.boundaryCount = boundaryCount;
    impl_->haloMarks = std::move(halo);
    restoredOrder_.clear();
    scanCurrent_ = false;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::setSearchFramer(SearchFramer framer) {
    impl_->framer = std::move(framer);
}

template <int Dim, class Real>
void Simulation<Dim, Real>::setStepErrorReducer(std::function<double(double)> reduce) {
    impl_->integrator.setErrorReducer(std::move(reduce));
}

template <int Dim, class Real>
void Simulation<Dim, Real>::setMirrorReach(MirrorReach reach) {
    impl_->mirrorReach = std::move(reach);
}

template <int Dim, class Real>
std::span<const std::uint32_t> Simulation<Dim, Real>::mirrorParents() const {
    return impl_->ghosts.parents();
}

template <int Dim, class Real>
std::span<const std::uint8_t> Simulation<Dim, Real>::haloMarks() const {
    return impl_->haloMarks;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::invalidate() {
    scanCurrent_ = false;
    impl_->integrator.reset();
    prepareMirror();
    evaluate();
    ratesCurrent_ = true;
    if (steps_ == 0 && !(initialNeighbours_ > 0)) // the first evaluation was deferred: the checks' reference is this
        initialNeighbours_ = meanNeighbours();
}

template <int Dim, class Real>
void Simulation<Dim, Real>::synchronise() {
    if (ratesCurrent_) return; // the last evaluation was at exactly this state
    scanCurrent_ = false;      // the derived fields (sound speed) change
    prepareMirror();
    const auto y = integrand();
    std::vector<AlignedVector<Real>> saved;
    for (const auto* group : {&y.positions, &y.others})
        for (const auto& a : *group)
            saved.emplace_back(a.rate, a.rate + y.n);
    evaluate();
    std::size_t k = 0;
    for (const auto* group : {&y.positions, &y.others})
        for (const auto& a : *group) {
            std::copy(saved[k].begin(), saved[k].end(), const_cast<Real*>(a.rate));
            ++k;
        }
}

template <int Dim, class Real>
Integrand<Real> Simulation<Dim, Real>::integrand() {
    Integrand<Real> y;
    y.n = particles_.size() - setup_.boundaryCount; // boundary particles sit at the end and are never advanced
    if (!impl_->haloMarks.empty()) y.skip = impl_->haloMarks.data();
    auto& p = particles_;
    const IntegratedFields& f = impl_->integrated;
    for (int d = 0; d < Dim && f.positions; ++d)
        y.positions.push_back({p.data(field::position, d), p.data(field::velocity, d),
                               f.drift.empty() ? nullptr : p.data(f.drift, d),
                               f.kick.empty() ? nullptr : p.data(f.kick, d)});
    for (const IntegratedField& a : f.others)
        for (int c = 0; c < componentCount(a.kind, Dim); ++c)
            y.others.push_back({p.data(a.value, c), p.data(a.rate, c)});
    return y;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::wrapPositions() {
    for (int d = 0; d < Dim; ++d) {
        if (!setup_.box.periodic[d]) continue;
        Real* x = particles_.data(field::position, d);
        for (std::size_t i = 0; i < particles_.size(); ++i)
            x[i] = setup_.box.wrap(x[i], d);
    }
}

// SimulationSetup::walls: put a moving particle beyond a wall face back onto it and remove its velocity into the wall.
// count: after a drift (a crossing); else only the velocities of particles on a face are checked.
template <int Dim, class Real>
void Simulation<Dim, Real>::guardWalls(bool count) {
    const WallGuard& g = setup_.walls;
    if (!g.active(Dim)) return;
    auto& p = particles_;
    const std::size_t moving = p.size() - setup_.boundaryCount;
    std::int64_t crossed = 0;
    for (int d = 0; d < Dim; ++d) {
        const auto dd = static_cast<std::size_t>(d);
        const Real lo = Real(g.lo[dd]), hi = Real(g.hi[dd]);
        Real* x = p.data(field::position, d);
        Real* v = p.data(field::velocity, d);
        for (std::size_t i = 0; i < moving; ++i) {
            const bool below = x[i]<lo, above = x[i]> hi;
            if (below || above) {
                if (count && g.failOnCrossing)
                    throw HealthCheckFailed(
                        HealthCheckFailed::Cause::WallCrossing,
                        "during step " + std::to_string(steps_ + 1) + " (from t = " + formatNumber(time_) +
                            "): particle id " + std::to_string(p.ids()[i]) + " crossed the wall at position[" +
                            std::to_string(d) + "] = " + formatNumber(below ? lo : hi) + " (it reached " +
                            formatNumber(x[i]) +
                            "; health.fail_on_wall_crossing = true): the wall treatment let it "
                            "through; check the wall layers (at least the kernel support thick), the wall pass and the "
                            "time step (" +
                            likelyCause() + ")");
                x[i] = below ? lo : hi;
                crossed += count;
            }
            if ((x[i] <= lo && v[i] < 0) || (x[i] >= hi && v[i] > 0)) v[i] = 0;
        }
    }
    wallCrossings_ += crossed;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::sortStore() {
    const bool sorted = setup_.search == SearchType::SortedCells || setup_.search == SearchType::SortedCellsMorton;
    if (!sorted || setup_.reorderEvery <= 0 || steps_ % setup_.reorderEvery != 0 || setup_.boundaryCount > 0) return;
    const auto order = searchOrder();
    if (order.size() != particles_.size()) return;
    bool identity = true;
    for (std::size_t k = 0; k < order.size() && identity; ++k)
        identity = order[k] == k;
    if (identity) return;
    // Every field moves together, rates included, so the rates stay current; the neighbour list is stale but every
    // evaluation rebuilds it before any pass reads it.
    particles_.reorder(order);
}

// Of the last build (after restore(): the checkpointed run's last build), of the real particles (mirror ghosts left
// out).
template <int Dim, class Real>
std::span<const std::uint32_t> Simulation<Dim, Real>::searchOrder() const {
    if (!restoredOrder_.empty()) return restoredOrder_;
    if (!setup_.mirror.empty()) return impl_->realOrder;
    return impl_->search.order();
}

// SimulationSetup::mirror: chooses the ghosts of the next evaluations (physics/walls/mirror_walls.hpp) and reserves the
// store's capacity for them now, while nobody holds pointers to its fields: appending them in the step's evaluations
// then never moves a field (a std::vector keeps its capacity when it shrinks).
template <int Dim, class Real>
void Simulation<Dim, Real>::prepareMirror() {
    if (setup_.mirror.empty()) return;
    const std::size_t real = particles_.size(), fluid = real - setup_.boundaryCount;
    Real reach = mirrorReach(particles_, fluid, impl_->kappa);
    if (impl_->mirrorReach) reach = impl_->mirrorReach(reach); // a domain's: the whole run's
    impl_->ghosts.select(setup_.mirror, particles_, fluid, reach);
    particles_.resize(real + impl_->ghosts.count());
    particles_.resize(real);
}

template <int Dim, class Real>
double Simulation<Dim, Real>::proposedDt() const {
    if (setup_.timestep.mode != TimeStepMode::Adaptive) return policyDt(StepLimit{});
    return policyDt(scanCurrent_ && scan_.limit.step >= 0 ? scan_.limit : scan(true).limit);
}

template <int Dim, class Real>
double Simulation<Dim, Real>::policyDt(const StepLimit& limit) const {
    const auto& ts = setup_.timestep;
    double dt = ts.dt;
    if (ts.mode == TimeStepMode::Adaptive) dt = std::isfinite(limit.dt) ? limit.dt : ts.dt;
    if (setup_.integrator == IntegratorType::AdaptiveRK && impl_->integrator.suggestedDt() > 0)
        dt = std::min(dt, impl_->integrator.suggestedDt());
    return std::clamp(dt, ts.dtMin, ts.dtMax);
}

template <int Dim, class Real>
double Simulation<Dim, Real>::step(double maxDt) {
    if (!(maxDt > 0)) throw InvalidArgument("Simulation::step: maxDt must be > 0, got " + std::to_string(maxDt));
    const OneThreadScope serial(stepThreads() == 1);
    sortStore();
    if (!scanCurrent_) {
        scan_ = scan(limitDue());
        scanCurrent_ = true;
        if (scan_.nonFinite >= 0) throwNonFinite(static_cast<std::size_t>(scan_.nonFinite));
    }
    const Scan before = scan_;
    const auto& health = setup_.health;
    if (before.limit.step >= 0) stepLimit_ = before.limit;
    const double policy = policyDt(before.limit);
    if (steps_ == 0) firstDt_ = policy, firstLimit_ = before.limit;
    const bool adaptiveRK = setup_.integrator == IntegratorType::AdaptiveRK;
    const bool varies = setup_.timestep.mode == TimeStepMode::Adaptive || adaptiveRK;
    auto collapse = [&](double dt, bool beforeStep) {
        if (!varies || !(health.dtCollapse > 0) || !(dt < health.dtCollapse * firstDt_)) return;
        throw HealthCheckFailed(
            HealthCheckFailed::Cause::DtCollapse,
            at() + ": the time step collapsed to " + formatNumber(dt) + ", " + formatNumber(dt / firstDt_, 2) +
                " of the first step " + formatNumber(firstDt_) +
                " (bound health.dt_collapse = " + formatNumber(health.dtCollapse) + "); " +
                (adaptiveRK ? "adaptive_rk's error control keeps shortening it; " : "") + "the stable-step estimate " +
                formatNumber(stepLimit_.dt) + " is set by the " + stepLimit_.kind + " limit of particle id " +
                std::to_string(stepLimit_.id) + describeParticle(stepLimit_.id) +
                ": the step is chasing a blow-up (particles about to overlap, a pressure or sound speed running away); "
                "check the scene where that particle is. The state is that " +
                (beforeStep ? "before this step" : "after this step"));
    };
    collapse(policy, true);
    const double dt = std::min(policy, maxDt);
    stepDt_ = dt;
    prepareMirror(); // before the integrator holds pointers to the fields
    const auto y = integrand();
    double taken = 0;
    try {
        taken = impl_->integrator.step(
            y, dt, ratesCurrent_,
            [this] {
                try {
                    evaluate();
                } catch (const InvalidState&) {
                    checkPositions(); // the search rejects bad positions: name the particle and the likely cause
                    throw;
                }
            },
            [this] {
                wrapPositions();
                guardWalls(true);
            });
    } catch (const HealthCheckFailed&) {
        throw;
    } catch (const Error& e) {
        throw HealthCheckFailed(HealthCheckFailed::Cause::Other, "during step " + std::to_string(steps_ + 1) +
                                                                     " (from t = " + formatNumber(time_) +
                                                                     "): " + e.what() + "; " + likelyCause());
    }
    guardWalls(false); // the velocities of the step's end, into a face (a scheme may restore them after a drift)
    time_ += taken;
    ++steps_;
    ratesCurrent_ = impl_->integrator.ratesCurrentAfterStep();
    scan_ = scan(limitDue());
    scanCurrent_ = true;
    if (scan_.nonFinite >= 0) throwNonFinite(static_cast<std::size_t>(scan_.nonFinite));
    checkEnergy(before, scan_);
    checkNeighbours();
    if (adaptiveRK && taken < dt) collapse(taken, false);
    return taken;
}

template <int Dim, class Real>
std::size_t Simulation<Dim, Real>::memoryBytes() const {
    return particles_.memoryBytes() + impl_->list.indices.capacity() * sizeof(std::uint32_t) +
           impl_->list.offsets.capacity() * sizeof(std::size_t) + impl_->radius.capacity() * sizeof(Real) +
           impl_->search.memoryBytes();
}

template <int Dim, class Real>
std::size_t Simulation<Dim, Real>::pairCount() const {
    if (impl_->visitedPairs) return impl_->visitedPairs;
    const auto& list = impl_->list;
    const std::size_t moving = particles_.size() - setup_.boundaryCount;
    return list.particleCount() == particles_.size() ? list.offsets[moving] - list.offsets[0] : list.pairCount();
}

template <int Dim, class Real>
std::size_t Simulation<Dim, Real>::neighbourCount(std::size_t i) const {
    const auto& list = impl_->list;
    return i + 1 < list.offsets.size() ? list.count(i) : 0;
}

template <int Dim, class Real>
Totals Simulation<Dim, Real>::totals() const {
    Totals t;
    const auto& p = particles_;
    const Real* m = p.data(field::mass);
    const auto v = p.vector(field::velocity);
    const Real* e = p.hasField(field::internal_energy) ? p.data(field::internal_energy) : nullptr;
    std::array<double, 3> g{0, 0, 0}; // the body force of the momentum passes
    for (const auto& pass : setup_.passes)
        std::visit(
            [&](const auto& q) {
                if constexpr (requires { q.bodyForce; })
                    for (std::size_t d = 0; d < 3; ++d)
                        g[d] += q.bodyForce[d];
            },
            pass);
    const std::size_t moving = p.size() - std::min(p.size(), setup_.boundaryCount);
    const std::uint8_t* halo = impl_->haloMarks.empty() ? nullptr : impl_->haloMarks.data();
    for (std::size_t i = 0; i < moving; ++i)
        for (int d = 0; d < Dim && !(halo && halo[i]); ++d)
            t.potential -= double(m[i]) * g[static_cast<std::size_t>(d)] * double(p.data(field::position, d)[i]);
    for (std::size_t i = 0; i < p.size(); ++i) {
        if (halo && halo[i]) continue;
        double v2 = 0;
        for (int d = 0; d < Dim; ++d) {
            t.momentum[static_cast<std::size_t>(d)] += double(m[i]) * v[d][i];
            v2 += double(v[d][i]) * v[d][i];
        }
        t.mass += m[i];
        t.kinetic += 0.5 * double(m[i]) * v2;
        if (e) t.internal += double(m[i]) * e[i];
    }
    return t;
}

template <int Dim, class Real>
CarriedState Simulation<Dim, Real>::carriedState() const {
    CarriedState s;
    s.time = time_, s.steps = steps_, s.evaluations = evaluations_, s.wallCrossings = wallCrossings_;
    s.ratesCurrent = ratesCurrent_;
    s.integratorStarted = impl_->integrator.started();
    s.suggestedDt = impl_->integrator.suggestedDt();
    s.rejectedSteps = static_cast<std::int64_t>(impl_->integrator.rejectedSteps());
    s.firstDt = firstDt_, s.lastDt = stepDt_;
    s.initialNeighbours = initialNeighbours_;
    const auto order = searchOrder();
    s.searchOrder.assign(order.begin(), order.end());
    return s;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::restore(Particles<Dim, Real> particles, const CarriedState& state) {
    auto describe = [](const Particles<Dim, Real>& p) {
        std::set<std::string> names;
        for (const auto& f : p.fieldNames())
            names.insert(f + (p.kind(f) == FieldKind::Scalar   ? ""
                              : p.kind(f) == FieldKind::Vector ? " (vector)"
                                                               : " (tensor)"));
        return names;
    };
    const auto have = describe(particles_), got = describe(particles);
    if (have != got)
        throw InvalidArgument("Simulation::restore: the state holds the fields {" + join(got) +
                              "}, this simulation's passes need {" + join(have) +
                              "}: it is not a state of this setup (another scene, or other passes)");
    if (!state.searchOrder.empty() && state.searchOrder.size() != particles.size())
        throw InvalidArgument("Simulation::restore: the search order has " + std::to_string(state.searchOrder.size()) +
                              " entries for " + std::to_string(particles.size()) + " particles");
    if (setup_.boundaryCount > particles.size())
        throw InvalidArgument("Simulation::restore: the state holds " + std::to_string(particles.size()) +
                              " particles, fewer than the setup's " + std::to_string(setup_.boundaryCount) +
                              " boundary particles");
    particles_ = std::move(particles);
    time_ = state.time, steps_ = state.steps, evaluations_ = state.evaluations, wallCrossings_ = state.wallCrossings;
    ratesCurrent_ = state.ratesCurrent;
    impl_->integrator.restore(state.integratorStarted, state.suggestedDt,
                              static_cast<std::size_t>(std::max<std::int64_t>(state.rejectedSteps, 0)));
    firstDt_ = state.firstDt, stepDt_ = state.lastDt;
    initialNeighbours_ = state.initialNeighbours;
    firstLimit_ = stepLimit_ = StepLimit{};
    restoredOrder_ = state.searchOrder;
    scanCurrent_ = false;
}

template class Simulation<1, double>;
template class Simulation<2, double>;
template class Simulation<3, double>;

} // namespace sph
