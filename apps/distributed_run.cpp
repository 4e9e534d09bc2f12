/// @file
/// @brief `sph run` under mpirun (apps/distributed_run.hpp).
#include "apps/distributed_run.hpp"

#include <mpi.h>
#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <limits>
#include <optional>

#include "apps/command.hpp"
#include "apps/resources.hpp"
#include "core/text.hpp"
#include "distributed/agreement.hpp"
#include "distributed/distributed_output.hpp"
#include "distributed/distributed_simulation.hpp"
#include "engine/run.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"

namespace fs = std::filesystem;

namespace sph::app {

bool launchedByMpi() {
    return std::getenv("OMPI_COMM_WORLD_SIZE") != nullptr || std::getenv("PMI_SIZE") != nullptr;
}

namespace {

// Whether any rank was asked to stop (mpirun passes SIGINT and SIGTERM on to every rank, but not at one instant):
// every rank stops after the same step. Collective.
bool stopRequested() {
    int stop = stopAsked() ? 1 : 0;
    MPI_Allreduce(MPI_IN_PLACE, &stop, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
    return stop != 0;
}

template <int Dim>
int runScene(const Scene& scene, const RunOptions& opt) {
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    const bool root = rank == 0;
    const std::string identity = sceneIdentity(scene);
    const bool restarted = !opt.restart.empty();
    const bool tty = root && isatty(fileno(stderr)) != 0;
    const Progress::Mode mode = opt.quiet || !root ? Progress::Mode::Quiet
                                : tty              ? Progress::Mode::Bar
                                                   : Progress::Mode::Lines;
    Progress progress(mode);
    std::optional<DistributedSimulation<Dim>> sim;
    try {
        SimulationSetup<Dim> whole = buildSetup<Dim>(scene);
        const DistributedSettings settings{scene.distributed.rebalanceImbalance, scene.distributed.haloMargin};
        if (restarted) {
            // Every rank reads the checkpoint, whichever number of ranks (or one process) wrote it; a rank that
            // cannot read it (another file system, a damaged copy) stops every rank with its message.
            Checkpoint<Dim> c;
            try {
                c = collectively(MPI_COMM_WORLD, [&] { return readCheckpoint<Dim>(opt.restart); });
            } catch (const Error& e) {
                throw BadInput(std::string("cannot restart: ") + e.what());
            }
            if (c.info.sceneIdentity != identity)
                throw BadInput("cannot restart: " + opt.restart.string() + " is a checkpoint of scene '" +
                               c.info.scene + "' with other physics than '" + scene.name + "'");
            whole.particles = std::move(c.particles);
            sim.emplace(std::move(whole), c.state, MPI_COMM_WORLD, settings);
        } else {
            sim.emplace(std::move(whole), MPI_COMM_WORLD, settings);
        }
    } catch (const InvalidArgument& e) {
        throw BadInput("scene '" + scene.name + "': " + e.what());
    }
    const SimulationSetup<Dim>& setup = sim->domain().setup();
    // A restarted run writes its snapshots beside the first run's: run.h5 -> run_from_step_<N>.h5.
    fs::path h5 = opt.out / scene.output.file;
    if (restarted)
        h5.replace_filename(h5.stem().string() + "_from_step_" + std::to_string(sim->stepCount()) +
                            h5.extension().string());
    const fs::path checkpointFile = opt.out / "checkpoint.h5";
    // SIGINT or SIGTERM (mpirun passes either on to the ranks as SIGTERM): as in one process, finish the step under
    // way, write the state reached (interrupted = 1) and a checkpoint, and exit 130. mpirun kills the ranks
    // odls_base_sigkill_timeout seconds after passing the signal on (OpenMPI's default: 1 s), so a run that must
    // write a large state needs a longer one: OMPI_MCA_odls_base_sigkill_timeout=60 mpirun ... (docs/distributed.md).
    catchStopSignals(true);
    auto checkpoint = [&] { // collective: every rank writes its share of the rows
        writeCheckpoint(checkpointFile, *sim,
                        CheckpointInfo{scene.name, identity, std::string(integratorName(setup.integrator))});
        progress.line(fmt("checkpoint: step %lld t=%.6g -> %s", static_cast<long long>(sim->stepCount()), sim->time(),
                          checkpointFile.string().c_str()));
    };
    std::optional<DistributedSnapshotWriter<Dim>> writer;
    try {
        RunInfo info = runInfo(scene, opt, setup.kernel, setup.integrator, setup.search, setup.hsym);
        info.extraNumbers.emplace_back("ranks", static_cast<double>(ranks));
        writer.emplace(h5, info, MPI_COMM_WORLD, scene.output.atomic);
    } catch (const Error& e) {
        throw BadInput(std::string("cannot create the output: ") + e.what());
    }

    double ioSeconds = 0;
    DistributedEvents logged = sim->events(); // what the log has said of the domains' moves
    std::int64_t lastSnapshotStep = -1;
    // Collective: every rank writes its share of the rows.
    auto snapshot = [&](bool synchronise, bool failed) {
        const auto t0 = std::chrono::steady_clock::now();
        if (synchronise) sim->synchronise();
        writer->write(*sim, scene.output.fields);
        if (failed) writer->writeSnapshotAttribute("failed", 1);
        // With the domains' moves since the last snapshot (every rank has the counts).
        const DistributedEvents now = sim->events();
        const std::string moved = ranks > 1
                                      ? fmt("; since the last: %lld rebuilds of the domains, %lld particles migrated",
                                            static_cast<long long>(now.rebuilds - logged.rebuilds),
                                            static_cast<long long>(now.migrated - logged.migrated))
                                      : std::string();
        logged = now;
        progress.line(fmt("snapshot %zu: step %lld t=%.6g%s%s", writer->snapshotCount() - 1,
                          static_cast<long long>(sim->stepCount()), sim->time(), failed ? " (failed state)" : "",
                          writer->snapshotCount() > 1 ? moved.c_str() : ""));
        lastSnapshotStep = sim->stepCount();
        ioSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    };
    const double end = scene.endTime, interval = scene.output.interval;
    const std::int64_t maxSteps = scene.maxSteps, every = scene.output.every;
    const double tolOut = 1e-9 * interval;
    std::int64_t nextIndex =
        interval > 0 ? static_cast<std::int64_t>(std::floor(sim->time() / interval + 1e-9)) + 1 : 1;
    auto nextOutput = [&] {
        return interval > 0 ? static_cast<double>(nextIndex) * interval : std::numeric_limits<double>::infinity();
    };
    std::uint64_t owned = sim->ownedCount(), n = 0;
    MPI_Allreduce(&owned, &n, 1, MPI_UINT64_T, MPI_SUM, MPI_COMM_WORLD);
    if (!opt.quiet && root && !tty)
        progress.line(fmt("sph: %s: %zu particles, %d-D, %s, %d rank(s) x %d thread(s) -> %s", scene.name.c_str(), n,
                          Dim, std::string(integratorName(setup.integrator)).c_str(), ranks, omp_get_max_threads(),
                          h5.string().c_str()));
    if (!opt.quiet)
        for (const std::string& note : sim->notes())
            progress.summary("sph: " + note);
    const Totals initial = sim->totals();
    // A restarted run's first state is the checkpoint's, already in the first run's output (and synchronising it
    // would change the derived fields the next step reads).
    if (!restarted) snapshot(true, false);
    const std::int64_t steps0 = sim->stepCount();
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    double lastTime = sim->time();
    bool interrupted = stopRequested(); // asked while the first snapshot was written: stop at the first step
    try {
        while (!interrupted && !reachedEnd(sim->time(), end) && (maxSteps <= 0 || sim->stepCount() < maxSteps)) {
            const double t = sim->time();
            const double toEnd = std::isfinite(end) ? end - t : std::numeric_limits<double>::infinity();
            const std::int64_t cuts = sim->events().rebalances;
            sim->step(std::min(toEnd, nextOutput() - t));
            if (sim->events().rebalances > cuts)
                progress.line(fmt("repartition at step %lld (t=%.6g): the largest domain's work was %.4g times the "
                                  "mean (distributed.rebalance_imbalance = %.6g); the partition is cut again by it",
                                  static_cast<long long>(sim->stepCount()), sim->time(), sim->events().imbalance,
                                  scene.distributed.rebalanceImbalance));
            bool write = false;
            while (interval > 0 && sim->time() >= nextOutput() - tolOut) {
                write = true;
                ++nextIndex;
            }
            if (every > 0 && sim->stepCount() % every == 0) write = true;
            if (write) snapshot(true, false);
            // After the snapshot: the checkpoint holds exactly the state the run continues from.
            if (scene.output.checkpointEvery > 0 && sim->stepCount() % scene.output.checkpointEvery == 0) checkpoint();
            const double wall = elapsed();
            double fraction = std::isfinite(end) ? sim->time() / end : 0;
            if (maxSteps > 0) fraction = std::max(fraction, double(sim->stepCount()) / double(maxSteps));
            progress.update(fraction, sim->stepCount(), sim->time(), sim->time() - lastTime,
                            wall > 0 ? double(n) * double(sim->stepCount() - steps0) / wall : 0);
            lastTime = sim->time();
            interrupted =
                stopRequested() && !reachedEnd(sim->time(), end) && (maxSteps <= 0 || sim->stepCount() < maxSteps);
        }
    } catch (const HealthCheckFailed& e) { // thrown on every rank alike (DistributedSimulation::step)
        progress.clear();
        if (e.stateFinite()) snapshot(false, true);
        if (root)
            std::fprintf(stderr, "sph: unstable: %s%s\n", e.what(),
                         e.stateFinite() ? "; the state reached is the last snapshot (attribute failed = 1)" : "");
        return kExitUnstable;
    }
    if (lastSnapshotStep != sim->stepCount()) snapshot(true, false);
    if (interrupted) writer->writeSnapshotAttribute("interrupted", 1);
    // Interrupted: always a checkpoint to continue from; at the end of a checkpointing run, one to extend it from.
    if (interrupted || scene.output.checkpointEvery > 0) checkpoint();
    catchStopSignals(false);
    progress.clear();
    const double wall = elapsed();
    const Totals last = sim->totals();
    const DistributedTraffic traffic = sim->traffic();
    progress.summary(fmt("sph: %s: %lld steps to t = %.6g in %s (%s writing %zu snapshots to %s)", scene.name.c_str(),
                         static_cast<long long>(sim->stepCount()), sim->time(), formatDuration(wall).c_str(),
                         formatDuration(ioSeconds).c_str(), writer->snapshotCount(), h5.string().c_str()));
    progress.summary(fmt("  %zu particles on %d rank(s) x %d thread(s): %s particle-steps/s; %lld halo particles now, "
                         "%lld migrations, %lld repartitions",
                         n, ranks, omp_get_max_threads(),
                         formatRate(wall > 0 ? double(n) * double(sim->stepCount() - steps0) / wall : 0).c_str(),
                         static_cast<long long>(traffic.haloParticles), static_cast<long long>(traffic.migrated),
                         static_cast<long long>(traffic.rebalances)));
    const double bytes = double(sim->memoryBytes());
    progress.summary(fmt("  memory   %s in the ranks' stores, lists and searches: %.0f bytes per particle, halos "
                         "included",
                         formatBytes(bytes).c_str(), n ? bytes / double(n) : 0.0));
    progress.summary(fmt("  mass     %.10g -> %.10g", initial.mass, last.mass));
    progress.summary(fmt("  energy   %.10g -> %.10g (kinetic %.6g + internal %.6g + potential %.6g)", initial.energy(),
                         last.energy(), last.kinetic, last.internal, last.potential));
    if (interrupted) {
        if (root) reportInterrupted(sim->stepCount(), sim->time(), h5, checkpointFile);
        return kExitInterrupted;
    }
    return 0;
}

} // namespace

int runDistributed(const Scene& scene, const RunOptions& opt) {
    return dispatchDimension(scene.dimension, [&](auto d) { return runScene<decltype(d)::value>(scene, opt); });
}

} // namespace sph::app
