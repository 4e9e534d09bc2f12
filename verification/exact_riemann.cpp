/// @file exact_riemann.cpp
/// Exact Riemann solver for the ideal-gas Euler equations, after Toro (3rd ed., 2009), chapter 4.
/// Equation numbers below refer to that book.
#include "verification/exact_riemann.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace sph {
namespace {

// Relative change in p* between Newton iterates at which the iteration stops (Toro's CHA, eq. 4.45).
constexpr double kRelTol = 1e-12;
constexpr int kMaxNewton = 100;
constexpr int kMaxBisect = 4000; // enough to halve any bracket of doubles down to adjacent numbers
// |f(p*)| allowed relative to |f_L| + |f_R| + |u_R - u_L| once converged; round-off leaves a few 1e-16.
constexpr double kResidualTol = 1e-10;

std::string describe(const std::string& what, double value, const char* allowed) {
    std::ostringstream os;
    os.precision(17);
    os << "ExactRiemann: " << what << " = " << value << " is invalid; " << allowed;
    return os.str();
}

void checkState(const GasState& s, const std::string& side) {
    if (!(std::isfinite(s.rho) && s.rho > 0.0))
        throw std::invalid_argument(describe(side + " density rho", s.rho, "it must be finite and > 0"));
    if (!std::isfinite(s.u)) throw std::invalid_argument(describe(side + " velocity u", s.u, "it must be finite"));
    if (!(std::isfinite(s.p) && s.p >= 0.0))
        throw std::invalid_argument(describe(side + " pressure p", s.p, "it must be finite and >= 0"));
}

/// Constants of one side, shared by the pressure function and the sampling.
struct Side {
    double rho, p, c;
    double A, B; // A_K = 2/((gamma+1) rho_K), B_K = (gamma-1)/(gamma+1) p_K  (eq. 4.8)
};

/// f_K(p) and its derivative (eqs. 4.6-4.7 and 4.37): shock branch for p > p_K, rarefaction branch otherwise.
struct FK {
    double f, df;
};

FK pressureFunction(double p, const Side& s, double gamma) {
    if (p > s.p) {
        // shock: f_K = (p - p_K) sqrt(A_K / (p + B_K)); two square roots, so that A_K / (p + B_K) cannot overflow
        const double q = std::sqrt(s.A) / std::sqrt(p + s.B);
        return {(p - s.p) * q, q * (1.0 - 0.5 * (p - s.p) / (p + s.B))};
    }
    // rarefaction: f_K = 2 c_K/(gamma-1) [ (p/p_K)^((gamma-1)/(2 gamma)) - 1 ]. Here p <= p_K, so p_K > 0
    // unless p = p_K = 0, where the branch is 0 with an infinite slope.
    if (s.p == 0.0) return {0.0, std::numeric_limits<double>::infinity()};
    const double ratio = p / s.p;
    const double f = 2.0 * s.c / (gamma - 1.0) * (std::pow(ratio, (gamma - 1.0) / (2.0 * gamma)) - 1.0);
    const double df = std::pow(ratio, -(gamma + 1.0) / (2.0 * gamma)) / (s.rho * s.c);
    return {f, df};
}

/// Adaptive initial guess for p* (Toro section 4.3.2, the choice made in his routine GUESSP): the PVRS value
/// (eq. 4.47) when the pressure ratio is small and it lies between p_L and p_R, else the two-rarefaction value
/// (eq. 4.46) when it is below both, else the two-shock value (eq. 4.48).
double initialGuess(const GasState& l, const GasState& r, const Side& sl, const Side& sr, double gamma) {
    constexpr double qUser = 2.0;
    const double du = r.u - l.u;
    const double ppv = std::max(0.0, 0.5 * (l.p + r.p) - 0.125 * du * (l.rho + r.rho) * (sl.c + sr.c));
    const double pMin = std::min(l.p, r.p);
    const double pMax = std::max(l.p, r.p);
    if (pMin > 0.0 && pMax / pMin <= qUser && ppv >= pMin && ppv <= pMax) return ppv;
    if (ppv < pMin) {
        const double z = (gamma - 1.0) / (2.0 * gamma);
        const double num = sl.c + sr.c - 0.5 * (gamma - 1.0) * du;
        const double den = sl.c / std::pow(l.p, z) + sr.c / std::pow(r.p, z);
        return std::pow(num / den, 1.0 / z);
    }
    const double p0 = std::max(ppv, 1e-6 * pMax);
    if (!(p0 > 0.0)) return 0.125 * (l.rho + r.rho) * du * du; // both gases cold: a strong-shock pressure scale
    const double gl = std::sqrt(sl.A) / std::sqrt(p0 + sl.B);
    const double gr = std::sqrt(sr.A) / std::sqrt(p0 + sr.B);
    return (gl * l.p + gr * r.p - du) / (gl + gr);
}

} // namespace

ExactRiemann::ExactRiemann(GasState left, GasState right, double gamma) : left_(left), right_(right), gamma_(gamma) {
    checkState(left, "left");
    checkState(right, "right");
    if (!(std::isfinite(gamma) && gamma > 1.0))
        throw std::invalid_argument(describe("gamma", gamma, "the ratio of specific heats must be finite and > 1"));

    const double gp1 = gamma + 1.0;
    const double gm1 = gamma - 1.0;
    cL_ = std::sqrt(gamma * left.p / left.rho);
    cR_ = std::sqrt(gamma * right.p / right.rho);

    // Pressure positivity condition (eq. 4.40): without it the two rarefactions leave a vacuum between them.
    const double du = right.u - left.u;
    const double duCrit = 2.0 * (cL_ + cR_) / gm1;
    if (!(duCrit > du)) {
        std::ostringstream os;
        os.precision(17);
        os << "ExactRiemann: the initial states generate vacuum: u_R - u_L = " << du
           << " must be < 2 (c_L + c_R)/(gamma - 1) = " << duCrit << " (pressure positivity condition)";
        throw std::domain_error(os.str());
    }

    const Side sl{left.rho, left.p, cL_, 2.0 / (gp1 * left.rho), gm1 / gp1 * left.p};
    const Side sr{right.rho, right.p, cR_, 2.0 / (gp1 * right.rho), gm1 / gp1 * right.p};
    auto f = [&](double p) {
        const FK a = pressureFunction(p, sl, gamma);
        const FK b = pressureFunction(p, sr, gamma);
        return FK{a.f + b.f + du, a.df + b.df};
    };

    // Newton-Raphson on f(p) = 0 (eqs. 4.5, 4.44). f is increasing and concave in p, and f(0) < 0 by the
    // positivity condition, so the root is unique and positive. The iterates are kept inside a bracket
    // [lo, hi] with f(lo) < 0 < f(hi); a step that leaves it is replaced by bisection.
    double lo = 0.0;
    double hi = std::numeric_limits<double>::infinity();
    double p = initialGuess(left, right, sl, sr, gamma);
    if (!(std::isfinite(p) && p > 0.0)) p = std::max({left.p, right.p, std::numeric_limits<double>::min()});
    bool converged = false;
    for (int it = 0; it < kMaxNewton && !converged; ++it) {
        const FK v = f(p);
        if (v.f == 0.0) {
            converged = true;
            break;
        }
        if (v.f < 0.0)
            lo = std::max(lo, p);
        else
            hi = std::min(hi, p);
        double pNew = p - v.f / v.df;
        // A Newton step may land on the bracket end it starts from (a step below round-off: converged), but not
        // beyond it. An infinite slope (p/p_K below ~1e-300 on a rarefaction) gives no step at all.
        const bool newtonOk = std::isfinite(v.df) && pNew > 0.0 && pNew >= lo && pNew <= hi;
        if (!newtonOk) pNew = std::isfinite(hi) ? 0.5 * (lo + hi) : 2.0 * std::max(p, lo);
        converged = newtonOk && 2.0 * std::abs(pNew - p) / (pNew + p) < kRelTol; // eq. 4.45
        p = pNew;
    }
    // Newton has not converged only in extreme cases (a root near the bottom of the double range, where the
    // rarefaction slope overflows): finish by bisection, first doubling hi until f(hi) > 0 if none is known.
    if (!converged && !std::isfinite(hi)) {
        hi = std::max(p, lo);
        for (int it = 0; it < kMaxBisect && f(hi).f < 0.0; ++it) {
            lo = hi;
            hi *= 2.0;
        }
    }
    for (int it = 0; it < kMaxBisect && !converged; ++it) {
        p = 0.5 * (lo + hi);
        if (p <= lo || p >= hi || hi - lo < kRelTol * hi) {
            converged = true;
            break;
        }
        const double v = f(p).f;
        if (v == 0.0)
            converged = true;
        else if (v < 0.0)
            lo = p;
        else
            hi = p;
    }
    if (!converged) throw std::runtime_error("ExactRiemann: the iteration for the star pressure did not converge");

    pStar_ = p;
    const FK fl = pressureFunction(p, sl, gamma);
    const FK fr = pressureFunction(p, sr, gamma);
    uStar_ = 0.5 * (left.u + right.u) + 0.5 * (fr.f - fl.f); // eq. 4.9

    // Close enough to the vacuum condition (most easily for gamma near 1) the true p* lies below the smallest
    // double: the iteration then stops at the bottom of the range with f(p) far from zero. Such states, and star
    // densities that underflow, are reported as (numerical) vacuum below.
    const double residual = fl.f + fr.f + du;
    const double scale = std::abs(fl.f) + std::abs(fr.f) + std::abs(du);
    const bool resolved = p >= std::numeric_limits<double>::min() && std::abs(residual) <= kResidualTol * scale;
    const double g6 = gm1 / gp1;
    if (leftIsShock()) {
        rhoStarL_ = left.rho * (p + g6 * left.p) / (g6 * p + left.p);                // eq. 4.50
        leftHead_ = left.u - std::sqrt((gp1 * p + gm1 * left.p) / (2.0 * left.rho)); // eq. 4.52
        leftTail_ = leftHead_;
    } else {
        rhoStarL_ = left.rho * std::pow(p / left.p, 1.0 / gamma);             // eq. 4.53
        const double cStar = cL_ * std::pow(p / left.p, gm1 / (2.0 * gamma)); // eq. 4.54
        leftHead_ = left.u - cL_;                                             // eq. 4.55
        leftTail_ = uStar_ - cStar;
    }
    if (rightIsShock()) {
        rhoStarR_ = right.rho * (p + g6 * right.p) / (g6 * p + right.p);                 // eq. 4.57
        rightHead_ = right.u + std::sqrt((gp1 * p + gm1 * right.p) / (2.0 * right.rho)); // eq. 4.59
        rightTail_ = rightHead_;
    } else {
        rhoStarR_ = right.rho * std::pow(p / right.p, 1.0 / gamma);            // eq. 4.60
        const double cStar = cR_ * std::pow(p / right.p, gm1 / (2.0 * gamma)); // eq. 4.61
        rightHead_ = right.u + cR_;                                            // eq. 4.62
        rightTail_ = uStar_ + cStar;
    }
    if (!resolved || !std::isnormal(rhoStarL_) || !std::isnormal(rhoStarR_)) {
        std::ostringstream os;
        os.precision(17);
        os << "ExactRiemann: the star state (p* = " << p << ", rho*_L = " << rhoStarL_ << ", rho*_R = " << rhoStarR_
           << ") cannot be resolved in double precision: the initial states are too close to generating vacuum"
           << " (u_R - u_L = " << du << ", critical value 2 (c_L + c_R)/(gamma - 1) = " << duCrit << ")";
        throw std::domain_error(os.str());
    }
}

SampledState ExactRiemann::makeState(double rho, double u, double p) const {
    return {rho, u, p, p / ((gamma_ - 1.0) * rho)};
}

SampledState ExactRiemann::sample(double xi) const {
    if (std::isnan(xi)) throw std::invalid_argument("ExactRiemann::sample: xi is NaN; it must be a number");
    const double gp1 = gamma_ + 1.0;
    const double gm1 = gamma_ - 1.0;
    // Toro section 4.5 (his routine SAMPLE): first the side of the contact, then the side of the nonlinear wave.
    if (xi <= uStar_) {
        if (xi <= leftHead_) return makeState(left_.rho, left_.u, left_.p);
        if (leftIsShock() || xi >= leftTail_) return makeState(rhoStarL_, uStar_, pStar_);
        // inside the left rarefaction fan (eq. 4.56)
        const double base = 2.0 / gp1 + gm1 / (gp1 * cL_) * (left_.u - xi);
        return makeState(left_.rho * std::pow(base, 2.0 / gm1), 2.0 / gp1 * (cL_ + 0.5 * gm1 * left_.u + xi),
                         left_.p * std::pow(base, 2.0 * gamma_ / gm1));
    }
    if (xi >= rightHead_) return makeState(right_.rho, right_.u, right_.p);
    if (rightIsShock() || xi <= rightTail_) return makeState(rhoStarR_, uStar_, pStar_);
    // inside the right rarefaction fan (eq. 4.63)
    const double base = 2.0 / gp1 - gm1 / (gp1 * cR_) * (right_.u - xi);
    return makeState(right_.rho * std::pow(base, 2.0 / gm1), 2.0 / gp1 * (-cR_ + 0.5 * gm1 * right_.u + xi),
                     right_.p * std::pow(base, 2.0 * gamma_ / gm1));
}

SampledState ExactRiemann::at(double x, double t, double x0) const {
    if (!(std::isfinite(t) && t > 0.0))
        throw std::invalid_argument(describe("time t", t, "the solution is sampled only at finite t > 0"));
    return sample((x - x0) / t);
}

} // namespace sph
