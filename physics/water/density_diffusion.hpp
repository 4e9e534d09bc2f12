#pragma once
/// @file
/// @brief delta-SPH density diffusion: a diffusive term added to the continuity equation that removes the
/// high-frequency pressure noise of weakly compressible SPH (Molteni & Colagrossi 2009, Comput. Phys. Commun. 180;
/// Antuono et al. 2010):
///   drho_i/dt += delta h c0 sum_j psi_ij . grad_i W_ij V_j,   psi_ij = 2 (rho_j - rho_i) (x_j - x_i) / (r^2 + 0.01
///   h^2),
/// V_j = m_j / rho_j, h = h_ij: a Laplacian of the density (Brookshaw's form) scaled by delta h c0, so it vanishes as
/// h -> 0 (the masses never change: mass is conserved exactly). Under gravity the density of a fluid at rest is not
/// uniform and the plain term diffuses the hydrostatic gradient itself (the surface sinks, the bottom rises); form
/// "fourtakas" (Fourtakas et al. 2019, Comput. Fluids 190) diffuses only the dynamic part: rho_j - rho_i is replaced by
///   (rho_j - rho_i) - (rho^H_j - rho_i),   rho^H_j = rho0 [ (rho_i / rho0)^gamma + rho0 g . (x_j - x_i) / B
///   ]^(1/gamma),
/// B = c0^2 rho0 / gamma (Tait): the density that hydrostatics gives at x_j from the state at x_i. (Fourtakas write
/// rho0 [(1 + rho0 g z_ij / B)^(1/gamma) - 1] for the second term, its value for rho_i = rho0; the form here is exact
/// at every depth, so a fluid at rest has no diffusion at all.) Only fluid neighbours enter (wall particles carry an
/// extrapolated density, not a diffusing one). Run it after continuity_density: it adds to density_rate.
#include <array>
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

enum class DiffusionForm { Molteni, Fourtakas };

struct DensityDiffusion {
    static constexpr std::string_view name = "density_diffusion";
    DiffusionForm form = DiffusionForm::Fourtakas;
    double delta = 0.1;                     ///< the delta of delta-SPH (0.1 is the usual choice)
    double c0 = 1;                          ///< the reference sound speed of the Tait equation
    double rho0 = 1;                        ///< its reference density (fourtakas)
    double gamma = 7;                       ///< its exponent (fourtakas)
    std::array<double, 3> gravity{0, 0, 0}; ///< g of the momentum pass (fourtakas; first Dim components used)

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in density_diffusion_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static DensityDiffusion fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const DensityDiffusion&, scene_detail::PassWriter&);
    bool operator==(const DensityDiffusion&) const = default;
    void completeScene(scene_detail::Spec&, std::size_t index);
    /// @throws InvalidArgument for delta < 0 or a non-positive c0, rho0 or gamma < 1
    void validate() const;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
