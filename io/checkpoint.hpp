#pragma once
/// @file
/// @brief Checkpoints: one HDF5 file holding everything a run needs to continue bit for bit (Simulation::restore).
///
/// Layout (all numbers little-endian; fields in full precision, float64 for Real = double):
///
///     /                     attributes: format = "sph checkpoint" (string), format_version (int64), dimension (int32),
///                                       sph_version, scene (name), scene_identity (the scene TOML without the keys
///                                       that do not change the physics: [output], scene.end_time, max_steps,
///                                       description), integrator (name), and the carried state (CarriedState):
///                                       time, step, evaluations, wall_crossings, rates_current,
///                                       integrator_started, suggested_dt, rejected_steps, first_dt, last_dt,
///                                       initial_neighbours
///     /particles/<field>    every live field in store order: N (scalar), N x Dim (vector), N x Dim x Dim (tensor)
///     /particles/id         N, int64
///     /search_order         M, uint32 (M = N or 0): the cell order of the last neighbour-search build
///
/// The file is written to a temporary beside it (`<name>.tmp.<pid>`), flushed to disk (fsync) and renamed over
/// `<name>`, so a run killed while writing leaves the previous checkpoint whole; the temporary is removed on failure.
#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/simulation.hpp"

namespace sph {

/// @brief What a checkpoint says about the run it belongs to.
struct CheckpointInfo {
    std::string scene;         ///< the scene name
    std::string sceneIdentity; ///< compared on restart: a checkpoint continues only the scene it was written by
    std::string integrator;    ///< the integrator's name (written; read back for messages)
};

/// @brief A checkpoint read back: the store, the carried state and the run's identity.
template <int Dim, class Real = double>
struct Checkpoint {
    Particles<Dim, Real> particles;
    CarriedState state;
    CheckpointInfo info;
};

/// @brief Writes sim's store and carried state atomically to `file` (see the file comment), creating its directory.
/// @throws Error naming the file and what failed (a directory that cannot be created, a full disk, ...); the previous
/// file, if any, is then unchanged
template <int Dim, class Real>
void writeCheckpoint(const std::filesystem::path& file, const Simulation<Dim, Real>& sim, const CheckpointInfo& info);

/// @brief As above, from a store and a carried state (a distributed run's, gathered: distributed/).
template <int Dim, class Real>
void writeCheckpoint(const std::filesystem::path& file, const Particles<Dim, Real>& particles,
                     const CarriedState& state, const CheckpointInfo& info);

/// @brief Reads a checkpoint written by writeCheckpoint.
/// @throws InvalidArgument if the file is not HDF5, not an sph checkpoint (no format = "sph checkpoint"), of another
/// format version or of another dimension; Error if it cannot be opened or a dataset is missing or misshapen
template <int Dim, class Real = double>
Checkpoint<Dim, Real> readCheckpoint(const std::filesystem::path& file);

/// @brief Reads a checkpoint and restores sim from it (Simulation::restore).
/// @param file the checkpoint
/// @param sim a simulation built from the same scene (setup) as the checkpointed one
/// @param expectedIdentity when not empty, the checkpoint's scene identity must equal it
/// @throws InvalidArgument as readCheckpoint, for another scene (naming both), or from Simulation::restore
template <int Dim, class Real>
CheckpointInfo restoreCheckpoint(const std::filesystem::path& file, Simulation<Dim, Real>& sim,
                                 const std::string& expectedIdentity = {});

} // namespace sph
