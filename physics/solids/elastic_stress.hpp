#pragma once
/// @file
/// @brief Hooke's law for an elastic solid (Libersky & Petschek 1991; Gray, Monaghan & Swift 2001, eq. 2-5): the
/// stress is sigma = -p I + S, with the pressure from an equation of state (e.g. Tait with gamma = 1:
/// p = c0^2 (rho - rho0), c0^2 = K / rho0) and the deviatoric stress S advanced with the Jaumann rate,
///   dS^{ab}/dt = 2 G (edot^{ab} - delta^{ab} edot^{cc} / 3) + S^{ac} Omega^{bc} + Omega^{ac} S^{cb},
///   edot^{ab} = (d_b v^a + d_a v^b) / 2,  Omega^{ab} = (d_b v^a - d_a v^b) / 2,
/// so that a rigid rotation rotates S instead of straining it. The velocity gradient is the SPH difference form
/// d_b v^a_i = sum_j V_j (v^a_j - v^a_i) dW_ij/dx^b_i, V_j = m_j / rho_j, with the kernel-gradient correction L_i
/// applied when `corrected_gradient` is set (then exact for a linear velocity field). Below 3-D the body is in plane
/// strain (edot^{zz} = 0); S^{zz} = -(S^{xx} + S^{yy}) is not stored. The pass writes `deviatoric_stress_rate`; the
/// integrator advances `deviatoric_stress` (zero initially unless the particles set it). The stress_momentum pass
/// turns the stress into accelerations.
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct ElasticStress {
    static constexpr std::string_view name = "elastic_stress";
    double shearModulus = 1.0;      ///< G = E / (2 (1 + nu)), > 0
    bool correctedGradient = false; ///< use the gradient_correction field (needs that pass first)
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in elastic_stress_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ElasticStress fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ElasticStress&, scene_detail::PassWriter&);
    bool operator==(const ElasticStress&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
