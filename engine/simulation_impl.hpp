#pragma once
/// @file
/// @brief Simulation's private state beyond the store (its search, list, integrator, mirror ghosts and plan), shared
/// by the files that implement it (simulation.cpp, health_checks.cpp). Internal to engine/.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "engine/halo_plan.hpp"
#include "engine/pipeline_plan.hpp"
#include "engine/simulation.hpp"
#include "physics/integrated_fields.hpp"

namespace sph {

template <int Dim, class Real>
struct Simulation<Dim, Real>::Impl {
    NeighbourSearch<Dim, Real> search;
    NeighbourList list;
    AlignedVector<Real> radius;
    Integrator<Real> integrator;
    double kappa;
    double viscosity = 0;                   // largest mu of the passes, for the viscous time-step limit
    std::size_t visitedPairs = 0;           // pairs of the last evaluation run without a stored list (listFreePipeline)
    MirrorGhosts<Dim, Real> ghosts{};       // the mirror walls' ghosts of the step under way (SimulationSetup::mirror)
    std::vector<std::uint32_t> realOrder{}; // mirror walls: the search's cell order without the ghosts
    PipelinePlan plan{};                    // how evaluate() runs the passes, decided at construction
    IntegratedFields integrated{};          // what a step advances, from the passes' declarations
    HaloPlan halo{};                        // the halo exchanges of an evaluation, from the same declarations
    HaloExchanger exchanger{};              // a distributed run's exchanges (setHaloExchanger); empty: none
    std::vector<std::uint8_t> haloMarks{};  // a distributed run's halo marks (replaceDomain); empty: none
    SearchFramer framer{};                  // a distributed run's search frame (setSearchFramer); empty: none
    SearchFrame<Dim, Real> frame{};         // ... the frame of the last build
    MirrorReach mirrorReach{};              // a distributed run's reach of the mirror ghosts (setMirrorReach)
};

} // namespace sph
