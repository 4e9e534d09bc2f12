#pragma once
/// @file
/// @brief `sph run`: a scene run to its end on runUntil (engine/run.hpp), its snapshots, checkpoints, progress and
/// summary; failures reported with the last good state kept, SIGINT / SIGTERM finishing the step under way.
#include <filesystem>
#include <string>
#include <vector>

#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_estimate.hpp"

namespace sph::app {

struct RunOptions {
    std::filesystem::path sceneFile;
    std::filesystem::path out;
    std::vector<std::string> sets;
    bool quiet = false;
    std::filesystem::path restart; // a checkpoint to continue from
    double parseSeconds = 0;
    double baselineBytes = 0; // resident memory before the build (the estimate's reference)
    SceneEstimate estimate;
};

/// @brief What a checkpoint must match to be continued: the merged scene without the keys that do not change the
/// physics (where and how often to write, when to stop, the description).
std::string sceneIdentity(const Scene& scene);

/// @brief The attributes a run's output file carries (io/snapshot_writer.hpp): the scene, its methods, the file and
/// overrides it came from, its TOML, the end, the threads, the checkpoint a restart continues.
RunInfo runInfo(const Scene& scene, const RunOptions& opt, KernelType kernel, IntegratorType integrator,
                SearchType search, HSymmetrisation hsym);

/// @return the exit code: 0, kExitFailed, kExitUnstable or kExitInterrupted (apps/command.hpp)
/// @throws BadInput for a scene that cannot be built, a refused restart or an output that cannot be created
int runCommand(const Scene& scene, const RunOptions& opt);

/// @brief SIGINT and SIGTERM ask the run to stop after the step under way (on: from now, the request cleared; off:
/// the default actions again). Shared by the run in one process and on MPI ranks.
void catchStopSignals(bool on);
/// @brief Whether SIGINT or SIGTERM arrived since catchStopSignals(true).
bool stopAsked();
/// @brief The last line of an interrupted run: where its state reached is, and how to continue it.
void reportInterrupted(std::int64_t step, double time, const std::filesystem::path& h5,
                       const std::filesystem::path& checkpoint);

} // namespace sph::app
