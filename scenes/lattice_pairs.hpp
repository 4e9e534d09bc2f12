#pragma once
/// @file
/// @brief Neighbour pairs of point sets made of lattice boxes, counted without placing a point: the pairs (i, j),
/// i != j, with |x_i - x_j| < max(R_i, R_j) (the search's pair rule). Internal to scenes/ (the scene estimate).
///
/// A block is a signed sum of boxes: a lattice block is one box, a container is its grown box minus its inside, a
/// union of boxes the boxes. Pairs are bilinear in the sets, so they add up with the signs. Two boxes on one lattice
/// (same steps, origins a whole number of steps apart) are counted exactly: per axis the displacements are
/// offset + k step with a multiplicity that is the overlap of two index ranges, and the pairs are the sum over the
/// displacement vectors inside the ball. Other pairs of boxes (different spacings, random clouds) are counted as
/// uniform densities: the integral over the ball of the product of the per-axis overlap lengths (a quadrature to a
/// few per cent).
#include <array>
#include <cstdint>
#include <vector>

namespace sph::scene_detail {

struct LatticeBox {
    std::array<double, 3> origin{0, 0, 0};  // the first point (lattice) or the low corner (cloud)
    std::array<double, 3> step{1, 1, 1};    // lattice spacing per axis (cloud: extent / points per axis)
    std::array<std::int64_t, 3> n{1, 1, 1}; // points per axis (lattice)
    std::array<double, 3> extent{0, 0, 0};  // cloud: the extent from origin (its density is 1 / step per axis)
    double weight = 1;                      // +1, or -1 for a hole (a container's inside)
    double radius = 0;                      // support radius of its particles (kappa h x the search scale)
    bool cloud = false;                     // random: a uniform density, not lattice points
    std::int64_t points() const { return n[0] * n[1] * n[2]; } // lattice
};

/// @brief The pairs (i in a, j in b) within max(a.radius, b.radius), i != j, times both weights. period[d] > 0
/// on a periodic axis (the minimum image: radii below half the period).
double countPairs(const LatticeBox& a, const LatticeBox& b, int dim, const std::array<double, 3>& period);

/// @brief Rows of the set `rows` against every box of `all`: sum over pairs.
double countPairs(const std::vector<LatticeBox>& rows, const std::vector<LatticeBox>& all, int dim,
                  const std::array<double, 3>& period);

} // namespace sph::scene_detail
