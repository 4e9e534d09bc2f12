#pragma once
/// @file
/// @brief The internal-energy equation (Liu & Liu 2003 eq. 4.59 with artificial viscosity and heat, eq. 4.82):
///   de_i/dt = 1/2 sum_j m_j (P_ij + Pi_ij) v_ij . grad_i W_ij  +  mu/(2 rho_i) eps_i^{ab} eps_i^{ab}  +  H_i
/// with P_ij the pressure term of the momentum pass's form (use the same form in both to conserve total energy).
/// Artificial heat conduction (after Monaghan 1992, the conductive analogue of Pi_ij):
///   H_i = 2 sum_j m_j zeta_ij / rhobar_ij (e_i - e_j) x_ij . grad_i W_ij / (r_ij^2 + eta^2 h_ij^2),
///   zeta_ij = g1 h_ij cbar_ij + g2 h_ij |phi_ij|,  phi_ij as in Pi_ij (only for approaching pairs).
/// Each pair term is antisymmetric, so sum_i m_i H_i = 0: heat moves, none is made.
/// In 1-D and 2-D, eps:eps includes the unstored out-of-plane components of the planar strain rate.
#include <optional>
#include <string>
#include <vector>

#include "physics/common/artificial_viscosity.hpp"
#include "physics/common/momentum.hpp"
#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct ArtificialHeat {
    double g1 = 0.1; ///< linear coefficient (on the sound speed)
    double g2 = 1.0; ///< coefficient on the compression rate |phi|

    bool operator==(const ArtificialHeat&) const = default;
};

struct Energy {
    static constexpr std::string_view name = "energy";
    PressureForm form = PressureForm::Symmetric;
    std::optional<ArtificialViscosity> artificialViscosity;
    double viscosity = 0.0; ///< mu; viscous heating needs the strain_rate pass
    std::optional<ArtificialHeat> artificialHeat;
    /// Viscous heating to match the momentum pass's viscous form: mu/(2 rho) eps:eps ("strain_rate"), or for
    /// "morris" -1/2 sum_j m_j K_ij |v_ij|^2 with K_ij the Morris coefficient (the exact work of that force).
    ViscousForm viscousForm = ViscousForm::StrainRate;
    double viscousEta = 0.1; ///< the Morris guard, as Momentum::viscousEta (give both the same for exact heating)
    /// The corrected gradient of the momentum pass; give both passes the same choice to conserve total energy.
    bool correctedGradient = false;

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in energy_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static Energy fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const Energy&, scene_detail::PassWriter&);
    bool operator==(const Energy&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
