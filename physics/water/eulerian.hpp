#pragma once
/// @file
/// @brief Eulerian weakly compressible SPH (Nasar et al. 2019, J. Fluids Struct. 84; the incompressible form is Lind &
/// Stansby 2016, J. Comput. Phys. 326): the particles stay where they are, as the nodes of a fixed arrangement, and
/// the convective terms of the conservation laws are written out,
///   dv_i/dt   = (the momentum pass's dv/dt)       - (v_i . grad) v_i,
///   drho_i/dt = (the continuity pass's drho/dt)   - v_i . grad rho_i     (= -div(rho v) at a fixed point),
///   dp_i/dt   = (edac's dp/dt)                    - v_i . grad p_i       (with an edac pass),
///   de_i/dt   = (the energy pass's de/dt)         - v_i . grad e_i       (with an energy pass),
/// with grad f_i = sum_j V_j (f_j - f_i) grad_i W_ij (V = m / rho), corrected by L_i of the gradient_correction pass
/// with `corrected_gradient`. A particle is then a fixed control volume: its mass follows its density,
/// dm_i/dt = V_i drho_i/dt, so m_i / rho_i stays the volume it started with. The total mass is not conserved
/// exactly: with the continuity pass's term the density rate is sum_j V_j (rho_i v_i - rho_j v_j) . grad_i W_ij, whose
/// pair terms do not cancel in sum_i V_i drho_i/dt. Over all the pairs of a periodic lattice of equal volumes they
/// sum to 2 sum_i V_i rho_i v_i . sum_j V_j grad_i W_ij = 0 (to round-off); next to walls they do not (a closed
/// cavity stays within +1.2 % with delta-SPH, README.md, Lid-driven cavity). The sum form of the density term, which
/// would make them cancel, has a zeroth-order error there and put the cavity 17 % off.
///
/// Why: a Lagrangian arrangement is strained by the flow (a vortex's hyperbolic points pull it into lines) and what
/// the particle shifting or the transport velocity does against it leaves a noise of the disorder's size. The fixed
/// lattice keeps every operator at its lattice accuracy (the Taylor-Green vortex at 50 x 50: README, Accurate water).
/// The price: no free surface and no moving body (the particles cannot follow them), and the convective terms are
/// centred differences, stable here through the physical viscosity (cell Reynolds number U dx / nu of order 1).
///
/// The pass runs after every pass that writes those rates (it adds to them). The simulation leaves the positions
/// of a scene with this pass alone; not with xsph, particle_shifting or transport_velocity (they move particles) nor
/// with a summation density (the density of a fixed arrangement would never change).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
/// dm/dt of a fixed control volume (written by the eulerian pass, integrated with the density).
inline constexpr std::string_view mass_rate = "mass_rate";
} // namespace field

struct EulerianAdvection {
    static constexpr std::string_view name = "eulerian";
    /// The nodes stay where they are: the integrator advances their masses (mass_rate), not their positions.
    static constexpr bool keepsParticlesFixed = true;
    bool correctedGradient = false; ///< grad f with L_i of the gradient_correction pass
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in eulerian_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static EulerianAdvection fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const EulerianAdvection&, scene_detail::PassWriter&);
    bool operator==(const EulerianAdvection&) const = default;
    void completeScene(scene_detail::Spec&, std::size_t index);
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
