/// @file
/// @brief `sph run` (apps/run_command.hpp).
#include "apps/run_command.hpp"

#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <sstream>

#include "apps/command.hpp"
#include "apps/resources.hpp"
#include "core/text.hpp"
#include "engine/run.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "verification/exact_riemann.hpp"

namespace fs = std::filesystem;

namespace sph::app {

// What a checkpoint must match to be continued: the merged scene without the keys that do not change the physics
// (where and how often to write, when to stop, the description).
std::string sceneIdentity(const Scene& scene) {
    toml::table t = scene.table;
    t.erase("output");
    t.erase("distributed"); // changes no result
    if (auto* header = t["scene"].as_table())
        for (const char* key : {"end_time", "max_steps", "description"})
            header->erase(key);
    std::ostringstream out;
    out << t;
    return out.str();
}

RunInfo runInfo(const Scene& scene, const RunOptions& opt, KernelType kernel, IntegratorType integrator,
                SearchType search, HSymmetrisation hsym) {
    RunInfo info{scene.name, std::string(kernelName(kernel)), {}, {}};
    info.extra = {{"description", scene.description},
                  {"integrator", std::string(integratorName(integrator))},
                  {"search", std::string(searchName(search))},
                  {"h_symmetrisation", std::string(hsymName(hsym))},
                  {"scene_file", fs::absolute(opt.sceneFile).string()},
                  {"scene_overrides", join(opt.sets, "\n")},
                  {"scene_toml", sceneToml(scene)}};
    info.extraNumbers = {{"end_time", scene.endTime},
                         {"max_steps", static_cast<double>(scene.maxSteps)},
                         {"threads", static_cast<double>(omp_get_max_threads())}};
    if (!opt.restart.empty()) info.extra.emplace_back("restarted_from", fs::absolute(opt.restart).string());
    return info;
}

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) {
    g_stop = 1;
}

} // namespace

void catchStopSignals(bool on) {
    g_stop = 0;
    std::signal(SIGINT, on ? onStopSignal : SIG_DFL);
    std::signal(SIGTERM, on ? onStopSignal : SIG_DFL);
}

bool stopAsked() {
    return g_stop != 0;
}

void reportInterrupted(std::int64_t step, double time, const fs::path& h5, const fs::path& checkpoint) {
    std::fprintf(stderr,
                 "sph: interrupted at step %lld (t = %.9g); the state reached is the last snapshot of %s (attribute "
                 "interrupted = 1) and the checkpoint %s (continue with --restart %s)\n",
                 static_cast<long long>(step), time, h5.string().c_str(), checkpoint.string().c_str(),
                 checkpoint.string().c_str());
}

namespace {

std::vector<std::pair<std::string, std::vector<double>>> exactProfile(const RiemannVerification& r, double xmin,
                                                                      double xmax, double t) {
    constexpr std::size_t n = 2000;
    const ExactRiemann solver(r.left, r.right, r.gamma);
    std::vector<double> x(n), rho(n), u(n), p(n), e(n);
    for (std::size_t k = 0; k < n; ++k) {
        x[k] = xmin + (xmax - xmin) * static_cast<double>(k) / static_cast<double>(n - 1);
        SampledState s{};
        if (t > 0) {
            s = solver.at(x[k], t, r.x0);
        } else { // the initial states (left up to and on the diaphragm, as on a contact)
            const GasState& g = x[k] <= r.x0 ? r.left : r.right;
            s = {g.rho, g.u, g.p, g.p / ((r.gamma - 1) * g.rho)};
        }
        rho[k] = s.rho, u[k] = s.u, p[k] = s.p, e[k] = s.e;
    }
    return {{"x", x}, {"density", rho}, {"velocity", u}, {"pressure", p}, {"internal_energy", e}};
}

constexpr const char* kCheckpointFile = "checkpoint.h5";
// A run expected to take longer than this says so after its first kTimedSteps steps (SPH_LONG_RUN_SECONDS stands in
// for it, for tests).
constexpr double kLongRunSeconds = 180;
constexpr int kTimedSteps = 3;

double longRunSeconds() {
    const char* v = std::getenv("SPH_LONG_RUN_SECONDS");
    char* end = nullptr;
    const double s = v ? std::strtod(v, &end) : 0;
    return v && end != v && *end == 0 && s >= 0 ? s : kLongRunSeconds;
}

// A run expected to take minutes says so after its first steps: the expected steps x the measured cost of one.
void announceLongRun(Progress& progress, const std::string& name, const SceneEstimate& estimate, std::int64_t step,
                     double perStep) {
    const std::int64_t left = estimate.steps - step;
    if (estimate.steps > 0 && left > 0 && perStep * static_cast<double>(left) > longRunSeconds())
        progress.summary(fmt("sph: %s: expected to take about %s more: ~%lld steps x %s per step (the first %d)%s",
                             name.c_str(), formatDuration(perStep * static_cast<double>(left)).c_str(),
                             static_cast<long long>(left), formatDuration(perStep).c_str(), kTimedSteps,
                             estimate.dtFixed ? "" : "; the steps estimated from the initial time step"));
}

template <int Dim>
void checkFields(const Scene& scene, const Simulation<Dim>& sim) {
    const auto live = sim.liveFields();
    for (const auto& f : scene.output.fields)
        if (f != "id" && std::ranges::find(live, f) == live.end())
            throw BadInput("output.fields: '" + f + "' is not a live field of this scene (live: " + join(live) + ")");
}

template <int Dim>
int runScene(const Scene& scene, const RunOptions& opt) {
    const bool tty = isatty(fileno(stderr)) != 0;
    const Progress::Mode mode = opt.quiet ? Progress::Mode::Quiet : tty ? Progress::Mode::Bar : Progress::Mode::Lines;
    auto sim = [&] {
        Phases phases(mode);
        phases.finished("parse", opt.parseSeconds);
        return makeSimulation<Dim>(scene, &phases);
    }();
    checkFields(scene, *sim);
    const auto& setup = sim->setup();
    const std::string identity = sceneIdentity(scene);
    const bool restarted = !opt.restart.empty();
    if (restarted) {
        try {
            restoreCheckpoint(opt.restart, *sim, identity);
        } catch (const std::exception& e) {
            throw BadInput(std::string("cannot restart: ") + e.what());
        }
    }
    // A restarted run writes its snapshots beside the first run's: run.h5 -> run_from_step_<N>.h5.
    fs::path h5 = opt.out / scene.output.file;
    if (restarted)
        h5.replace_filename(h5.stem().string() + "_from_step_" + std::to_string(sim->stepCount()) +
                            h5.extension().string());
    const fs::path checkpointFile = opt.out / kCheckpointFile;
    // Ctrl-C (SIGINT) or SIGTERM: finish the step under way, write the state reached (attribute interrupted = 1),
    // print the summary and exit 130, so nothing computed is lost. Installed before the output file is created, so
    // that a signal while it or the initial snapshot is written is not fatal either (the run then stops at step 0).
    catchStopSignals(true);
    std::optional<SnapshotWriter<Dim, double>> writer;
    try {
        writer.emplace(h5, runInfo(scene, opt, setup.kernel, setup.integrator, setup.search, setup.hsym),
                       scene.output.atomic);
    } catch (const std::exception& e) {
        throw BadInput(std::string("cannot create the output: ") + e.what());
    }

    Progress progress(mode);
    const std::size_t n = sim->particles().size();
    const auto& riemann = scene.verification.riemann;

    auto checkpoint = [&] {
        writeCheckpoint(checkpointFile, *sim,
                        CheckpointInfo{scene.name, identity, std::string(integratorName(setup.integrator))});
        progress.line(fmt("checkpoint: step %lld t=%.6g -> %s", static_cast<long long>(sim->stepCount()), sim->time(),
                          checkpointFile.string().c_str()));
    };

    std::int64_t lastSnapshotStep = -1;
    double lastSnapshotTime = 0;
    double ioSeconds = 0;
    auto snapshot = [&](bool failed) {
        const auto t0 = std::chrono::steady_clock::now();
        // Derived fields (summation density, pressure) at the positions being written, not half a step back.
        if (!failed) sim->synchronise();
        writer->write(sim->particles(), sim->time(), sim->stepCount(), scene.output.fields);
        if (riemann) {
            const auto x = sim->particles().component(field::position, 0);
            const auto [lo, hi] = std::minmax_element(x.begin(), x.end());
            if (lo != x.end()) writer->writeProfile("exact", exactProfile(*riemann, *lo, *hi, sim->time()));
        }
        if (failed) writer->writeSnapshotAttribute("failed", 1);
        lastSnapshotStep = sim->stepCount();
        lastSnapshotTime = sim->time();
        ioSeconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        progress.line(fmt("snapshot %zu: step %lld t=%.6g%s", writer->snapshotCount() - 1,
                          static_cast<long long>(sim->stepCount()), sim->time(), failed ? " (failed state)" : ""));
    };

    const double end = scene.endTime;
    const std::int64_t maxSteps = scene.maxSteps;
    const double interval = scene.output.interval;
    const std::int64_t every = scene.output.every;
    // Times closer than this to an output time count as on it (round-off of t += dt).
    const double tolOut = 1e-9 * interval;
    // The next output time after the current one (a restarted run starts past t = 0).
    std::int64_t nextIndex =
        interval > 0 ? static_cast<std::int64_t>(std::floor(sim->time() / interval + 1e-9)) + 1 : 1;
    auto nextOutput = [&] {
        return interval > 0 ? static_cast<double>(nextIndex) * interval : std::numeric_limits<double>::infinity();
    };

    const Totals initial = sim->totals();
    const std::int64_t evaluations0 = sim->evaluations();
    const auto start = std::chrono::steady_clock::now();
    auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
    auto fraction = [&] {
        double f = 0;
        if (std::isfinite(end)) f = sim->time() / end;
        if (maxSteps > 0) f = std::max(f, static_cast<double>(sim->stepCount()) / static_cast<double>(maxSteps));
        return f;
    };
    if (!opt.quiet && !tty)
        progress.line(fmt("sph: %s: %zu particles, %d-D, %s, %d thread(s) -> %s", scene.name.c_str(), n, Dim,
                          std::string(integratorName(setup.integrator)).c_str(), omp_get_max_threads(),
                          h5.string().c_str()));
    if (!opt.quiet && setup.relaxation) progress.line("sph: " + relaxationLine(*setup.relaxation));

    // A restarted run's first state is the checkpoint's, already in the first run's output; writing it here would
    // synchronise the derived fields and could change the adaptive step that follows (bit-identical restart).
    if (!restarted) {
        try {
            snapshot(false);
        } catch (const std::exception& e) {
            throw BadInput(std::string("cannot write the initial snapshot: ") + e.what());
        }
    }
    // A step threw: the run's file keeps every good snapshot, and the state reached is written where it can be.
    auto reportUnstable = [&](const HealthCheckFailed& e) {
        // The snapshots already written are good states; append the state reached only when it is finite, so
        // that every grid of the XDMF holds readable data.
        const std::size_t good = writer->snapshotCount() == 0 ? 0 : writer->snapshotCount() - 1;
        const long long goodStep = static_cast<long long>(lastSnapshotStep);
        const double goodTime = lastSnapshotTime;
        std::string reached = "; the state reached holds non-finite values and is not written";
        if (!e.stateFinite()) {
            // A diagnostic snapshot beside the run's file (which stays readable): the state as it failed.
            const fs::path diagnostic = opt.out / "failed_state.h5";
            try {
                SnapshotWriter<Dim, double> d(
                    diagnostic,
                    RunInfo{scene.name, std::string(kernelName(setup.kernel)), {{"failure", e.what()}}, {}});
                d.write(sim->particles(), sim->time(), sim->stepCount());
                d.writeSnapshotAttribute("failed", 1);
                reached =
                    "; the state reached holds non-finite values: it is in the diagnostic file " + diagnostic.string();
            } catch (const std::exception& w) {
                reached += std::string(" (nor could the diagnostic file be: ") + w.what() + ")";
            }
        }
        if (e.stateFinite()) {
            try {
                snapshot(true);
                reached =
                    fmt("; the state reached is snapshot %zu (attribute failed = 1)", writer->snapshotCount() - 1);
            } catch (const std::exception& w) {
                reached = std::string("; the state reached could not be written: ") + w.what();
            }
        }
        std::fprintf(stderr, "sph: error: %s became unstable: %s\n", scene.name.c_str(), e.what());
        std::fprintf(stderr, "sph: the last good state is snapshot %zu (step %lld, t = %.9g) of %s%s\n", good, goodStep,
                     goodTime, h5.string().c_str(), reached.c_str());
        return kExitUnstable;
    };
    auto reportFailed = [&](const std::exception& e) {
        std::string saved;
        try {
            snapshot(true);
            saved = fmt("; the last state is snapshot %zu of %s (attribute failed = 1)", writer->snapshotCount() - 1,
                        h5.string().c_str());
        } catch (const std::exception& w) {
            saved = std::string("; the last state could not be written: ") + w.what();
        }
        std::fprintf(stderr, "sph: error: %s failed at step %lld (t = %.9g): %s%s\n", scene.name.c_str(),
                     static_cast<long long>(sim->stepCount()), sim->time(), e.what(), saved.c_str());
        return kExitFailed;
    };
    double lastTime = sim->time();
    // A stop requested before the first step (while the initial snapshot was written) is honoured too.
    bool interrupted = stopAsked();
    const std::int64_t steps0 = sim->stepCount();
    double dt = 0;
    bool announced = false;
    // Every step: the snapshots and checkpoints due, the progress, the long-run notice; false stops the run on a
    // signal (the step under way is finished first).
    auto afterStep = [&](const Simulation<Dim>& s) {
        dt = s.time() - lastTime;
        lastTime = s.time();
        bool write = false;
        while (interval > 0 && s.time() >= nextOutput() - tolOut) {
            write = true;
            ++nextIndex;
        }
        if (every > 0 && s.stepCount() % every == 0) write = true;
        if (write) snapshot(false);
        // After the snapshot: the checkpoint holds exactly the state the run continues from.
        if (scene.output.checkpointEvery > 0 && s.stepCount() % scene.output.checkpointEvery == 0) checkpoint();
        const double wall = elapsed();
        progress.update(fraction(), s.stepCount(), s.time(), dt,
                        wall > 0 ? static_cast<double>(n) * static_cast<double>(s.stepCount()) / wall : 0);
        // After the first few steps, a run expected to take minutes says so: the expected steps x their cost.
        if (!announced && s.stepCount() - steps0 >= kTimedSteps) {
            announced = true;
            announceLongRun(progress, scene.name, opt.estimate, s.stepCount(),
                            (wall - ioSeconds) / static_cast<double>(s.stepCount() - steps0));
        }
        return !stopAsked();
    };
    const std::int64_t stepsLeft = maxSteps > 0 ? maxSteps - sim->stepCount() : 0;
    if (!interrupted && (maxSteps <= 0 || stepsLeft > 0)) {
        try {
            runUntil(*sim, end, afterStep, stepsLeft, nextOutput);
        } catch (const HealthCheckFailed& e) {
            progress.clear();
            return reportUnstable(e);
        } catch (const std::exception& e) {
            progress.clear();
            return reportFailed(e);
        }
        interrupted = stopAsked() && !reachedEnd(sim->time(), end) && (maxSteps <= 0 || sim->stepCount() < maxSteps);
    }
    if (lastSnapshotStep != sim->stepCount()) snapshot(false);
    if (interrupted) writer->writeSnapshotAttribute("interrupted", 1);
    // Interrupted: always a checkpoint to continue from; at the end of a checkpointing run, one to extend it from.
    if (interrupted || scene.output.checkpointEvery > 0) checkpoint();
    catchStopSignals(false);
    const double wall = elapsed();
    const double steps = static_cast<double>(sim->stepCount());
    progress.update(fraction(), sim->stepCount(), sim->time(), dt, wall > 0 ? double(n) * steps / wall : 0, true);
    progress.clear();

    const double evaluations = static_cast<double>(sim->evaluations() - evaluations0);
    const Totals last = sim->totals();
    const double dp = std::hypot(last.momentum[0] - initial.momentum[0], last.momentum[1] - initial.momentum[1],
                                 last.momentum[2] - initial.momentum[2]);
    // A drift relative to the initial total, or absolute where that total is 0 (a fluid at rest without a body force).
    auto drift = [](double a, double b) {
        return b != 0 ? fmt("relative drift %+.2e", (a - b) / std::abs(b)) : fmt("drift %+.3e from 0", a - b);
    };
    progress.summary(fmt("sph: %s: %lld steps to t = %.6g in %s (%s writing %zu snapshots to %s)", scene.name.c_str(),
                         static_cast<long long>(sim->stepCount()), sim->time(), formatDuration(wall).c_str(),
                         formatDuration(ioSeconds).c_str(), writer->snapshotCount(), h5.string().c_str()));
    progress.summary(fmt("  %zu particles, %d thread(s): %s particle-steps/s, %s pair interactions/s (%zu pairs, %.0f "
                         "evaluations)",
                         n, sim->stepThreads(), formatRate(wall > 0 ? double(n) * steps / wall : 0).c_str(),
                         formatRate(wall > 0 ? double(sim->pairCount()) * evaluations / wall : 0).c_str(),
                         sim->pairCount(), evaluations));
    progress.summary(
        fmt("  mass     %.10g -> %.10g (%s)", initial.mass, last.mass, drift(last.mass, initial.mass).c_str()));
    auto vec = [](const std::array<double, 3>& v) {
        std::string s = "[";
        for (int d = 0; d < Dim; ++d)
            s += fmt(d ? ", %.4e" : "%.4e", v[static_cast<std::size_t>(d)]);
        return s + "]";
    };
    // Fixed walls and a body force exchange momentum with the fluid: then the change is that exchange, not a drift.
    // Walls: fixed wall particles, mirror planes, or a pass acting through wall blocks (repulsive wall points).
    bool wallPass = false;
    for (const auto& pass : sim->setup().passes)
        std::visit(
            [&](const auto& p) {
                wallPass = wallPass || requires {
                    std::decay_t<decltype(p)>::wallBoundary;
                };
            },
            pass);
    const bool walls = sim->setup().boundaryCount > 0 || !sim->setup().mirror.empty() || wallPass;
    const bool force = last.potential != 0 || initial.potential != 0;
    const std::string with = walls && force ? "the fixed walls and the body force"
                             : walls        ? "the fixed walls"
                                            : "the body force";
    progress.summary(fmt("  momentum %s -> %s (%s %.2e)", vec(initial.momentum).c_str(), vec(last.momentum).c_str(),
                         walls || force ? ("exchanged with " + with + ": |change| =").c_str() : "|drift|", dp));
    progress.summary(fmt("  energy   %.10g -> %.10g (kinetic %.6g + internal %.6g + potential %.6g; %s)",
                         initial.energy(), last.energy(), last.kinetic, last.internal, last.potential,
                         drift(last.energy(), initial.energy()).c_str()));
    if (sim->setup().walls.active(Dim))
        progress.summary(fmt("  walls    %lld crossing(s) stopped by the wall guard (0 = the wall treatment held)",
                             static_cast<long long>(sim->wallCrossings())));
    // What the run took against the estimate (docs/running.md: the estimate).
    const double peak = peakResidentBytes() - opt.baselineBytes;
    const double est = static_cast<double>(opt.estimate.memory.peak());
    progress.summary(fmt("  memory   %s peak resident above the start (estimated %s: measured / estimated %.2f)",
                         formatBytes(peak).c_str(), formatBytes(est).c_str(), est > 0 ? peak / est : 0));
    fs::path xmf = h5, snapshots = h5;
    xmf.replace_extension(".xmf");
    snapshots.replace_extension(".snapshots");
    auto bytes = [](const fs::path& f) {
        std::error_code ec;
        const auto size = fs::file_size(f, ec);
        return ec ? 0.0 : static_cast<double>(size);
    };
    const double disk = directoryBytes(snapshots) + bytes(h5) + bytes(xmf) + bytes(checkpointFile);
    progress.summary(fmt("  output   %s on disk (estimated %s for %lld snapshot(s): measured / estimated %.2f)",
                         formatBytes(disk).c_str(), formatBytes(double(opt.estimate.outputBytes)).c_str(),
                         static_cast<long long>(opt.estimate.snapshots),
                         opt.estimate.outputBytes ? disk / double(opt.estimate.outputBytes) : 0));
    if (interrupted) {
        reportInterrupted(sim->stepCount(), sim->time(), h5, checkpointFile);
        return kExitInterrupted;
    }
    return 0;
}

} // namespace

int runCommand(const Scene& scene, const RunOptions& opt) {
    return dispatchDimension(scene.dimension, [&](auto d) { return runScene<decltype(d)::value>(scene, opt); });
}

} // namespace sph::app
