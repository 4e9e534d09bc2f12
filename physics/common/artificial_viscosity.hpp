#pragma once
/// @file
/// @brief Monaghan artificial viscosity Pi_ij (Monaghan & Gingold 1983; Liu & Liu 2003 eq. 4.66-4.68):
///   Pi_ij = (-alpha cbar_ij phi_ij + beta phi_ij^2) / rhobar_ij   when v_ij . x_ij < 0, else 0,
///   phi_ij = h_ij v_ij . x_ij / (|x_ij|^2 + eta^2 h_ij^2),
/// with cbar, rhobar the pair means; eta = 0.1 gives Liu & Liu's eta^2 = 0.01 h_ij^2 (it keeps phi finite as r -> 0).

namespace sph {

struct ArtificialViscosity {
    double alpha = 1.0; ///< linear (bulk) term, >= 0
    double beta = 1.0;  ///< quadratic (von Neumann-Richtmyer) term, >= 0
    double eta = 0.1;   ///< singularity guard, as a fraction of h_ij

    /// @brief Pi_ij for a pair with v_ij . x_ij = vdotx, |x_ij|^2 = r2.
    template <class Real>
    Real operator()(Real vdotx, Real r2, Real h, Real ci, Real cj, Real rhoi, Real rhoj) const {
        if (!(vdotx < 0)) return Real(0);
        const Real e = Real(eta) * h;
        const Real denom = r2 + e * e;
        const Real hv = h * vdotx; // phi = hv / denom
        const Real cbar = Real(0.5) * (ci + cj);
        const Real rhobar = Real(0.5) * (rhoi + rhoj);
        // (-alpha cbar phi + beta phi^2) / rhobar over one division
        return (-Real(alpha) * cbar * hv * denom + Real(beta) * hv * hv) / (denom * denom * rhobar);
    }

    bool operator==(const ArtificialViscosity&) const = default;
};

} // namespace sph
