#pragma once
/// @file
/// @brief Dummy wall particles with the pressure extrapolated from the fluid (Adami, Hu & Adams 2012, J. Comput. Phys.
/// 231, eq. 27). For every fixed wall particle w (SimulationSetup::boundaryCount) with fluid neighbours f:
///   p_w = ( sum_f p_f W_wf + (g - a_w) . sum_f rho_f (x_w - x_f) W_wf ) / sum_f W_wf,
/// the fluid's pressure carried to the wall with the hydrostatic (and wall-acceleration) correction, so a fluid at rest
/// under gravity feels exactly the pressure it needs at the wall; the density follows from the inverse equation of
/// state, rho_w = rho0 (p_w / B + 1)^(1/gamma) (Tait), so the pressure term of the momentum pass sees the same p_w.
/// The continuity equation and the artificial viscosity see the wall's own (prescribed) velocity; the physical
/// viscous term (momentum's Morris form) sees, with `viscous` set, the field `viscous_velocity`: the fluid's velocity
/// for fluid particles and for the walls
/// - no-slip:   2 u_w - v~_w,  v~_w = sum_f v_f W_wf / sum_f W_wf  (the fluid velocity mirrored through the wall's
///              u_w: the relative velocity vanishes on the wall surface, Adami eq. 23);
/// - free-slip: v~_w (the wall moves with the fluid beside it: no shear stress from it).
/// A wall particle without fluid neighbours gets p_w = 0, rho_w = rho0 and the viscous velocity u_w. The walls are
/// fixed (a_w = 0). A wall pushes but does not pull unless `tension` is on: p_w is raised to at least 0 and to at least
/// -p_f of every fluid neighbour, so no pair's pressure term p_f/rho_f^2 + p_w/rho_w^2 is negative. (Above a free
/// surface the hydrostatic term extrapolates a suction that holds the fluid to the wall and drives a circulation along
/// it; a thin film under tension would stick to the wall and be drawn into it.) A fluid at rest has p_f >= 0:
/// unchanged. The equation of state must be Tait (with `tension`, a tension beyond -0.99 B, where rho_w would vanish,
/// is held there); with EDAC in place of an equation of state the scene gives it the linear law of EDAC's c0 (gamma =
/// 1, rho0 the fluid's). Run it after the equation of state and before the momentum pass. The fluid's own pressure,
/// density and velocity are untouched, so the pass cannot change a flow far from walls.
#include <array>
#include <string>
#include <variant>
#include <vector>

#include "physics/common/equation_of_state.hpp"
#include "physics/common/momentum.hpp"
#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

enum class WallSlip { NoSlip, FreeSlip };

struct WallPressure {
    static constexpr std::string_view name = "wall_pressure";
    static constexpr std::string_view wallBoundary = "dummy"; ///< the blocks whose wall particles it sets
    static constexpr std::string_view wallBoundaryNeed =
        "dummy wall particles take their pressure from the wall_pressure pass";
    WallSlip slip = WallSlip::NoSlip;
    bool tension = false; ///< allow p_w < 0 (else clamped to 0)
    bool viscous = false; ///< write `viscous_velocity` (configure sets it when a momentum pass has a Morris viscosity)
    std::array<double, 3> gravity{0, 0, 0}; ///< the body force g of the momentum pass (first Dim components used)
    EquationOfState eos{EosType::Tait, 7.0, 1000.0, 10.0}; ///< inverted for the wall density (tait)

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in wall_pressure_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static WallPressure fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const WallPressure&, scene_detail::PassWriter&);
    bool operator==(const WallPressure&) const = default;
    void completeScene(scene_detail::Spec&, std::size_t index);
    /// @throws InvalidArgument for an ideal-gas or invalid equation of state
    void validate() const;
    /// Called by the simulation with the whole pipeline before the first evaluation: the walls hand Morris's viscous
    /// term their ghost velocity whenever a momentum pass has one.
    template <class Pipeline>
    void configure(const Pipeline& passes) {
        for (const auto& q : passes)
            if (const auto* m = std::get_if<Momentum>(&q);
                m && m->viscosity > 0 && m->viscousForm == ViscousForm::Morris)
                viscous = true;
    }
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
