#pragma once
/// @file
/// @brief Godunov-type SPH (Inutsuka 2002, J. Comput. Phys. 179, 238; Cha & Whitworth 2003, MNRAS 340, 73): the
/// pressure of each pair is the star pressure P*_ij of the Riemann problem between the two particles along the line
/// joining them, which supplies the dissipation at shocks (no artificial viscosity). In the grad-h form of Cha &
/// Whitworth's equations (needs gradh_density and equation_of_state before it):
///   dv_i/dt = - sum_j m_j P*_ij [ grad_i W_ij(h_i) / (Omega_i rho_i^2) + grad_i W_ij(h_j) / (Omega_j rho_j^2) ],
///   du_i/dt =   sum_j m_j P*_ij (v_i - v*_ij) . [ the same bracket ],
/// v*_ij the star velocity u*_ij along n_ij = (x_j - x_i)/r_ij (the bracket is parallel to n_ij, so the transverse
/// part does not enter). P* and v* are the same for (i, j) and (j, i), so momentum and total energy are conserved
/// by the pair sums. The Riemann problem: left state particle i, right state particle j, along n_ij, solved exactly
/// for P* and u* (Toro 2009, ch. 4: Newton-Raphson on f_L + f_R + u_R - u_L from the PVRS guess; the vacuum case
/// gives P* = 0). Second order (Inutsuka 2002, sec. 3.3): rho, P and v . n are interpolated linearly from each
/// particle to the pair's mid-point with the particle's SPH gradient (-1/(Omega_i rho_i) sum_j m_j (q_i - q_j)
/// grad_i W_ij(h_i)), the slope limited by minmod against half the pair difference, so the mid-point states lie
/// between q_i and q_j (monotone, and positive where rho and P are); order = 1 uses q_i and q_j as they are.
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct GodunovForce {
    static constexpr std::string_view name = "godunov_force";
    static constexpr double scratchArrays(int dim) { return 1 + 2 * dim + dim * dim; } ///< the limited gradients
    double gamma = 1.4; ///< the ideal gas's adiabatic index (the Riemann solver's), > 1
    int order = 2;      ///< 1: the particles' own states; 2: limited linear interpolation to the mid-point

    /// @throws InvalidArgument for a parameter outside its range
    void validate() const;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in godunov_force_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static GodunovForce fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const GodunovForce&, scene_detail::PassWriter&);
    bool operator==(const GodunovForce&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
