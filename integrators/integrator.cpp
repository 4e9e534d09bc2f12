#include "integrators/integrator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "core/error.hpp"
#include "core/parallel.hpp"

namespace sph {

IntegratorType parseIntegratorType(std::string_view name) {
    for (int k = 0; k < 5; ++k)
        if (kIntegratorNames[k] == name) return static_cast<IntegratorType>(k);
    std::string allowed;
    for (auto n : kIntegratorNames)
        allowed += (allowed.empty() ? "" : ", ") + std::string(n);
    throw std::invalid_argument("unknown integrator '" + std::string(name) + "' (allowed: " + allowed + ")");
}

template <class Real>
int Integrator<Real>::evaluationsPerStep() const {
    switch (type_) {
    case IntegratorType::LeapFrog:
    case IntegratorType::VelocityVerlet:
        return 1;
    case IntegratorType::PredictorCorrector:
        return 2;
    case IntegratorType::RK4:
        return 4;
    case IntegratorType::AdaptiveRK:
        return 3;
    }
    return 1;
}

template <class Real>
bool Integrator<Real>::ratesCurrentAfterStep() const {
    // Verlet's closing kick leaves rates evaluated at the new positions with values predicted to n+1 (second-order
    // accurate, so reusing them for the next first kick keeps the order); leap-frog re-predicts anyway;
    // Bogacki-Shampine is FSAL.
    return type_ == IntegratorType::VelocityVerlet || type_ == IntegratorType::AdaptiveRK;
}

template <class Real>
std::vector<IntegratedArray<Real>> Integrator<Real>::all(const Integrand<Real>& y) const {
    std::vector<IntegratedArray<Real>> a = y.positions;
    a.insert(a.end(), y.others.begin(), y.others.end());
    return a;
}

template <class Real>
void Integrator<Real>::ensureScratch(const Integrand<Real>& y, std::size_t copies) {
    const std::size_t arrays = y.positions.size() + y.others.size();
    if (scratch_.size() < copies) scratch_.resize(copies);
    for (auto& c : scratch_) {
        c.resize(arrays);
        for (auto& b : c)
            b.resize(y.n);
    }
}

namespace {

// Below this many values an array update is cheaper on one thread than the fork and join of a parallel region
// (a few microseconds, and far more when the machine is oversubscribed). Element-wise: the result is the same.
constexpr std::int64_t kParallelFrom = 32768;

// Below kParallelFrom (or on one thread) no region is entered at all: it would cost its fork and join anyway.
template <class Real>
void axpy(std::size_t n, Real* __restrict y, const Real* __restrict x, Real a) {
    const auto m = static_cast<std::int64_t>(n);
    if (m < kParallelFrom || oneThreadHere()) {
        for (std::int64_t i = 0; i < m; ++i)
            y[i] += a * x[i];
        return;
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < m; ++i)
        y[i] += a * x[i];
}

template <class Real>
void copy(std::size_t n, Real* __restrict dst, const Real* __restrict src) {
    const auto m = static_cast<std::int64_t>(n);
    if (m < kParallelFrom || oneThreadHere()) {
        for (std::int64_t i = 0; i < m; ++i)
            dst[i] = src[i];
        return;
    }
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < m; ++i)
        dst[i] = src[i];
}

/// value += dt (rate + extra + dt/2 kick): the drift of a position component with its XSPH or shifting correction and
/// its transport-velocity kick, when there are.
template <class Real>
void advance(std::size_t n, const IntegratedArray<Real>& y, Real dt) {
    axpy(n, y.value, y.rate, dt);
    if (y.extra) axpy(n, y.value, y.extra, dt);
    if (y.kick) axpy(n, y.value, y.kick, Real(0.5) * dt * dt);
}

/// dst = rate + extra + dt/2 kick.
template <class Real>
void copyRate(std::size_t n, Real* __restrict dst, const IntegratedArray<Real>& y, Real dt) {
    copy(n, dst, y.rate);
    if (y.extra) axpy(n, dst, y.extra, Real(1));
    if (y.kick) axpy(n, dst, y.kick, Real(0.5) * dt);
}

} // namespace

template <class Real>
double Integrator<Real>::step(const Integrand<Real>& y, double dtIn, bool ratesCurrent, const Evaluate& evaluate,
                              const Wrap& wrap) {
    const std::size_t n = y.n;
    const Real dt = static_cast<Real>(dtIn);
    const Real half = Real(0.5) * dt;
    auto ensureRates = [&] {
        if (!ratesCurrent) evaluate();
        ratesCurrent = true;
    };
    switch (type_) {
    case IntegratorType::VelocityVerlet: {
        // Kick-drift-kick. The rates of an SPH gas depend on velocity and energy (viscosity, pdV work), so the
        // force evaluation at x(n+1) uses the values predicted to n+1, u* = u(n+1/2) + dt/2 du(n); evaluating at
        // the half-kicked values instead would make the scheme first order (the convergence test shows it).
        ensureRates();
        ensureScratch(y, 1);
        for (std::size_t k = 0; k < y.others.size(); ++k) {
            axpy(n, y.others[k].value, y.others[k].rate, half); // kick: u(n+1/2)
            copy(n, scratch_[0][k].data(), y.others[k].value);
        }
        for (const auto& a : y.positions)
            advance(n, a, dt); // drift with v(n+1/2)
        wrap();
        for (const auto& a : y.others)
            axpy(n, a.value, a.rate, half); // predict u*(n+1)
        evaluate();
        for (std::size_t k = 0; k < y.others.size(); ++k) {
            copy(n, y.others[k].value, scratch_[0][k].data());
            axpy(n, y.others[k].value, y.others[k].rate, half); // kick: u(n+1)
        }
        suggested_ = dtIn;
        return dtIn;
    }
    case IntegratorType::LeapFrog: {
        // Liu & Liu: the non-position values live at half steps. From the second step on, predict them to the full
        // step for the force evaluation: u(n) ~ u(n-1/2) + dt/2 du(n-1), then u(n+1/2) = u(n-1/2) + dt du(n).
        if (!started_) {
            ensureRates();
            for (const auto& a : y.others)
                axpy(n, a.value, a.rate, half);
            started_ = true;
        } else {
            ensureScratch(y, 1);
            for (std::size_t k = 0; k < y.others.size(); ++k) {
                copy(n, scratch_[0][k].data(), y.others[k].value);
                axpy(n, y.others[k].value, y.others[k].rate, half);
            }
            evaluate();
            for (std::size_t k = 0; k < y.others.size(); ++k) {
                copy(n, y.others[k].value, scratch_[0][k].data());
                axpy(n, y.others[k].value, y.others[k].rate, dt);
            }
        }
        for (const auto& a : y.positions)
            advance(n, a, dt);
        wrap();
        suggested_ = dtIn;
        return dtIn;
    }
    default:
        return explicitRungeKutta(y, dtIn, ratesCurrent, evaluate, wrap);
    }
}

namespace {

/// Butcher tableaux of the explicit Runge-Kutta schemes; bErr (if any) is b - b_embedded.
struct Tableau {
    int stages;
    double a[4][4];
    double b[4];
    double bErr[4];
    int order; // of the error estimate + 1, for the step-size exponent
    bool embedded;
};

// Monaghan (1989) predictor-corrector = explicit midpoint: y(n+1/2) predicted, y(n+1) = y(n) + dt f(y(n+1/2)).
constexpr Tableau kMidpoint{2, {{0}, {0.5}}, {0, 1}, {0}, 2, false};
constexpr Tableau kRK4{4, {{0}, {0.5}, {0, 0.5}, {0, 0, 1}}, {1.0 / 6, 1.0 / 3, 1.0 / 3, 1.0 / 6}, {0}, 4, false};
// Bogacki & Shampine (1989): third-order solution, second-order embedded; the last stage is f(y(n+1)) (FSAL).
constexpr Tableau kBS32{4,
                        {{0}, {0.5}, {0, 0.75}, {2.0 / 9, 1.0 / 3, 4.0 / 9}},
                        {2.0 / 9, 1.0 / 3, 4.0 / 9, 0},
                        {2.0 / 9 - 7.0 / 24, 1.0 / 3 - 0.25, 4.0 / 9 - 1.0 / 3, -0.125},
                        3,
                        true};

} // namespace

template <class Real>
double Integrator<Real>::explicitRungeKutta(const Integrand<Real>& y, double dtIn, bool ratesCurrent,
                                            const Evaluate& evaluate, const Wrap& wrap) {
    const Tableau& T = type_ == IntegratorType::PredictorCorrector ? kMidpoint
                       : type_ == IntegratorType::RK4              ? kRK4
                                                                   : kBS32;
    const auto arrays = all(y);
    const std::size_t n = y.n, na = arrays.size();
    // scratch_[0] = y(n); scratch_[1 + s] = stage rates k_s
    ensureScratch(y, 1 + static_cast<std::size_t>(T.stages));
    for (std::size_t a = 0; a < na; ++a)
        copy(n, scratch_[0][a].data(), arrays[a].value);
    double dt = (T.embedded && suggested_ > 0) ? std::min(dtIn, suggested_) : dtIn;
    for (int attempt = 0;; ++attempt) {
        for (int s = 0; s < T.stages; ++s) {
            if (s > 0) {
                for (std::size_t a = 0; a < na; ++a) {
                    copy(n, arrays[a].value, scratch_[0][a].data());
                    for (int k = 0; k < s; ++k)
                        if (T.a[s][k] != 0) axpy(n, arrays[a].value, scratch_[1 + k][a].data(), Real(dt * T.a[s][k]));
                }
                wrap();
                evaluate();
            } else if (!ratesCurrent) {
                evaluate();
                ratesCurrent = true;
            }
            // The rate of a position component is the velocity of this stage: copy before values change again.
            for (std::size_t a = 0; a < na; ++a)
                copyRate(n, scratch_[1 + s][a].data(), arrays[a], Real(dt));
        }
        for (std::size_t a = 0; a < na; ++a) {
            copy(n, arrays[a].value, scratch_[0][a].data());
            for (int k = 0; k < T.stages; ++k)
                if (T.b[k] != 0) axpy(n, arrays[a].value, scratch_[1 + k][a].data(), Real(dt * T.b[k]));
        }
        wrap();
        if (!T.embedded) {
            suggested_ = dt;
            return dt;
        }
        // Error estimate: max over every value of |dt sum (b - b*) k| / (atol + rtol max(|y0|, |y1|)).
        double err = 0;
        for (std::size_t a = 0; a < na; ++a) {
            const Real* y0 = scratch_[0][a].data();
            const Real* y1 = arrays[a].value;
#pragma omp parallel for reduction(max : err) schedule(static)
            for (std::int64_t i = 0; i < static_cast<std::int64_t>(n); ++i) {
                if (y.skip && y.skip[i]) continue;
                double e = 0;
                for (int k = 0; k < T.stages; ++k)
                    e += T.bErr[k] * double(scratch_[1 + static_cast<std::size_t>(k)][a][i]);
                const double scale =
                    adaptive_.atol + adaptive_.rtol * std::max(std::abs(double(y0[i])), std::abs(double(y1[i])));
                err = std::max(err, std::abs(dt * e) / scale);
            }
        }
        if (reduce_) err = reduce_(err);
        const double factor = err > 0 ? 0.9 * std::pow(err, -1.0 / T.order) : 5.0;
        if (err <= 1) {
            // FSAL: the last stage was evaluated at exactly these values (a[3][k] == b[k], same operations), so the
            // rate arrays are current for the next step.
            suggested_ = dt * std::clamp(factor, 0.2, 5.0);
            return dt;
        }
        ++rejected_;
        for (std::size_t a = 0; a < na; ++a)
            copy(n, arrays[a].value, scratch_[0][a].data());
        wrap();
        evaluate(); // rates (and derived fields such as density) of y(n) again
        if (attempt >= 30)
            throw InvalidState("adaptive_rk: the step was rejected 30 times in a row (dt = " + std::to_string(dt) +
                               ", error estimate " + std::to_string(err) +
                               " x the tolerance); the state is restored "
                               "to the start of the step. Loosen integrator.rtol / atol or check the scene");
        dt *= std::clamp(factor, 0.2, 0.9);
    }
}

template class Integrator<double>;
template class Integrator<float>;

} // namespace sph
