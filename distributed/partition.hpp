#pragma once
/// @file
/// @brief The decomposition of a distributed run: Zoltan's recursive coordinate bisection (RCB) of the particles'
/// positions into one domain per rank, kept as its cuts, so that any point has an owner (Zoltan_LB_Point_PP_Assign)
/// and any box the ranks whose domains it meets (Zoltan_LB_Box_PP_Assign). Built with SPH_MPI=ON only.
#include <mpi.h>

#include <array>
#include <cstdint>
#include <span>
#include <vector>

struct Zoltan_Struct;

namespace sph {

template <int Dim>
class Partition {
public:
    /// @brief Cuts the points that every rank passes (its share of them: positions by axis, one weight each, e.g.
    /// the neighbour count) into one domain per rank of `comm`, each of about the same total weight. Collective.
    /// @throws InvalidState when Zoltan fails (its return code named)
    Partition(MPI_Comm comm, const std::array<std::span<const double>, Dim>& x, std::span<const double> weight);
    ~Partition();
    Partition(const Partition&) = delete;
    Partition& operator=(const Partition&) = delete;

    /// @brief The rank whose domain holds point x (points on a cut go to one side, the same on every rank).
    int owner(const std::array<double, Dim>& x) const;
    /// @brief Appends to `out` the ranks whose domains meet the box [lo, hi] (unsorted, no repeats).
    void ranksMeeting(const std::array<double, Dim>& lo, const std::array<double, Dim>& hi,
                      std::vector<int>& out) const;
    /// @brief Whether the box [lo, hi] lies strictly inside this rank's domain (Zoltan_RCB_Box): then no other domain
    /// meets it and its points are this rank's, which spares owner() and ranksMeeting() for most particles.
    bool insideOwnDomain(const std::array<double, Dim>& lo, const std::array<double, Dim>& hi) const {
        for (std::size_t d = 0; d < static_cast<std::size_t>(Dim); ++d)
            if (!(lo[d] > ownLo_[d] && hi[d] < ownHi_[d])) return false;
        return true;
    }

private:
    Zoltan_Struct* zz_ = nullptr;
    mutable std::vector<int> procs_, parts_;    // scratch of ranksMeeting
    std::array<double, Dim> ownLo_{}, ownHi_{}; // this rank's domain (empty when Zoltan cannot say)
};

} // namespace sph
