#pragma once
/// @file
/// @brief Particle shifting (the delta+-SPH shifting of Sun, Colagrossi, Marrone & Zhang 2017, after Lind et al.
/// 2012): particles drift down the gradient of the particle concentration, so that a flow which stretches the
/// particle arrangement (the hyperbolic points of a vortex array, where plain SPH particles line up and the flow
/// breaks down) keeps it nearly isotropic. Written as a drift velocity,
///   dx_i/dt = v_i + du_i,   du_i = -C U sum_j h_ij (m_j / rho_j) [1 + R (W_ij / W(dp, h_ij))^n] grad_i W_ij,
/// with R = 0.2 and n = 4 (the anti-clumping term). Sun et al.'s shift per step, -CFL Ma (2h)^2 sum ..., over the
/// step dt = CFL h / c0 is this with C = 4 and U = Ma c0, the largest flow speed. The pass writes du to the vector
/// field `shifting_velocity`; the integrator adds it to the velocity when it moves the particles (as XSPH's
/// correction; a scene uses one of the two). The velocity is corrected for the shift: the particle drifts with
/// v + du, so dv/dt gains (du . grad) v (grad v the plain SPH gradient); the density is not (a summation density
/// needs no correction).
///
/// Free surfaces (`freeSurface`): at a free surface the concentration gradient would push particles outwards and
/// diffuse the surface. With the option on, a particle whose divergence of position div r = -sum_j V_j x_ij . grad_i
/// W_ij (dim in the bulk, about half that at a surface) is below `surfaceThreshold` (default dim - 0.5: Lind et al.
/// 2012 use 1.5 in 2-D) is a surface particle: its shift keeps only the part tangent to the surface, du <- (I - n n)
/// du, n = -grad C / |grad C| the outward normal of the concentration C = sum_j V_j W_ij (Lind et al. 2012; Sun et al.
/// 2017 sec. 3.2). Only the fluid rows move; fixed wall particles count as neighbours (a wall is not a free surface).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct ParticleShifting {
    static constexpr std::string_view name = "particle_shifting";
    double coefficient = 4.0;    ///< C (Sun et al. 2017: 4)
    double speed = 0;            ///< U, the reference (largest) flow speed, > 0
    double spacing = 0;          ///< dp, the initial particle spacing, > 0 (the anti-clumping term's W(dp))
    bool freeSurface = false;    ///< shift surface particles only along the surface
    double surfaceThreshold = 0; ///< div r below which a particle is at the surface; 0: dim - 0.5
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in particle_shifting_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ParticleShifting fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ParticleShifting&, scene_detail::PassWriter&);
    bool operator==(const ParticleShifting&) const = default;
    /// @throws InvalidArgument for a coefficient < 0, a speed or spacing that is not > 0, or a threshold < 0
    void validate() const;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
