#pragma once
/// @file
/// @brief `sph run` under `mpirun` (built with SPH_MPI=ON): the scene on the ranks of MPI_COMM_WORLD
/// (distributed/distributed_simulation.hpp), its snapshots gathered and written by rank 0 in the same layout as one
/// process's, the progress and the summary printed by rank 0; checkpoints gathered and written by rank 0 in the
/// format of one process's, and restarts from one on any number of ranks (or from one process's). SIGINT / SIGTERM
/// are not caught: the launcher ends the ranks.
#include "apps/run_command.hpp"

namespace sph::app {

/// @brief Whether this process was started by an MPI launcher (mpirun / mpiexec: OMPI_COMM_WORLD_SIZE or PMI_SIZE set).
bool launchedByMpi();

/// @return the exit code (0, kExitFailed, kExitUnstable), the same on every rank
/// @throws BadInput, on every rank alike, for what a distributed run refuses (the scene's search, ...) and for a
/// checkpoint that cannot be continued
int runDistributed(const Scene& scene, const RunOptions& opt);

} // namespace sph::app
