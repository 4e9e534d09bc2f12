#pragma once
/// @file
/// @brief The momentum equation (Liu & Liu 2003 eq. 4.42-4.45, with artificial viscosity eq. 4.66):
///   dv_i^a/dt = - sum_j m_j (P_ij + Pi_ij) dW_ij/dx_i^a
///               + sum_j m_j mu (eps_i^{ab}/rho_i^2 + eps_j^{ab}/rho_j^2) dW_ij/dx_i^b   + g^a
/// with the pressure term in the symmetric form P_ij = p_i/rho_i^2 + p_j/rho_j^2 (form "symmetric") or
/// P_ij = (p_i + p_j)/(rho_i rho_j) (form "average"; the viscous term then uses mu (eps_i + eps_j)/(rho_i rho_j)).
/// Both forms are antisymmetric in (i, j), so sum_i m_i dv_i/dt = sum_i m_i g exactly up to round-off.
///
/// Viscous term, two forms:
/// - "strain_rate" (Liu & Liu eq. 4.45): the divergence of mu eps, eps from the strain_rate pass. A derivative of a
///   derivative: it cannot see a velocity that alternates particle by particle (its null space), so a shear flow can
///   settle into an odd-even zig-zag (tests/verification/poiseuille_test.cpp shows it).
/// - "morris" (Morris, Fox & Zhu 1997, eq. 8): a direct SPH Laplacian,
///     sum_j m_j (mu_i + mu_j) / (rho_i rho_j) x_ij . grad_i W_ij / (r_ij^2 + eta^2 h_ij^2) v_ij,  eta = 0.1;
///   needs no strain-rate pass and damps every mode.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "physics/common/artificial_viscosity.hpp"
#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

enum class PressureForm { Symmetric, Average };

enum class ViscousForm { StrainRate, Morris };

struct Momentum {
    static constexpr std::string_view name = "momentum";
    /// The momentum pass of the scene's order rules: the passes adding to its acceleration come after it.
    static constexpr bool sceneMomentum = true;
    PressureForm form = PressureForm::Symmetric;
    std::optional<ArtificialViscosity> artificialViscosity; ///< Monaghan Pi_ij, when present
    double viscosity = 0.0;                                 ///< dynamic viscosity mu (needs the strain_rate pass)
    std::array<double, 3> bodyForce{0, 0, 0};               ///< acceleration g (first Dim components used)
    ViscousForm viscousForm = ViscousForm::StrainRate;      ///< how the viscous term is discretised
    /// Morris's guard: x.grad W / (r^2 + (eta h)^2). Morris et al. (1997) took eta = 0.1; on a lattice it weakens the
    /// viscosity by 0.8 % at h = 1.5 dx (0.6 % at h = dx) with the quintic spline, whatever the resolution. 0: exact on
    /// quadratic velocity fields to the lattice's own moment error (1.6e-4), with a coincident pair (r = 0)
    /// contributing nothing.
    double viscousEta = 0.1;
    /// Use (L_i + L_j)/2 grad_i W_ij, L from the gradient_correction pass (still antisymmetric: momentum conserved).
    bool correctedGradient = false;

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in momentum_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static Momentum fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const Momentum&, scene_detail::PassWriter&);
    bool operator==(const Momentum&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
