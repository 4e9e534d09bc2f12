#pragma once
/// @file
/// @brief The pressure of the pressure-energy formulation (Saitoh & Makino 2013, ApJ 768, 44; Hopkins 2013, MNRAS
/// 428, 2840): the pressure is smoothed itself instead of the density,
///   P_i = (gamma - 1) sum_j m_j u_j W(r_ij, h_i)   (self term included),
/// so it is continuous across a contact discontinuity in pressure equilibrium, where rho and u jump and the
/// density-energy pressure (gamma - 1) rho_i u_i has a blip (the "surface tension" of standard SPH). It replaces the
/// equation_of_state pass and writes pressure and sound_speed c_i = sqrt(gamma (gamma - 1) u_i); h comes from a
/// density pass before it (gradh_density). The gas_force pass uses it with formulation = "pressure_energy".
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct SmoothedPressure {
    static constexpr std::string_view name = "smoothed_pressure";
    double gamma = 1.4; ///< > 1

    /// @throws InvalidArgument for gamma <= 1
    void validate() const;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in smoothed_pressure_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static SmoothedPressure fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const SmoothedPressure&, scene_detail::PassWriter&);
    bool operator==(const SmoothedPressure&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
