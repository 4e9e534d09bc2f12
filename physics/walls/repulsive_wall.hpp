#pragma once
/// @file
/// @brief Repulsive boundary particles: Monaghan's (1994) Lennard-Jones-like wall force, Liu & Liu (2003, sec. 4.4.5,
/// eq. 4.93)'s type I virtual particles. A wall point w within r0 of a fluid particle i pushes it away along their
/// line with the acceleration
///   PB_iw = D [ (r0/r)^n1 - (r0/r)^n2 ] x_iw / r^2,   r = |x_iw| < r0 (else 0),   n1 = 12, n2 = 4,
/// D of the order of the square of the largest speed (Liu & Liu take D = 5 g H for a dam break). The wall points are
/// geometry only: they are not in the particle store, take no part in any other pass (so the fluid beside them keeps
/// the density deficiency of a free edge) and never move. Run it after the momentum pass: it adds to acceleration.
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "physics/pass_context.hpp"
#include "physics/scene_binding.hpp"

namespace sph {

struct RepulsiveWall {
    static constexpr std::string_view name = "repulsive_wall";
    static constexpr std::string_view wallBoundary = "repulsive"; ///< the blocks that are its wall points
    static constexpr std::string_view wallBoundaryNeed = "repulsive wall points act through the repulsive_wall pass";
    double strength = 1; ///< D, a squared speed
    double range = 0;    ///< r0: the wall acts within it (the initial particle spacing, usually)
    int n1 = 12, n2 = 4; ///< the exponents, n1 > n2
    /// The wall points (first Dim coordinates used). Shared, so copies of the pass share one search grid.
    std::shared_ptr<const std::vector<std::array<double, 3>>> points;

    /// The parameters as one line of text, for `sph info` ("" when there are none).
    std::string describe() const;
    std::vector<FieldUse> fields() const;
    /// The scene binding (physics/scene_binding.hpp), in repulsive_wall_scene.cpp.
    static SceneKeys sceneKeys(const scene_detail::PassTable&);
    static RepulsiveWall fromScene(const scene_detail::Reader&, scene_detail::Spec&);
    static void toScene(const RepulsiveWall&, scene_detail::PassWriter&);
    /// Equal parameters and wall points (compared by value); the search grid, a cache of the points, is not compared.
    bool operator==(const RepulsiveWall& o) const;
    void completeScene(scene_detail::Spec&, std::size_t index);
    /// @throws InvalidArgument for a non-positive strength or range, n1 <= n2, or no points
    void validate() const;
    template <int Dim, class Real>
    void run(const PassContext<Dim, Real>& ctx) const;

private:
    struct Grid;
    mutable std::shared_ptr<Grid> grid_; // built on the first run (it needs the box for periodic images)
};

// Written out, not defaulted: `points` is a shared_ptr (the pointees are compared, so two parses of one scene are
// equal), and grid_ is a cache built from the points on the first run.
inline bool RepulsiveWall::operator==(const RepulsiveWall& o) const {
    return strength == o.strength && range == o.range && n1 == o.n1 && n2 == o.n2 &&
           (points == o.points || (points && o.points && *points == *o.points));
}

} // namespace sph
