#pragma once
// The Sedov-Taylor similarity solution of a point blast in a uniform, cold ideal gas (spherical, 3-D): the shock
// radius R(t) = xi0 (E t^2 / rho0)^(1/5) (Sedov 1959; Taylor 1950), with xi0 computed here from the similarity
// equations rather than quoted.
//
// With xi = r / R(t), R' = dR/dt = (2/5) R / t, write v = R' phi(xi), rho = rho0 psi(xi), p = rho0 R'^2 pi(xi).
// The Euler equations (mass, momentum, entropy) become, with a = phi - xi,
//   a psi' + psi (phi' + 2 phi / xi) = 0,   -3/2 phi + a phi' + pi' / psi = 0,   -3 pi + a pi' - gamma pi a psi'/psi =
//   0,
// integrated inwards from the strong-shock state psi(1) = (gamma+1)/(gamma-1), phi(1) = pi(1) = 2/(gamma+1).
// Energy: E = 4 pi R^3 rho0 R'^2 I with I = int_0^1 (psi phi^2 / 2 + pi / (gamma-1)) xi^2 dxi, and R^3 R'^2 =
// (4/25) xi0^5 E / rho0, so xi0 = (25 / (16 pi I))^(1/5). (gamma = 5/3: xi0 = 1.15167; 1.4: 1.0328, the values of
// Kamm & Timmes 2007.)
#include <array>
#include <cmath>
#include <numbers>
#include <vector>

namespace sph::test {

struct SedovSimilarity {
    double xi0 = 0;                            // R = xi0 (E t^2 / rho0)^(1/5)
    std::vector<double> xi, density, velocity; // psi = rho/rho0 and phi = v/R' on xi from 1 down to 1e-4

    /// The fraction of the swept mass (4/3) pi R^3 rho0 that moves slower than `fraction` of the post-shock
    /// velocity phi(1) R': 3 int psi xi^2 dxi over phi < fraction phi(1) (the hot, evacuated centre).
    double slowMassFraction(double fraction) const {
        double sum = 0;
        for (std::size_t k = 1; k < xi.size(); ++k) {
            const bool slow = velocity[k] < fraction * velocity[0] && velocity[k - 1] < fraction * velocity[0];
            if (slow)
                sum +=
                    1.5 * (density[k] * xi[k] * xi[k] + density[k - 1] * xi[k - 1] * xi[k - 1]) * (xi[k - 1] - xi[k]);
        }
        return sum;
    }
};

/// Integrates the similarity equations with RK4 in s = ln xi (steps of ln(1e-4) / steps).
inline SedovSimilarity sedovSimilarity(double gamma, int steps = 20000) {
    using Y = std::array<double, 3>; // psi, phi, pi
    auto rhs = [gamma](double xi, const Y& y) {
        const double psi = y[0], phi = y[1], pi = y[2], a = phi - xi;
        const double dphi = (1.5 * phi * a * psi - 3 * pi + 2 * gamma * pi * phi / xi) / (a * a * psi - gamma * pi);
        const double dpsi = (-2 * psi * phi / xi - psi * dphi) / a;
        const double dpi = (3 * pi - gamma * pi * (2 * phi / xi + dphi)) / a;
        return Y{xi * dpsi, xi * dphi, xi * dpi}; // d/ds = xi d/dxi
    };
    auto energyDensity = [gamma](double xi, const Y& y) { // integrand of I times xi (d xi = xi ds)
        return (0.5 * y[0] * y[1] * y[1] + y[2] / (gamma - 1)) * xi * xi * xi;
    };
    SedovSimilarity out;
    Y y{(gamma + 1) / (gamma - 1), 2 / (gamma + 1), 2 / (gamma + 1)};
    const double ds = std::log(1e-4) / steps;
    double integral = 0, s = 0;
    out.xi.push_back(1);
    out.density.push_back(y[0]);
    out.velocity.push_back(y[1]);
    for (int k = 0; k < steps; ++k) {
        auto at = [&](double ss, const Y& yy) { return rhs(std::exp(ss), yy); };
        auto add = [](const Y& a, const Y& b, double f) {
            return Y{a[0] + f * b[0], a[1] + f * b[1], a[2] + f * b[2]};
        };
        const Y k1 = at(s, y), k2 = at(s + ds / 2, add(y, k1, ds / 2)), k3 = at(s + ds / 2, add(y, k2, ds / 2)),
                k4 = at(s + ds, add(y, k3, ds));
        Y next;
        for (int c = 0; c < 3; ++c)
            next[c] = y[c] + ds / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
        integral += -ds / 2 * (energyDensity(std::exp(s), y) + energyDensity(std::exp(s + ds), next)); // trapezoid
        y = next;
        s += ds;
        out.xi.push_back(std::exp(s));
        out.density.push_back(std::max(0.0, y[0]));
        out.velocity.push_back(y[1]);
    }
    out.xi0 = std::pow(25 / (16 * std::numbers::pi * integral), 0.2);
    return out;
}

} // namespace sph::test
