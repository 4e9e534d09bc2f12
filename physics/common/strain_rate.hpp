#pragma once
/// @file
/// @brief The SPH strain-rate tensor of a Newtonian fluid (Liu & Liu 2003 eq. 4.51 / Flebbe et al. 1994):
///   eps_i^{ab} = sum_j (m_j/rho_j) [ v_ji^b dW_ij/dx_i^a + v_ji^a dW_ij/dx_i^b ]
///                - (2/3) delta^{ab} sum_j (m_j/rho_j) v_ji . grad_i W_ij,
/// written with v_ji = v_j - v_i (instead of v_j) so a uniform flow has no strain even where the kernel is
/// truncated at a free surface. Stored row-major in the tensor field `strain_rate`.
/// With `corrected_gradient` the velocity gradient is first corrected by the gradient_correction pass's L_i
/// (exact for a linear velocity field, also at a free surface).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct StrainRate {
    static constexpr std::string_view name = "strain_rate";
    bool correctedGradient = false; ///< apply the gradient_correction field (needs that pass first)
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in strain_rate_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static StrainRate fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const StrainRate&, scene_detail::PassWriter&);
    bool operator==(const StrainRate&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
