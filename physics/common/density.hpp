#pragma once
/// @file
/// @brief Density passes (Liu & Liu 2003 sec. 4.2.1):
/// - summation:  rho_i = sum_j m_j W_ij (self term included)                                     eq. 4.26
/// - normalised: rho_i = sum_j m_j W_ij / sum_j (m_j / rho_j) W_ij  (Randles & Libersky 1996)    eq. 4.27
/// - continuity: drho_i/dt = rho_i sum_j (m_j / rho_j) v_ij . grad_i W_ij   ("rho_weighted")     eq. 4.31
///               drho_i/dt = sum_j m_j v_ij . grad_i W_ij                     ("mass")             eq. 4.34
#include <string>
#include <vector>

#include "core/aligned_allocator.hpp"
#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct SummationDensity {
    static constexpr std::string_view name = "summation_density";
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in density_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static SummationDensity fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const SummationDensity&, scene_detail::PassWriter&);
    bool operator==(const SummationDensity&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

struct NormalisedDensity {
    static constexpr std::string_view name = "normalised_density";
    static constexpr double scratchArrays(int) { return 1; } ///< the new density, before it replaces the old
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in density_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static NormalisedDensity fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const NormalisedDensity&, scene_detail::PassWriter&);
    bool operator==(const NormalisedDensity&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

enum class ContinuityForm { RhoWeighted, Mass };

struct ContinuityDensity {
    static constexpr std::string_view name = "continuity_density";
    ContinuityForm form = ContinuityForm::Mass;
    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in density_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ContinuityDensity fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ContinuityDensity&, scene_detail::PassWriter&);
    bool operator==(const ContinuityDensity&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
