#pragma once
/// @file
/// @brief The lecture's fourth NNPS method as a pass: each particle's convex-hull shell (search/convex_hull_shell.hpp),
/// the minimal set of neighbours that surrounds it, found among its support-radius neighbours by the inverse-square
/// mapping x'_j = (x_j - x_i)/|x_j - x_i|^2 and a convex hull. It writes two scalar fields for the output:
/// `shell_count`, the number of particles in the shell (4 on a square lattice, 6 on a cubic one, about 6 in a 2-D
/// random cloud), and `surrounded`, 1 where the shell encloses the particle and 0 where it does not: the particles
/// of a free surface or a corner, which the hull finds whatever the distribution, without a threshold on a kernel
/// sum. It changes no other field: a diagnostic of the particle distribution. Its cost is a hull per particle
/// every evaluation (BM_Search_ConvexHullShell).
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

namespace field {
inline constexpr std::string_view shell_count = "shell_count"; ///< particles in the convex-hull shell, scalar
inline constexpr std::string_view surrounded = "surrounded";   ///< 1 where the shell encloses the particle, scalar
} // namespace field

struct ShellNeighbours {
    static constexpr std::string_view name = "convex_hull_shell";
    std::string describe() const { return ""; }
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in shell_neighbours_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static ShellNeighbours fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const ShellNeighbours&, scene_detail::PassWriter&);
    bool operator==(const ShellNeighbours&) const = default;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;
};

} // namespace sph
