#pragma once
/// @file
/// @brief XSPH (Monaghan 1989; Liu & Liu 2003 eq. 4.105): particles drift with a locally averaged velocity,
///   dx_i/dt = v_i + eps sum_j (m_j / rhobar_ij) (v_j - v_i) W_ij,   rhobar_ij = (rho_i + rho_j) / 2,
/// which keeps them orderly (less interpenetration, less noise) without changing the momentum equation. The pass
/// writes the correction (the sum times eps) to the vector field `xsph_correction`; the integrator adds it to the
/// velocity when it moves the particles. The correction is antisymmetric pair by pair, so sum_i m_i dx_i/dt is
/// unchanged (the centre of mass moves with the total momentum).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct Xsph {
    static constexpr std::string_view name = "xsph";
    double epsilon = 0.5; ///< 0 <= eps <= 1; Monaghan suggests 0.5
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in xsph_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static Xsph fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const Xsph&, scene_detail::PassWriter&);
    bool operator==(const Xsph&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
