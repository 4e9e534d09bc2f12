#pragma once
/// @file
/// @brief Variable smoothing length (Liu & Liu 2003 sec. 4.4.4, eq. 4.79-4.80), d the dimension:
/// - mode "density": h_i = h0_i (rho0_i / rho_i)^(1/d), kept as h_i = href_i / rho_i^(1/d) with the per-particle
///   constant href_i = h0_i rho0_i^(1/d) taken from the first evaluation (field `smoothing_length_reference`);
/// - mode "rate":    dh_i/dt = -(1/d) (h_i / rho_i) drho_i/dt, integrated with the other rates (needs a
///   continuity_density pass, which provides drho/dt).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

enum class SmoothingLengthMode { Density, Rate };

namespace field { // the field names this pass brings (core/fields.hpp has the shared ones)
inline constexpr std::string_view smoothing_length_reference = "smoothing_length_reference";
} // namespace field

struct SmoothingLengthUpdate {
    static constexpr std::string_view name = "smoothing_length";
    SmoothingLengthMode mode = SmoothingLengthMode::Density;

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in smoothing_length_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static SmoothingLengthUpdate fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const SmoothingLengthUpdate&, scene_detail::PassWriter&);
    bool operator==(const SmoothingLengthUpdate&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
