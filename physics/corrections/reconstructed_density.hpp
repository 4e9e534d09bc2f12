#pragma once
/// @file
/// @brief Density by Liu's kernel reconstruction (Liu, Liu & Lam 2003; the "Liu method" of the reference lecture,
/// after the reproducing-kernel particle method of Liu, Jun & Zhang 1995): the kernel is rebuilt per particle as
/// a linear polynomial times W,
///   W~_ij = [b_0 + b . (x_j - x_i) / h_ij] W_ij,
/// with b chosen so that the discrete consistency conditions hold to first order,
///   sum_j V_j W~_ij = 1,   sum_j V_j (x_j - x_i) W~_ij = 0,    V_j = m_j / rho_j,
/// i.e. M_i (b_0, b) = e_0 with the moment matrix M_i = sum_j V_j P_ij P_ij^T W_ij, P_ij = (1, (x_j - x_i)/h_ij)
/// (the self term j = i included). Then rho_i = sum_j m_j W~_ij reproduces a linear density field exactly, also at
/// a free surface where plain summation falls to about half. V_j uses the neighbours' previous densities (set an
/// initial density). The reconstructed kernel can turn negative and loses the symmetry W_ij = W_ji (the price the
/// lecture names), and M_i must be non-singular: a particle without enough neighbours around it is an InvalidState.
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct ReconstructedDensity {
    static constexpr std::string_view name = "reconstructed_density";
    static constexpr double scratchArrays(int) { return 1; } ///< the new density, before it replaces the old
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in reconstructed_density_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ReconstructedDensity fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ReconstructedDensity&, scene_detail::PassWriter&);
    bool operator==(const ReconstructedDensity&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
