#pragma once
/// @file exact_riemann.hpp
/// Exact solution of the Riemann problem for the 1-D Euler equations of an ideal (gamma-law) gas.
///
/// E. F. Toro, "Riemann Solvers and Numerical Methods for Fluid Dynamics", 3rd ed., Springer 2009, chapter 4:
///   - the star pressure p* is the root of f(p) = f_L(p) + f_R(p) + (u_R - u_L) (eq. 4.5), with f_L, f_R the
///     shock / rarefaction branches of eqs. 4.6-4.7 and their derivatives (eq. 4.37);
///   - p* is found by Newton-Raphson (eq. 4.44) from the adaptive initial guess of section 4.3.2 (PVRS 4.47,
///     two-rarefaction 4.46, two-shock 4.48), iterated to a relative change (eq. 4.45) below 1e-12;
///   - u* = (u_L + u_R)/2 + (f_R(p*) - f_L(p*))/2 (eq. 4.9);
///   - the solution is sampled on the similarity coordinate xi = (x - x0)/t as in section 4.5
///     (shock densities 4.50/4.57, shock speeds 4.52/4.59, rarefaction star states 4.53-4.55/4.60-4.62,
///     the fan states 4.56/4.63).
/// A vacuum-generating initial state (pressure positivity condition, eq. 4.40) is rejected.

namespace sph {

/// @brief Primitive state of the gas: density, velocity, pressure.
struct GasState {
    double rho, u, p;
};

/// @brief Sampled state of the gas; e = p / ((gamma - 1) rho) is the specific internal energy.
struct SampledState {
    double rho, u, p, e;
};

/// @brief Exact Riemann solver for the ideal-gas Euler equations (Toro ch. 4).
///
/// The star region is computed once in the constructor; sampling is then a pure, cheap function of xi.
class ExactRiemann {
public:
    /// @brief Solve the Riemann problem with states @p left (x < x0) and @p right (x > x0).
    /// @param left  left primitive state, rho > 0, p >= 0, all finite
    /// @param right right primitive state, rho > 0, p >= 0, all finite
    /// @param gamma ratio of specific heats, gamma > 1
    /// @throws std::invalid_argument (the message names the bad value and what is allowed) for rho <= 0,
    ///         p < 0, gamma <= 1 or a non-finite value;
    ///         std::domain_error when the states generate vacuum (pressure positivity condition, Toro 4.40,
    ///         fails: 2 (a_L + a_R) / (gamma - 1) <= u_R - u_L), or come so close to it that p* or a star density
    ///         underflows double precision (possible for gamma near 1).
    ExactRiemann(GasState left, GasState right, double gamma);

    /// @brief Pressure in the star region.
    double pStar() const { return pStar_; }
    /// @brief Velocity in the star region (= contact speed).
    double uStar() const { return uStar_; }
    /// @brief Density between the left wave and the contact.
    double rhoStarLeft() const { return rhoStarL_; }
    /// @brief Density between the contact and the right wave.
    double rhoStarRight() const { return rhoStarR_; }

    /// @brief State at similarity coordinate @p xi = (x - x0) / t. Exactly on the contact the left value is returned.
    /// @throws std::invalid_argument if xi is NaN.
    SampledState sample(double xi) const;
    /// @brief State at position @p x at time @p t > 0 for a diaphragm at @p x0.
    /// @throws std::invalid_argument if t <= 0 or is not finite.
    SampledState at(double x, double t, double x0 = 0.0) const;

    /// @brief Speed of the head of the left wave (the shock speed if the left wave is a shock).
    double leftHeadSpeed() const { return leftHead_; }
    /// @brief Speed of the tail of the left wave (the shock speed if the left wave is a shock).
    double leftTailSpeed() const { return leftTail_; }
    /// @brief Speed of the contact discontinuity (= u*).
    double contactSpeed() const { return uStar_; }
    /// @brief Speed of the tail of the right wave (the shock speed if the right wave is a shock).
    double rightTailSpeed() const { return rightTail_; }
    /// @brief Speed of the head of the right wave (the shock speed if the right wave is a shock).
    double rightHeadSpeed() const { return rightHead_; }
    /// @brief True if the left wave is a shock (p* > p_L), false for a rarefaction.
    bool leftIsShock() const { return pStar_ > left_.p; }
    /// @brief True if the right wave is a shock (p* > p_R), false for a rarefaction.
    bool rightIsShock() const { return pStar_ > right_.p; }

private:
    SampledState makeState(double rho, double u, double p) const;

    GasState left_, right_;
    double gamma_;
    double cL_, cR_; // sound speeds of the initial states
    double pStar_ = 0.0, uStar_ = 0.0, rhoStarL_ = 0.0, rhoStarR_ = 0.0;
    double leftHead_ = 0.0, leftTail_ = 0.0, rightTail_ = 0.0, rightHead_ = 0.0;
};

} // namespace sph
