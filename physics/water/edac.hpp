#pragma once
/// @file
/// @brief Entropically damped artificial compressibility (EDAC, Ramachandran & Puri 2019, Computers & Fluids 179): the
/// pressure is a variable of its own, advanced in time instead of taken from an equation of state,
///   dp/dt = -rho c^2 div v + nu_e lap p,   nu_e = alpha h c / 8   (their eq. 13 and 26, alpha = 0.5),
/// discretised as
///   dp_i/dt = rho_i c^2 sum_j V_j (v_i - v_j) . grad_i W_ij
///             + nu_e sum_j 2 V_j (p_i - p_j) x_ij . grad_i W_ij / (r_ij^2 + 0.01 h_ij^2),   V = m / rho
/// (the divergence as in the continuity equation; the Laplacian in the form of Morris et al. 1997). The diffusion damps
/// the pressure's acoustic noise, which in weakly compressible SPH is what a Tait equation of state makes of every
/// density error. The pass writes `pressure_rate`, which the integrator integrates into `pressure`, and the constant
/// `sound_speed` c for the time step; the density (from summation_density) is used only as the particles' volume.
/// It replaces the equation_of_state pass. The pressure starts from the particles' `pressure` field (zero if they do
/// not set one).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
inline constexpr std::string_view pressure_rate = "pressure_rate";
} // namespace field

struct Edac {
    static constexpr std::string_view name = "edac";
    double c0 = 0;      ///< the artificial sound speed c (10 x the largest flow speed), > 0
    double alpha = 0.5; ///< nu_e = alpha h c / 8 (Ramachandran & Puri: 0.5)
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in edac_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static Edac fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const Edac&, scene_detail::PassWriter&);
    bool operator==(const Edac&) const = default;
    void completeScene(scene_detail::Spec&, std::size_t index);
    /// @throws InvalidArgument for c0 that is not > 0, or alpha < 0
    void validate() const;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
