#include "engine/simulation.hpp"

#include <algorithm>

#include "physics/force_bodies.hpp"

#include "physics/force_bodies.hpp"
#include <cmath>
#include <set>
#include <string>

namespace sph {

template <int Dim, class Real>
struct Simulation<Dim, Real>::Impl {
    NeighbourSearch<Dim, Real> search;
    NeighbourList list;
    AlignedVector<Real> radius;
    Integrator<Real> integrator;
    double kappa;
    double viscosity = 0; // largest mu of the passes, for the viscous time-step limit
};

namespace {

std::string join(const std::set<std::string>& names) {
    std::string s;
    for (const auto& n : names)
        s += (s.empty() ? "" : ", ") + n;
    return s;
}

template <class P>
double passViscosity(const P& p) {
    if constexpr (requires { p.viscosity; }) return p.viscosity;
    return 0;
}

} // namespace

template <int Dim, class Real>
Simulation<Dim, Real>::Simulation(SimulationSetup<Dim, Real> setup)
    : setup_(std::move(setup)), particles_(std::move(setup_.particles)) {
    setup_.particles = Particles<Dim, Real>(0);
    setup_.timestep.validate();
    for (const char* f : {"mass", "smoothing_length"})
        if (!particles_.hasField(f))
            throw InvalidArgument(std::string("simulation: the initial particles must set '") + f + "'");
    particles_.addField(field::velocity, FieldKind::Vector);
    // An elastic body starts unstressed unless the particles say otherwise.
    for (const auto& pass : setup_.passes)
        if (std::holds_alternative<ElasticStress>(pass))
            particles_.addField(field::deviatoric_stress, FieldKind::Tensor);
    if (setup_.boundaryCount > particles_.size())
        throw InvalidArgument("simulation: boundaryCount = " + std::to_string(setup_.boundaryCount) + " exceeds the " +
                              std::to_string(particles_.size()) + " particles");

    // Walk the pipeline in order: every field a pass reads must be set initially or written by an earlier pass.
    std::set<std::string> available;
    for (const auto& f : particles_.fieldNames())
        available.insert(f);
    double mu = 0;
    for (std::size_t k = 0; k < setup_.passes.size(); ++k) {
        std::visit(
            [&](const auto& pass) {
                using P = std::decay_t<decltype(pass)>;
                if constexpr (std::is_same_v<P, EquationOfState>) pass.validate();
                mu = std::max(mu, passViscosity(pass));
                const auto uses = pass.fields();
                for (const auto& u : uses) {
                    const std::string name(u.name);
                    const bool writtenHere = u.written;
                    // A field both read and written by this pass (normalised density, h update) must exist already.
                    bool readToo = !writtenHere;
                    for (const auto& v : uses)
                        if (v.name == u.name && !v.written) readToo = true;
                    if (name == kSmoothingLengthReference) readToo = false; // created by the pass itself
                    if (readToo && !available.count(name))
                        throw InvalidArgument(
                            "pass " + std::to_string(k) + " ('" + std::string(P::name) + "') reads '" + name +
                            "', which the initial particles do not set and no earlier pass "
                            "writes (available: " +
                            join(available) + ")" +
                            (name == "pressure" || name == "sound_speed" ? "; add an equation_of_state pass before it"
                             : name == "density"     ? "; add a density pass before it or set an initial density"
                             : name == "strain_rate" ? "; add a strain_rate pass before it"
                             : name == "gradient_correction" ? "; add a gradient_correction pass before it"
                             : name == "density_rate"
                                 ? "; smoothing_length mode 'rate' needs a continuity_density pass before it"
                                 : ""));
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
                                           kappa, mu});
    wrapPositions();
    evaluate();
    ratesCurrent_ = true;
    checkFinite();
}

template <int Dim, class Real>
Simulation<Dim, Real>::~Simulation() = default;
template <int Dim, class Real>
Simulation<Dim, Real>::Simulation(Simulation&&) noexcept = default;

template <int Dim, class Real>
void Simulation<Dim, Real>::evaluate() {
    const std::size_t n = particles_.size();
    impl_->radius.resize(n);
    const Real* h = particles_.data(field::smoothing_length);
    const Real kappa = Real(impl_->kappa);
    for (std::size_t i = 0; i < n; ++i)
        impl_->radius[i] = kappa * h[i];
    const auto points = PointSet<Dim, Real>::of(particles_, impl_->radius);
    impl_->search.build(points, setup_.box);
    impl_->search.neighbours(impl_->list, ListKind::Full);
    PassContext<Dim, Real> ctx{particles_, impl_->list, setup_.box, setup_.kernel, setup_.hsym};
    const auto& passes = setup_.passes;
    for (std::size_t k = 0; k < passes.size(); ++k) {
        // A momentum pass directly followed by an energy pass of the same form shares one walk over the pairs
        // (geometry and kernel once); the result is bit-identical to running them in turn.
        const auto* m = std::get_if<Momentum>(&passes[k]);
        const auto* e = k + 1 < passes.size() ? std::get_if<Energy>(&passes[k + 1]) : nullptr;
        if (setup_.fusePasses && m && e && canFuse(*m, *e)) {
            runMomentumAndEnergy(*m, *e, ctx);
            ++k;
            continue;
        }
        std::visit([&](const auto& p) { p.run(ctx); }, passes[k]);
    }
    ++evaluations_;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::invalidate() {
    impl_->integrator.reset();
    evaluate();
    ratesCurrent_ = true;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::synchronise() {
    if (ratesCurrent_) return; // the last evaluation was at exactly this state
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
    auto& p = particles_;
    const bool xsph = p.hasField(field::xsph_correction);
    for (int d = 0; d < Dim; ++d)
        y.positions.push_back({p.data(field::position, d), p.data(field::velocity, d),
                               xsph ? p.data(field::xsph_correction, d) : nullptr});
    if (p.hasField(field::acceleration))
        for (int d = 0; d < Dim; ++d)
            y.others.push_back({p.data(field::velocity, d), p.data(field::acceleration, d)});
    bool densityWritten = false;
    for (const auto& pass : setup_.passes)
        densityWritten = densityWritten || std::holds_alternative<SummationDensity>(pass) ||
                         std::holds_alternative<NormalisedDensity>(pass) ||
                         std::holds_alternative<ReconstructedDensity>(pass);
    if (p.hasField(field::internal_energy_rate))
        y.others.push_back({p.data(field::internal_energy), p.data(field::internal_energy_rate)});
    if (p.hasField(field::density_rate) && !densityWritten)
        y.others.push_back({p.data(field::density), p.data(field::density_rate)});
    if (p.hasField(field::smoothing_length_rate))
        y.others.push_back({p.data(field::smoothing_length), p.data(field::smoothing_length_rate)});
    if (p.hasField(field::deviatoric_stress_rate))
        for (int k = 0; k < Dim * Dim; ++k)
            y.others.push_back({p.data(field::deviatoric_stress, k), p.data(field::deviatoric_stress_rate, k)});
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

template <int Dim, class Real>
void Simulation<Dim, Real>::sortStore() {
    const bool sorted = setup_.search == SearchType::SortedCells || setup_.search == SearchType::SortedCellsMorton;
    if (!sorted || setup_.reorderEvery <= 0 || steps_ % setup_.reorderEvery != 0 || setup_.boundaryCount > 0) return;
    const auto order = impl_->search.order(); // of the last build
    if (order.size() != particles_.size()) return;
    bool identity = true;
    for (std::size_t k = 0; k < order.size() && identity; ++k)
        identity = order[k] == k;
    if (identity) return;
    // Every field moves together, rates included, so the rates stay current; the neighbour list is stale but every
    // evaluation rebuilds it before any pass reads it.
    particles_.reorder(order);
}

template <int Dim, class Real>
double Simulation<Dim, Real>::proposedDt() const {
    const auto& ts = setup_.timestep;
    double dt = ts.dt;
    if (ts.mode == TimeStepMode::Adaptive) {
        const auto& p = particles_;
        const std::size_t n = p.size() - setup_.boundaryCount; // fixed boundary particles do not limit the step
        const Real* h = p.data(field::smoothing_length);
        const auto v = p.vector(field::velocity);
        const Real* c = p.hasField(field::sound_speed) ? p.data(field::sound_speed) : nullptr;
        const bool hasA = p.hasField(field::acceleration);
        std::array<const Real*, Dim> a{};
        if (hasA) a = p.vector(field::acceleration);
        const Real* rho = p.hasField(field::density) ? p.data(field::density) : nullptr;
        double best = std::numeric_limits<double>::infinity();
        for (std::size_t i = 0; i < n; ++i) {
            double v2 = 0, a2 = 0;
            for (int d = 0; d < Dim; ++d) {
                v2 += double(v[d][i]) * v[d][i];
                if (hasA) a2 += double(a[d][i]) * a[d][i];
            }
            const double hi = h[i];
            const double speed = (c ? double(c[i]) : 0.0) + std::sqrt(v2);
            if (speed > 0) best = std::min(best, ts.cfl * hi / speed);
            if (a2 > 0) best = std::min(best, ts.force * std::sqrt(hi / std::sqrt(a2)));
            if (impl_->viscosity > 0 && rho)
                best = std::min(best, ts.viscous * double(rho[i]) * hi * hi / impl_->viscosity);
        }
        dt = std::isfinite(best) ? best : ts.dt;
    }
    if (setup_.integrator == IntegratorType::AdaptiveRK && impl_->integrator.suggestedDt() > 0)
        dt = std::min(dt, impl_->integrator.suggestedDt());
    return std::clamp(dt, ts.dtMin, ts.dtMax);
}

template <int Dim, class Real>
double Simulation<Dim, Real>::step(double maxDt) {
    if (!(maxDt > 0)) throw InvalidArgument("Simulation::step: maxDt must be > 0, got " + std::to_string(maxDt));
    sortStore();
    const double dt = std::min(proposedDt(), maxDt);
    const auto y = integrand();
    const double taken = impl_->integrator.step(
        y, dt, ratesCurrent_, [this] { evaluate(); }, [this] { wrapPositions(); });
    time_ += taken;
    ++steps_;
    ratesCurrent_ = impl_->integrator.ratesCurrentAfterStep();
    checkFinite();
    return taken;
}

template <int Dim, class Real>
void Simulation<Dim, Real>::checkFinite() const {
    const auto& p = particles_;
    for (const auto& name : p.fieldNames()) {
        const int comps = componentCount(p.kind(name), Dim);
        for (int c = 0; c < comps; ++c) {
            const auto values = p.component(name, c);
            for (std::size_t i = 0; i < values.size(); ++i)
                if (!std::isfinite(values[i]))
                    throw InvalidState("step " + std::to_string(steps_) + " (t = " + std::to_string(time_) +
                                       "): particle id " + std::to_string(p.ids()[i]) + " has a non-finite " + name +
                                       "; the time step may be too large (try time_step.mode = \"adaptive\" or a "
                                       "smaller dt) or the initial state inconsistent");
        }
    }
}

template <int Dim, class Real>
std::size_t Simulation<Dim, Real>::memoryBytes() const {
    return particles_.memoryBytes() + impl_->list.indices.capacity() * sizeof(std::uint32_t) +
           impl_->list.offsets.capacity() * sizeof(std::size_t) + impl_->radius.capacity() * sizeof(Real);
}

template <int Dim, class Real>
std::size_t Simulation<Dim, Real>::pairCount() const {
    return impl_->list.pairCount();
}

template <int Dim, class Real>
Totals Simulation<Dim, Real>::totals() const {
    Totals t;
    const auto& p = particles_;
    const Real* m = p.data(field::mass);
    const auto v = p.vector(field::velocity);
    const Real* e = p.hasField(field::internal_energy) ? p.data(field::internal_energy) : nullptr;
    for (std::size_t i = 0; i < p.size(); ++i) {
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

template class Simulation<1, double>;
template class Simulation<2, double>;
template class Simulation<3, double>;

} // namespace sph
