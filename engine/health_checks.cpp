/// @file
/// @brief The simulation's health checks (SimulationSetup::health, HealthChecks): the scan after every step (finite
/// values, energies, the fastest particle, the stable-step estimate), the checks of positions, energy jumps and
/// neighbour counts, and the messages that name the particle, the bound and the likely cause.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <type_traits>
#include <vector>

#include "core/parallel.hpp"
#include "core/text.hpp"
#include "engine/simulation.hpp"
#include "engine/simulation_impl.hpp"

namespace sph {
namespace {

// The health checks' O(N) loops run in parallel from this many particles on (below it a team costs more than the loop).
constexpr std::int64_t kParallelChecks = 4096;

// Whether x[lo, hi) holds only finite values: a value is not finite when its exponent bits are all set, so adding one
// to the exponent field carries into the sign bit exactly then; the OR of these sums has its sign bit set iff some
// value is not finite. (Integer operations in a form GCC 12 vectorises; a loop of std::isfinite it does not.)
template <class Real>
bool allFinite(const Real* __restrict x, std::size_t lo, std::size_t hi) {
    using U = std::conditional_t<sizeof(Real) == 8, std::uint64_t, std::uint32_t>;
    constexpr int mantissa = std::numeric_limits<Real>::digits - 1;
    constexpr U exponent = U(~U(0)) >> 1 & ~((U(1) << mantissa) - 1), one = U(1) << mantissa;
    U any = 0;
    for (std::size_t i = lo; i < hi; ++i) {
        U bits;
        std::memcpy(&bits, x + i, sizeof bits);
        any |= (bits & exponent) + one;
    }
    return (any >> (8 * sizeof(U) - 1)) == 0;
}

// For the particles [begin, end): v2 = |v|^2 and, where `limit`, dt and kind = the particle's own stable step, the
// smallest of the time-step policy's limits (integrators/time_step.hpp; the same expressions in the same order) with
// the first kind on ties (1 CFL, 2 force, 3 viscous), else infinity and 0; written to out[i - begin]. Without an
// acceleration field no force limit, without a sound speed the speed alone, the viscous limit only where `viscous`.
// Written without branches: it vectorises.
template <int Dim, class Real, bool HasA, bool HasC>
void speedsAndLimits(std::size_t begin, std::size_t end, bool limit, const TimeStepPolicy& ts, double mu, bool viscous,
                     const std::array<const Real*, Dim>& v, const std::array<const Real*, Dim>& a,
                     const Real* __restrict h, const Real* __restrict c, const Real* __restrict rho,
                     double* __restrict v2Out, double* __restrict dtOut, double* __restrict kindOut) {
    const double inf = std::numeric_limits<double>::infinity();
    for (std::size_t i = begin; i < end; ++i) {
        double v2 = 0, a2 = 0;
        for (int d = 0; d < Dim; ++d) {
            v2 += double(v[d][i]) * v[d][i];
            if constexpr (HasA) a2 += double(a[d][i]) * a[d][i];
        }
        const double hi = h[i];
        const double speed = (HasC ? double(c[i]) : 0.0) + std::sqrt(v2);
        const double cfl = ts.cfl * hi / speed, force = ts.force * std::sqrt(hi / std::sqrt(a2));
        const double visc = ts.viscous * double(rho[i]) * hi * hi / mu;
        double best = inf, kind = 0;
        const bool byCfl = limit & (speed > 0) & (cfl < best);
        best = byCfl ? cfl : best, kind = byCfl ? 1 : kind;
        const bool byForce = limit & (a2 > 0) & (force < best);
        best = byForce ? force : best, kind = byForce ? 2 : kind;
        const bool byViscosity = limit & viscous & (visc < best);
        best = byViscosity ? visc : best, kind = byViscosity ? 3 : kind;
        v2Out[i - begin] = v2;
        dtOut[i - begin] = best;
        kindOut[i - begin] = kind;
    }
}

} // namespace

void HealthChecks::validate() const {
    if (!(energyJump >= 0))
        throw InvalidArgument("health.energy_jump = " + formatNumber(energyJump) + ": must be >= 0 (0 = off)");
    if (!(dtCollapse >= 0 && dtCollapse < 1))
        throw InvalidArgument("health.dt_collapse = " + formatNumber(dtCollapse) + ": must be in [0, 1) (0 = off)");
    if (!(neighbourExplosion == 0 || neighbourExplosion > 1))
        throw InvalidArgument("health.neighbour_explosion = " + formatNumber(neighbourExplosion) +
                              ": must be > 1 (0 = off)");
    if (!(neighbourCollapse >= 0 && neighbourCollapse < 1))
        throw InvalidArgument("health.neighbour_collapse = " + formatNumber(neighbourCollapse) +
                              ": must be in [0, 1) (0 = off)");
}

// The stable-step estimate is needed every step in adaptive mode; with a fixed step it only explains a failure, so it
// is refreshed every 16 steps (its cost, two square roots and a division per particle, is then negligible).
template <int Dim, class Real>
bool Simulation<Dim, Real>::limitDue() const {
    return setup_.timestep.mode == TimeStepMode::Adaptive || steps_ % 16 == 0;
}

// One pass over the particles after each step (the memory traffic of the finiteness check alone): the lowest particle
// with a non-finite value in any field, the energies (as totals()), the fastest particle, and when asked the time-step
// policy's limits over the moving particles (fixed boundary particles do not limit the step). Per-thread partials are
// combined in thread order, minima and maxima with ties to the lowest index: the result does not depend on scheduling.
template <int Dim, class Real>
typename Simulation<Dim, Real>::Scan Simulation<Dim, Real>::scan(bool withLimit) const {
    const auto& p = particles_;
    const auto& ts = setup_.timestep;
    const std::size_t n = p.size(), moving = n - setup_.boundaryCount;
    std::vector<const Real*> columns;
    for (const auto& name : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(name), Dim); ++c)
            columns.push_back(p.data(name, c));
    const std::size_t ncol = columns.size();
    const Real* m = p.data(field::mass);
    const Real* h = p.data(field::smoothing_length);
    const auto v = p.vector(field::velocity);
    const Real* c = p.hasField(field::sound_speed) ? p.data(field::sound_speed) : nullptr;
    const Real* e = p.hasField(field::internal_energy) ? p.data(field::internal_energy) : nullptr;
    const Real* rho = p.hasField(field::density) ? p.data(field::density) : nullptr;
    const bool hasA = p.hasField(field::acceleration);
    std::array<const Real*, Dim> a{};
    if (hasA) a = p.vector(field::acceleration);
    const double mu = impl_->viscosity;
    const std::uint8_t* halo = impl_->haloMarks.empty() ? nullptr : impl_->haloMarks.data();
    constexpr std::size_t none = std::numeric_limits<std::size_t>::max();
    struct Partial {
        double kinetic = 0, internal = 0, acoustic = 0, v2max = -1, dt = std::numeric_limits<double>::infinity();
        std::size_t bad = none, fastest = none, limiting = none;
        int kind = 0;
    };
    const int threads = omp_get_max_threads();
    const bool parallel = static_cast<std::int64_t>(n) >= kParallelChecks;
    std::vector<Partial> parts(static_cast<std::size_t>(threads));
    // Two loops: the finiteness of every column, block by block (vectorised); then the sums and extrema in index order
    // under the static schedule of one loop over the particles (so the same partition and the same bits as that loop),
    // each thread filling the squared speeds and stable steps of its next kLazy particles at a time (vectorised) as
    // it reaches them: its iterations are contiguous and increasing.
    const auto nn = static_cast<std::int64_t>(n);
    constexpr std::int64_t kBlock = 2048;
    constexpr std::size_t kLazy = 256;
    const bool viscous = mu > 0 && rho;
    const Real* rhoOrH = rho ? rho : h; // (read only where viscous)
    auto limits = [&](std::size_t begin, std::size_t end, bool limit, double* v2, double* dt, double* kind) {
        if (hasA && c)
            speedsAndLimits<Dim, Real, true, true>(begin, end, limit, ts, mu, viscous, v, a, h, c, rhoOrH, v2, dt,
                                                   kind);
        else if (hasA)
            speedsAndLimits<Dim, Real, true, false>(begin, end, limit, ts, mu, viscous, v, a, h, h, rhoOrH, v2, dt,
                                                    kind);
        else if (c)
            speedsAndLimits<Dim, Real, false, true>(begin, end, limit, ts, mu, viscous, v, a, h, c, rhoOrH, v2, dt,
                                                    kind);
        else
            speedsAndLimits<Dim, Real, false, false>(begin, end, limit, ts, mu, viscous, v, a, h, h, rhoOrH, v2, dt,
                                                     kind);
    };
    parallelRegion(
        [&] {
            Partial q;
#pragma omp for schedule(static)
            for (std::int64_t b = 0; b < (nn + kBlock - 1) / kBlock; ++b) {
                const auto lo = static_cast<std::size_t>(b * kBlock);
                const auto hi = static_cast<std::size_t>(std::min(nn, (b + 1) * kBlock));
                if (q.bad != none) continue; // an earlier block of this thread has its lowest
                for (std::size_t f = 0; f < ncol; ++f)
                    if (!allFinite(columns[f], lo, hi))
                        for (std::size_t i = lo; i < hi; ++i)
                            if (!std::isfinite(columns[f][i]) && !(halo && halo[i])) {
                                q.bad = std::min(q.bad, i);
                                break;
                            }
            }
            double V2[kLazy], DT[kLazy], KIND[kLazy];
            std::size_t base = 0, top = 0; // the particles [base, top) whose limits are at hand
#pragma omp for schedule(static)
            for (std::int64_t ii = 0; ii < nn; ++ii) {
                const auto i = static_cast<std::size_t>(ii);
                if (i >= top) {
                    base = i;
                    top = std::min(n, i + kLazy);
                    // Moving particles limit the step; fixed boundary particles do not.
                    const std::size_t mid = std::clamp(moving, base, top);
                    limits(base, mid, withLimit, V2, DT, KIND);
                    limits(mid, top, false, V2 + (mid - base), DT + (mid - base), KIND + (mid - base));
                }
                const std::size_t k = i - base;
                if (halo && halo[i]) continue; // a halo particle's own rows are incomplete (replaceDomain)
                q.kinetic += 0.5 * double(m[i]) * V2[k];
                if (e) q.internal += double(m[i]) * e[i];
                if (c) q.acoustic += 0.5 * double(m[i]) * double(c[i]) * c[i];
                if (V2[k] > q.v2max) q.v2max = V2[k], q.fastest = i;
                if (DT[k] < q.dt) q.dt = DT[k], q.limiting = i, q.kind = static_cast<int>(KIND[k]);
            }
            parts[static_cast<std::size_t>(omp_get_thread_num())] = q;
        },
        parallel);
    Scan s;
    double kinetic = 0, internal = 0, acoustic = 0, v2max = -1;
    std::size_t bad = none, fastest = none, limiting = none;
    int kind = 0;
    for (const Partial& q : parts) { // static schedule: thread k holds a lower index range than thread k + 1
        kinetic += q.kinetic, internal += q.internal, acoustic += q.acoustic;
        if (bad == none) bad = q.bad;
        if (q.v2max > v2max) v2max = q.v2max, fastest = q.fastest;
        if (q.dt < s.limit.dt) s.limit.dt = q.dt, limiting = q.limiting, kind = q.kind;
    }
    s.energy = kinetic + internal;
    s.scale = kinetic + std::abs(internal) + acoustic;
    s.vmax = std::sqrt(std::max(v2max, 0.0));
    s.nonFinite = bad == none ? -1 : static_cast<std::int64_t>(bad);
    if (fastest != none) s.fastestId = p.ids()[fastest];
    if (withLimit) s.limit.step = steps_;
    if (limiting != none) s.limit.id = p.ids()[limiting];
    s.limit.kind = kind == 1 ? "CFL" : kind == 2 ? "force" : kind == 3 ? "viscous" : "";
    return s;
}

template <int Dim, class Real>
std::string Simulation<Dim, Real>::at() const {
    return "step " + std::to_string(steps_) + " (t = " + formatNumber(time_) + ")";
}

// What most likely broke the run: the step taken against the policy's stable-step estimate (CFL, force, viscous
// limits with the policy's factors) of the initial state and the latest one before the failing step. The factors
// (C_cfl = 0.3 by default) leave a margin: a step up to 2x the estimate is usually still stable.
template <int Dim, class Real>
std::string Simulation<Dim, Real>::likelyCause() const {
    if (!(stepDt_ > 0)) return "the initial state is inconsistent (check the particles' fields and the passes)";
    const StepLimit& first = firstLimit_;
    const StepLimit& now = stepLimit_;
    const bool hasFirst = first.id >= 0, hasNow = now.id >= 0 && now.step > 0;
    if (!hasFirst && !hasNow) return "no stable-step estimate could be formed (no particle moves or has a sound speed)";
    const double r0 = hasFirst ? stepDt_ / first.dt : 0, r1 = hasNow ? stepDt_ / now.dt : 0;
    auto limit = [](const StepLimit& l) {
        return formatNumber(l.dt) + " (the " + l.kind + " limit of particle id " + std::to_string(l.id) + ")";
    };
    const std::string when = now.step == steps_ ? "at the start of this step" : "at step " + std::to_string(now.step);
    const std::string estimates =
        (hasFirst ? formatNumber(r0, 2) + "x the stable-step estimate of the initial state, " + limit(first) : "") +
        (hasFirst && hasNow ? ", and " : "") +
        (hasNow ? formatNumber(r1, 2) + "x " + (hasFirst ? "that " : "the stable-step estimate ") + when + ", " +
                      limit(now)
                : "");
    // An adaptive step follows the current estimate; only dt_min can hold it above.
    const bool adaptive = setup_.timestep.mode == TimeStepMode::Adaptive;
    const std::string dt = "the time step dt = " + formatNumber(stepDt_) + " is " + estimates;
    if ((adaptive ? r1 : std::max(r0, r1)) > 2)
        return dt + (adaptive ? ": time_step.dt_min holds it there; lower time_step.dt_min"
                              : ": lower time_step.dt or use time_step.mode = \"adaptive\"");
    return dt + "; within the 2x margin of the policy's safety factors that is not the likely cause: check the initial "
                "state (overlapping particles, a discontinuity without artificial viscosity), the boundaries, and the "
                "kernel and density form (docs/stability.md)";
}

template <int Dim, class Real>
std::string Simulation<Dim, Real>::describeParticle(std::int64_t id) const {
    const auto& p = particles_;
    const auto ids = p.ids();
    const auto it = std::find(ids.begin(), ids.end(), id);
    if (it == ids.end()) return "";
    const auto i = static_cast<std::size_t>(it - ids.begin());
    double v2 = 0, a2 = 0;
    const bool hasA = p.hasField(field::acceleration);
    for (int d = 0; d < Dim; ++d) {
        v2 += double(p.data(field::velocity, d)[i]) * p.data(field::velocity, d)[i];
        if (hasA) a2 += double(p.data(field::acceleration, d)[i]) * p.data(field::acceleration, d)[i];
    }
    std::string s =
        " (h = " + formatNumber(p.data(field::smoothing_length)[i]) + ", |v| = " + formatNumber(std::sqrt(v2));
    if (p.hasField(field::sound_speed)) s += ", c = " + formatNumber(p.data(field::sound_speed)[i]);
    if (hasA) s += ", |a| = " + formatNumber(std::sqrt(a2));
    return s + ")";
}

// After the neighbour search rejected the positions: finite positions and smoothing lengths, and particles inside the
// box on its bounded non-periodic axes. Throws naming the lowest offending particle (the one the search names too);
// returns if there is none (the search failed for another reason).
template <int Dim, class Real>
void Simulation<Dim, Real>::checkPositions() const {
    const auto& p = particles_;
    const auto& box = setup_.box;
    const Real* h = p.data(field::smoothing_length);
    const auto x = p.positions();
    for (std::size_t i = 0; i < p.size(); ++i) {
        const std::string who = "during step " + std::to_string(steps_ + 1) + " (from t = " + formatNumber(time_) +
                                "): particle id " + std::to_string(p.ids()[i]);
        if (!(h[i] > 0 && std::isfinite(h[i])))
            throw HealthCheckFailed(std::isfinite(h[i]) ? HealthCheckFailed::Cause::Other
                                                        : HealthCheckFailed::Cause::NonFinite,
                                    who + " has smoothing_length " + formatNumber(h[i]) +
                                        " (it must be positive and finite); " + likelyCause());
        for (int d = 0; d < Dim; ++d) {
            const Real xd = x[d][i];
            if (!std::isfinite(xd))
                throw HealthCheckFailed(HealthCheckFailed::Cause::NonFinite, who + " has a non-finite position (axis " +
                                                                                 std::to_string(d) + "); " +
                                                                                 likelyCause());
            if (!box.periodic[d] && box.bounded(d) && !(xd >= box.lo[d] && xd <= box.hi[d]))
                throw HealthCheckFailed(HealthCheckFailed::Cause::Domain,
                                        who + " left the domain: position[" + std::to_string(d) + "] = " +
                                            formatNumber(xd) + " is outside [" + formatNumber(box.lo[d]) + ", " +
                                            formatNumber(box.hi[d]) + "] (a non-periodic axis); " + likelyCause() +
                                            ". (If particles may leave, enlarge [domain] or make the axis open)");
        }
    }
}

template <int Dim, class Real>
void Simulation<Dim, Real>::checkEnergy(const Scan& before, const Scan& after) const {
    const double bound = setup_.health.energyJump;
    if (!(bound > 0) || !(before.scale > 0)) return;
    const double jump = std::abs(after.energy - before.energy) / before.scale;
    if (!(jump > bound)) return;
    throw HealthCheckFailed(HealthCheckFailed::Cause::EnergyJump,
                            at() + ": the total energy (kinetic + internal) jumped from " +
                                formatNumber(before.energy) + " to " + formatNumber(after.energy) + " in one step, " +
                                formatNumber(jump, 2) + " of the energy scale " + formatNumber(before.scale) +
                                " (bound health.energy_jump = " + formatNumber(bound) +
                                "); the fastest particle is id " + std::to_string(after.fastestId) +
                                describeParticle(after.fastestId) + "; " + likelyCause());
}

template <int Dim, class Real>
double Simulation<Dim, Real>::meanNeighbours() const {
    const std::size_t moving = particles_.size() - setup_.boundaryCount;
    const auto& list = impl_->list;
    if (moving == 0 || list.particleCount() != particles_.size()) return 0;
    if (impl_->haloMarks.empty())
        return double(list.offsets[moving] - list.offsets[0]) / double(moving); // rows are contiguous
    std::size_t pairs = 0, owned = 0;
    for (std::size_t i = 0; i < moving; ++i)
        if (!impl_->haloMarks[i]) pairs += list.count(i), ++owned;
    return owned ? double(pairs) / double(owned) : 0;
}

// The neighbour list of the last evaluation against the initial mean count (HealthChecks::neighbourExplosion,
// neighbourCollapse).
template <int Dim, class Real>
void Simulation<Dim, Real>::checkNeighbours() const {
    const auto& health = setup_.health;
    const auto& list = impl_->list;
    const std::size_t moving = particles_.size() - setup_.boundaryCount;
    if (!(initialNeighbours_ > 0) || list.particleCount() != particles_.size()) return;
    if (health.neighbourExplosion > 0) {
        const double bound = health.neighbourExplosion * initialNeighbours_;
        for (std::size_t i = 0; i < moving; ++i) {
            if (!(double(list.count(i)) > bound) || (!impl_->haloMarks.empty() && impl_->haloMarks[i])) continue;
            const std::int64_t id = particles_.ids()[i];
            throw HealthCheckFailed(
                HealthCheckFailed::Cause::NeighbourCount,
                at() + ": particle id " + std::to_string(id) + describeParticle(id) + " has " +
                    std::to_string(list.count(i)) + " neighbours, " +
                    formatNumber(double(list.count(i)) / initialNeighbours_, 3) + "x the initial mean " +
                    formatNumber(initialNeighbours_, 4) +
                    " (bound health.neighbour_explosion = " + formatNumber(health.neighbourExplosion) +
                    "): particles are piling up there (a pairing or compression blow-up) or its smoothing length ran "
                    "away; " +
                    likelyCause());
        }
    }
    if (health.neighbourCollapse > 0) {
        const double mean = meanNeighbours();
        if (mean < health.neighbourCollapse * initialNeighbours_)
            throw HealthCheckFailed(
                HealthCheckFailed::Cause::NeighbourCount,
                at() + ": the mean neighbour count fell to " + formatNumber(mean, 4) + ", " +
                    formatNumber(mean / initialNeighbours_, 3) + " of the initial " +
                    formatNumber(initialNeighbours_, 4) +
                    " (bound health.neighbour_collapse = " + formatNumber(health.neighbourCollapse) +
                    "): the smoothing lengths are shrinking away or the particles flying apart (check the "
                    "smoothing_length pass and the boundaries); " +
                    likelyCause());
    }
}

template <int Dim, class Real>
void Simulation<Dim, Real>::throwNonFinite(std::size_t i) const {
    const auto& p = particles_;
    for (const auto& name : p.fieldNames()) {
        const int comps = componentCount(p.kind(name), Dim);
        for (int c = 0; c < comps; ++c) {
            const Real value = p.data(name, c)[i];
            if (std::isfinite(value)) continue;
            throw HealthCheckFailed(HealthCheckFailed::Cause::NonFinite,
                                    at() + ": particle id " + std::to_string(p.ids()[i]) + " has a non-finite " + name +
                                        (comps > 1 ? "[" + std::to_string(c) + "]" : "") + " (" + formatNumber(value) +
                                        "); " + likelyCause());
        }
    }
    throw HealthCheckFailed(HealthCheckFailed::Cause::NonFinite,
                            at() + ": particle " + std::to_string(i) + " has a non-finite value; " + likelyCause());
}

template <int Dim, class Real>
void Simulation<Dim, Real>::checkFinite() const {
    const Scan s = scan(false);
    if (s.nonFinite >= 0) throwNonFinite(static_cast<std::size_t>(s.nonFinite));
}

// The members above, for the dimensions Simulation is built for (simulation.cpp instantiates the class itself).
#define SPH_HEALTH_MEMBERS(D)                                                                                          \
    template bool Simulation<D, double>::limitDue() const;                                                             \
    template Simulation<D, double>::Scan Simulation<D, double>::scan(bool) const;                                      \
    template std::string Simulation<D, double>::at() const;                                                            \
    template std::string Simulation<D, double>::likelyCause() const;                                                   \
    template std::string Simulation<D, double>::describeParticle(std::int64_t) const;                                  \
    template void Simulation<D, double>::checkPositions() const;                                                       \
    template void Simulation<D, double>::checkEnergy(const Scan&, const Scan&) const;                                  \
    template double Simulation<D, double>::meanNeighbours() const;                                                     \
    template void Simulation<D, double>::checkNeighbours() const;                                                      \
    template void Simulation<D, double>::throwNonFinite(std::size_t) const;                                            \
    template void Simulation<D, double>::checkFinite() const;
SPH_HEALTH_MEMBERS(1)
SPH_HEALTH_MEMBERS(2)
SPH_HEALTH_MEMBERS(3)
#undef SPH_HEALTH_MEMBERS

} // namespace sph
