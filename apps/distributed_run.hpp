#pragma once
/// @file
/// @brief `sph run` under `mpirun` (built with SPH_MPI=ON): the scene on the ranks of MPI_COMM_WORLD
/// (distributed/distributed_simulation.hpp), its snapshots gathered and written by rank 0 in the same layout as one
/// process's, the progress and the summary printed by rank 0. No checkpoints or restarts yet.
#include "apps/run_command.hpp"

namespace sph::app {

/// @brief Whether this process was started by an MPI launcher (mpirun / mpiexec: OMPI_COMM_WORLD_SIZE or PMI_SIZE set).
bool launchedByMpi();

/// @return the exit code (0, kExitFailed, kExitUnstable), the same on every rank
/// @throws BadInput, on every rank alike, for what a distributed run refuses (the scene's search, a restart, ...)
int runDistributed(const Scene& scene, const RunOptions& opt);

} // namespace sph::app
