#pragma once
/// @file
/// @brief Momentum and internal energy of a gas in the grad-h formulation with signal-velocity dissipation
/// (Price 2012, J. Comput. Phys. 231, 759; Price 2008, J. Comput. Phys. 227, 10040 for the conductivity),
/// one walk over the pairs, each pair with both kernels W(r, h_i) and W(r, h_j) (needs gradh_density first):
///   dv_i/dt = - sum_j m_j [ P_i/(Omega_i rho_i^2) grad_i W_ij(h_i) + P_j/(Omega_j rho_j^2) grad_i W_ij(h_j) ]
///             - sum_j m_j Pi_ij gradbar_i W_ij
///   du_i/dt =   P_i/(Omega_i rho_i^2) sum_j m_j v_ij . grad_i W_ij(h_i)
///             + 1/2 sum_j m_j Pi_ij v_ij . gradbar_i W_ij
///             + sum_j m_j alpha_u v_sig^u (u_i - u_j) / rhobar_ij  Fbar_ij
/// with gradbar W = (grad W(h_i) + grad W(h_j)) / 2 = Fbar rhat_ij (Fbar <= 0) and, for approaching pairs
/// (w_ij = v_ij . rhat_ij < 0), the viscosity of Monaghan (1997)
///   Pi_ij = -(alpha_ij / 2) v_sig w_ij / rhobar_ij,   v_sig = c_i + c_j - beta w_ij,
/// alpha_ij = (alpha_i + alpha_j)/2 from the viscosity_switch pass (field viscosity_alpha; with the Cullen & Dehnen
/// form alpha_i = max(viscosity_alpha, viscosity_alpha_local)) or the constant alpha.
/// The conductivity's signal velocity is v_sig^u = sqrt(|P_i - P_j| / rhobar_ij) (Price 2008: it acts at
/// pressure-mismatched contacts and vanishes at contacts in pressure equilibrium), or |w_ij| ("velocity",
/// Wadsley et al. 2008 / the gravity-safe choice of Price et al. 2018).
/// With formulation = "pressure_energy" (Saitoh & Makino 2013; Hopkins 2013 without the grad-h factors) the pressure
/// is the smoothed one of the smoothed_pressure pass, and the pressure terms read
///   dv_i/dt = -(gamma-1)^2 sum_j m_j u_i u_j [ grad_i W_ij(h_i) / P_i + grad_i W_ij(h_j) / P_j ],
///   du_i/dt =  (gamma-1)^2 sum_j m_j u_i u_j / P_i  v_ij . grad_i W_ij(h_i),
/// which keep a contact in pressure equilibrium free of the pressure blip of the density-energy form.
/// Every pair term is antisymmetric in (i, j) and the heating is the work of the viscous force, so total momentum
/// and total energy are conserved to round-off by the pair sums (the integrator's error aside).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
inline constexpr std::string_view viscosity_alpha = "viscosity_alpha";
/// alpha_loc of the Cullen & Dehnen switch (viscosity_switch.hpp): where a switch writes it, the alpha used is
/// max(alpha_i, alpha_loc,i).
inline constexpr std::string_view viscosity_alpha_local = "viscosity_alpha_local";
} // namespace field

enum class ConductivitySignal { Pressure, Velocity };

enum class GasFormulation { DensityEnergy, PressureEnergy };

struct GasForce {
    static constexpr std::string_view name = "gas_force";
    static constexpr double scratchArrays(int) { return 3; } ///< its per-particle factors
    double alpha = 1.0;           ///< viscosity coefficient when no viscosity_switch pass sets viscosity_alpha, >= 0
    double beta = 2.0;            ///< coefficient of |w_ij| in v_sig, >= 0
    bool alphaFromSwitch = false; ///< read alpha_i from the field viscosity_alpha (a viscosity_switch pass)
    double conductivity = 0.0;    ///< alpha_u (0 = off; 1 in Price 2008), >= 0
    ConductivitySignal signal = ConductivitySignal::Pressure;
    GasFormulation formulation = GasFormulation::DensityEnergy;
    double gamma = 1.4; ///< the adiabatic index, used by the pressure-energy form only, > 1

    /// @throws InvalidArgument for a parameter outside its range
    void validate() const;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in gas_force_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static GasForce fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const GasForce&, scene_detail::PassWriter&);
    bool operator==(const GasForce&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
