#pragma once
/// @file
/// @brief Particle packing before a run: moves chosen particles until the kernel sum sum_j V_j W_ij is uniform, so a
/// scene can start from a disordered but smooth arrangement instead of a lattice. A lattice has rows of particles on
/// the streamlines of a flow; the Taylor-Green vortex packs the rows on its separatrices into lines, and an unrelaxed
/// jitter gives the summation density (and so the pressure) a noise of the jitter's size. Adami, Hu & Adams (2013)
/// start their Taylor-Green runs from such a relaxed arrangement; Colagrossi et al. (2012) describe the packing.
#include <cstddef>
#include <functional>
#include <span>

#include "core/box.hpp"
#include "core/particles.hpp"
#include "kernels/kernel.hpp"
#include "physics/pair_loop.hpp"

namespace sph {

/// @brief How long and how hard to relax.
struct RelaxationSettings {
    /// The most iterations (each one neighbour search and one shift).
    int steps = 500;
    /// The shift of one iteration, dx_i = -coefficient h_i^2 grad C_i, C_i = sum_j V_j W_ij (Lind et al. 2012's
    /// Fickian shift, the gradient descent of sum_ij V_j W_ij). Stable below about 0.5 for the kernels at h = dx.
    double coefficient = 0.1;
    /// Stop once the root-mean-square of C_i - 1 over the moving particles is below this.
    double tolerance = 1e-5;

    /// @throws InvalidArgument naming the key (relaxation.steps, .coefficient, .tolerance) and the allowed range.
    void validate() const;
};

/// @brief What the relaxation did.
struct RelaxationReport {
    int steps = 0;           ///< iterations taken
    double initialError = 0; ///< root-mean-square of C_i - 1 over the moving particles, before
    double finalError = 0;   ///< the same, after
    double largestShift = 0; ///< the largest total displacement of a particle (minimum image), in units of its h
};

/// @brief Relaxes the particles i with movable[i] != 0; the others (walls, other blocks) stay put but count in C.
/// V_j = m_j / rho_j from the store (the generator's nominal volume). Positions on periodic axes are wrapped; a moved
/// particle is kept inside the box on a bounded axis. Nothing else in the store changes: the caller re-evaluates the
/// fields that depend on position (a velocity field, the hydrostatic density).
/// `onProgress`, when given, is called after each iteration with the share of the most iterations taken (the run stops
/// sooner when the error reaches the tolerance).
/// @throws InvalidArgument if movable has the wrong size; InvalidState if a position becomes non-finite.
template <int Dim>
RelaxationReport relaxParticles(Particles<Dim>& particles, std::span<const char> movable, const Box<Dim>& box,
                                KernelType kernel, HSymmetrisation hsym, const RelaxationSettings& settings,
                                const std::function<void(double fraction)>& onProgress = {});

} // namespace sph
