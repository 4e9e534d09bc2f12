#pragma once
/// @file
/// @brief Liu & Liu's type II virtual particles (Liu & Liu 2003, sec. 4.4.7; Libersky et al. 1993): every fluid
/// particle within the kernel support of a plane wall gets a ghost, its mirror image across the plane, with the same
/// mass, smoothing length, density and pressure (and every other scalar), and the velocity
/// - no-slip:   -v (the opposite velocity: the relative velocity of the pair vanishes on the wall plane);
/// - free-slip: v with its normal component reversed (the tangential one kept: no shear from the wall).
/// Near a corner of two (three) walls a particle gets the ghosts of each wall and the double (triple) mirror image,
/// so the kernel of a particle in the corner is complete too. The walls are planes x[axis] = position with the fluid on
/// one side: the inner faces of a container (scenes: a container block with boundary = "mirror").
///
/// Design. The ghosts live in the particle store only inside one rate evaluation: the simulation appends them past the
/// fixed boundary particles before the neighbour search (MirrorGhosts::append) and cuts the store back after the last
/// pass, so the integrator, the health checks, the output and the checkpoints never see them, and the store and the
/// search stay as they are (a ghost is an ordinary neighbour; the passes' fixed-wall rows, PassContext::movingCount,
/// skip it as a row). Which fluid particles have ghosts is chosen once per step (MirrorGhosts::select, those within
/// 1.1 x the largest search radius of a wall: the 10 % margin covers the motion of a step, a fraction of h), before the
/// integrator takes its pointers to the fields; the store's capacity is reserved then, so appending the ghosts in the
/// stages of the step never moves a field. Each evaluation refreshes the ghosts from their parents' current values.
///
/// Theory the tests use: the force of a single mirror plane on the fluid is normal to it in total. For the pair of
/// fluid particles i, j and the ghosts i', j' (reflection R), the pair forces F(i, j') and F(j, i') are each other's
/// images, F(j, i') = -R F(i, j), for the pressure term, the artificial viscosity and Morris's viscous term (with the
/// free-slip ghost velocity R v); their sum, (I - R) F(i, j'), is normal. So free-slip mirror walls on one axis
/// conserve the fluid's momentum along the walls exactly (to round-off).
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "physics/walls/wall_pressure.hpp" // WallSlip

namespace sph {

/// @brief One plane wall: x[axis] = position, the fluid on the side x[axis] >= position (lowSide, the container's lo
/// face) or x[axis] <= position.
struct MirrorPlane {
    int axis = 0;
    double position = 0;
    bool lowSide = true; ///< the wall is a lower face: the fluid lies above it along the axis
    WallSlip slip = WallSlip::NoSlip;
};

/// @brief The mirror walls of a simulation (SimulationSetup::mirror); none by default.
struct MirrorWalls {
    std::vector<MirrorPlane> planes;
    bool empty() const { return planes.empty(); }
};

/// @brief The ghosts of one step: which fluid particle each mirrors, across which planes.
template <int Dim, class Real>
class MirrorGhosts {
public:
    /// @brief Checks the walls against the box and the fluid [0, fluid) of the initial state.
    /// @throws InvalidArgument for an axis out of range or periodic, a bad position, two lower (upper) faces on one
    /// axis, a fluid particle on the wall's outer side (naming it), or a bounded axis of the box that cannot hold the
    /// ghosts (the domain must extend at least `reach` past the wall)
    static void validate(const MirrorWalls& walls, const Box<Dim, Real>& box, const Particles<Dim, Real>& p,
                         std::size_t fluid, double reach);

    /// @brief Chooses the ghosts: every fluid particle of [0, fluid) closer than `reach` to a wall, one ghost per
    /// non-empty combination of the walls near it (at most one per axis: the nearer), in particle order.
    void select(const MirrorWalls& walls, const Particles<Dim, Real>& p, std::size_t fluid, Real reach);
    std::size_t count() const { return parent_.size(); }
    /// @brief The store index of each ghost's parent, in the ghosts' order.
    std::span<const std::uint32_t> parents() const { return parent_; }

    /// @brief Resizes the store to first + count() and writes the ghosts at [first, first + count()) from their
    /// parents: positions mirrored, velocities by the walls' slip, other vectors and tensors reflected, scalars copied.
    void append(const MirrorWalls& walls, Particles<Dim, Real>& p, std::size_t first) const;

private:
    std::vector<std::uint32_t> parent_;
    std::vector<std::array<std::int8_t, Dim>> plane_; // per axis: the wall mirrored across (-1: none)
};

} // namespace sph
