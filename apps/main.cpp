/// @file
/// @brief The `sph` command: run a scene, list the built-in scenes, describe a scene.
///
///   sph run SCENE [--out DIR] [--set key=value ...] [--threads N] [--quiet] [--restart CHECKPOINT] [--force]
///   sph list
///   sph info SCENE [--set key=value ...] [--build]
///   sph --version
///
/// Exit codes: 0 success; 1 the run failed (a step threw: the last state is written, flagged `failed = 1`);
/// 2 bad input (command line, scene file, setup, output location); 3 the run became unstable (a health check of the
/// engine failed: a non-finite value, a particle leaving the domain, an energy jump or a collapsing time step; the
/// snapshots written before stay as they were, the state reached is appended flagged `failed = 1` when it is finite);
/// 130 interrupted by SIGINT or SIGTERM (the step under way is finished, the state reached written as the last
/// snapshot, flagged `interrupted = 1`, and as the checkpoint `DIR/checkpoint.h5`, which `sph run SCENE --restart`
/// continues).
#include <CLI/CLI.hpp>
#include <omp.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/progress.hpp"
#include "apps/resources.hpp"
#include "core/error.hpp"
#include "core/text.hpp"
#include "engine/pipeline_plan.hpp"
#include "engine/simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_catalogue.hpp"
#include "scenes/scene_estimate.hpp"
#include "verification/exact_riemann.hpp"

#ifndef SPH_VERSION
#define SPH_VERSION "unknown"
#endif

namespace fs = std::filesystem;
using namespace sph;
using app::Progress;

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitBadInput = 2;
constexpr int kExitUnstable = 3;
constexpr int kExitInterrupted = 130; // 128 + SIGINT, the shell convention

volatile std::sig_atomic_t g_stop = 0;
extern "C" void onStopSignal(int) {
    g_stop = 1;
}

/// Bad input: reported, exit code 2.
struct BadInput : std::runtime_error {
    using std::runtime_error::runtime_error;
};

std::string fmt(const char* format, auto... args) {
    const int n = std::snprintf(nullptr, 0, format, args...);
    std::string s(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
    std::snprintf(s.data(), s.size(), format, args...);
    s.pop_back();
    return s;
}

std::string relaxationLine(const sph::RelaxationReport& r) {
    return fmt("relaxed the particles in %d iteration(s): kernel-sum error (rms of sum_j V_j W_ij - 1) %.3g -> %.3g, "
               "largest shift %.3g h",
               r.steps, r.initialError, r.finalError, r.largestShift);
}

// ---- built-in scenes ---------------------------------------------------------------------------------------------

std::vector<fs::path> builtinDirs() {
    std::vector<fs::path> dirs;
#ifdef SPH_SCENES_DIR
    dirs.emplace_back(SPH_SCENES_DIR);
#endif
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "scenes");
    if (!ec) dirs.push_back(exe.parent_path().parent_path() / "share" / "sph" / "scenes"); // cmake --install
    std::vector<fs::path> existing;
    for (const auto& d : dirs)
        if (fs::is_directory(d, ec) && std::ranges::find(existing, d) == existing.end()) existing.push_back(d);
    return existing;
}

/// Every built-in scene, by group then name (scenes/scene_catalogue.hpp), the first directory winning.
std::vector<CatalogueEntry> builtinScenes() {
    const auto dirs = builtinDirs();
    return findScenes(dirs);
}

fs::path resolveScene(const std::string& arg) {
    const fs::path p(arg);
    std::error_code ec;
    if (fs::is_regular_file(p, ec)) return p;
    const auto builtins = builtinScenes();
    if (p.parent_path().empty()) {
        const std::string stem = p.extension() == ".toml" ? p.stem().string() : arg;
        for (const auto& s : builtins)
            if (s.name == stem) return s.file;
    }
    std::string names;
    for (const auto& s : builtins)
        names += (names.empty() ? "" : ", ") + s.name;
    throw BadInput("no scene file '" + arg + "' and no built-in scene of that name (built-in: " +
                   (names.empty() ? "none found" : names) + "; see `sph list`)");
}

// ---- descriptions ------------------------------------------------------------------------------------------------

// "name (parameters)": each pass describes its own parameters.
std::string describePass(const Pass& pass) {
    const std::string params = std::visit([](const auto& p) { return p.describe(); }, pass);
    return std::string(passName(pass)) + (params.empty() ? "" : " (" + params + ")");
}

// ---- the exact Riemann profile -----------------------------------------------------------------------------------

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

// ---- run ---------------------------------------------------------------------------------------------------------

struct RunOptions {
    fs::path sceneFile;
    fs::path out;
    std::vector<std::string> sets;
    bool quiet = false;
    fs::path restart; // a checkpoint to continue from
    double parseSeconds = 0;
    double baselineBytes = 0; // resident memory before the build (the estimate's reference)
    SceneEstimate estimate;
};

constexpr const char* kCheckpointFile = "checkpoint.h5";
// A run expected to take longer than this says so after its first kTimedSteps steps.
constexpr double kLongRunSeconds = 180;
constexpr int kTimedSteps = 3;

// What a checkpoint must match to be continued: the merged scene without the keys that do not change the physics
// (where and how often to write, when to stop, the description).
std::string sceneIdentity(const Scene& scene) {
    toml::table t = scene.table;
    t.erase("output");
    if (auto* header = t["scene"].as_table())
        for (const char* key : {"end_time", "max_steps", "description"})
            header->erase(key);
    std::ostringstream out;
    out << t;
    return out.str();
}

// Builds the simulation, reporting its phases (particles, relaxation, first evaluation) when given a reporter.
template <int Dim>
std::optional<Simulation<Dim>> makeSimulation(const Scene& scene, app::Phases* phases = nullptr) {
    try {
        auto setup = buildSetup<Dim>(scene, [&](std::string_view phase) {
            if (phases) phases->begin(std::string(phase));
        });
        if (phases) phases->begin("first evaluation");
        std::optional<Simulation<Dim>> sim(std::in_place, std::move(setup));
        if (phases) phases->done();
        return sim;
    } catch (const InvalidArgument& e) {
        // A pipeline error names "pass K (...)": place it in the file.
        const std::string_view what = e.what();
        std::size_t k = 0;
        if (what.starts_with("pass ") && std::sscanf(e.what(), "pass %zu ", &k) == 1)
            throw BadInput(passLocation(scene, k) + "scene '" + scene.name + "': " + e.what());
        // Already placed ("file:LINE: ..."): keep the place first.
        const std::size_t colon = what.find(": ");
        const std::string_view head = what.substr(0, colon);
        if (colon != std::string_view::npos && head.find(':') != std::string_view::npos && !head.empty() &&
            std::isdigit(static_cast<unsigned char>(head.back())))
            throw BadInput(std::string(what.substr(0, colon + 2)) + "scene '" + scene.name +
                           "': " + std::string(what.substr(colon + 2)));
        throw BadInput("scene '" + scene.name + "': " + e.what());
    } catch (const std::exception& e) {
        throw BadInput("scene '" + scene.name + "': " + e.what());
    }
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
        app::Phases phases(mode);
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
    g_stop = 0;
    std::signal(SIGINT, onStopSignal);
    std::signal(SIGTERM, onStopSignal);
    std::optional<SnapshotWriter<Dim, double>> writer;
    try {
        RunInfo info{scene.name, std::string(kernelName(setup.kernel)), {}, {}};
        info.extra = {{"description", scene.description},
                      {"integrator", std::string(integratorName(setup.integrator))},
                      {"search", std::string(searchName(setup.search))},
                      {"h_symmetrisation", std::string(hsymName(setup.hsym))},
                      {"scene_file", fs::absolute(opt.sceneFile).string()},
                      {"scene_overrides", join(opt.sets, "\n")},
                      {"scene_toml", sceneToml(scene)}};
        info.extraNumbers = {{"end_time", scene.endTime},
                             {"max_steps", static_cast<double>(scene.maxSteps)},
                             {"threads", static_cast<double>(omp_get_max_threads())}};
        if (restarted) info.extra.emplace_back("restarted_from", fs::absolute(opt.restart).string());
        writer.emplace(h5, info, scene.output.atomic);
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
    // Times closer than this to an output time or the end count as on it (round-off of t += dt).
    const double tolEnd = std::isfinite(end) ? 1e-9 * end : 0;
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
    double dt = 0;
    bool interrupted = false;
    const std::int64_t steps0 = sim->stepCount();
    bool announced = false;
    while (true) {
        const double t = sim->time();
        if ((std::isfinite(end) && t >= end - tolEnd) || (maxSteps > 0 && sim->stepCount() >= maxSteps)) break;
        if (g_stop) {
            interrupted = true;
            break;
        }
        double maxDt = std::isfinite(end) ? end - t : std::numeric_limits<double>::infinity();
        maxDt = std::min(maxDt, nextOutput() - t);
        try {
            dt = sim->step(maxDt);
        } catch (const HealthCheckFailed& e) {
            // The snapshots already written are good states; append the state reached only when it is finite, so
            // that every grid of the XDMF holds readable data.
            progress.clear();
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
                    reached = "; the state reached holds non-finite values: it is in the diagnostic file " +
                              diagnostic.string();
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
            std::fprintf(stderr, "sph: the last good state is snapshot %zu (step %lld, t = %.9g) of %s%s\n", good,
                         goodStep, goodTime, h5.string().c_str(), reached.c_str());
            return kExitUnstable;
        } catch (const std::exception& e) {
            progress.clear();
            std::string saved;
            try {
                snapshot(true);
                saved = fmt("; the last state is snapshot %zu of %s (attribute failed = 1)",
                            writer->snapshotCount() - 1, h5.string().c_str());
            } catch (const std::exception& w) {
                saved = std::string("; the last state could not be written: ") + w.what();
            }
            std::fprintf(stderr, "sph: error: %s failed at step %lld (t = %.9g): %s%s\n", scene.name.c_str(),
                         static_cast<long long>(sim->stepCount()), sim->time(), e.what(), saved.c_str());
            return kExitFailed;
        }
        bool write = false;
        while (interval > 0 && sim->time() >= nextOutput() - tolOut) {
            write = true;
            ++nextIndex;
        }
        if (every > 0 && sim->stepCount() % every == 0) write = true;
        if (write) snapshot(false);
        // After the snapshot: the checkpoint holds exactly the state the run continues from.
        if (scene.output.checkpointEvery > 0 && sim->stepCount() % scene.output.checkpointEvery == 0) checkpoint();
        const double wall = elapsed();
        progress.update(fraction(), sim->stepCount(), sim->time(), dt,
                        wall > 0 ? static_cast<double>(n) * static_cast<double>(sim->stepCount()) / wall : 0);
        // After the first few steps, a run expected to take minutes says so: the expected steps x their cost.
        if (!announced && sim->stepCount() - steps0 >= kTimedSteps) {
            announced = true;
            const double perStep = (wall - ioSeconds) / static_cast<double>(sim->stepCount() - steps0);
            const std::int64_t left = opt.estimate.steps - sim->stepCount();
            if (opt.estimate.steps > 0 && left > 0 && perStep * static_cast<double>(left) > kLongRunSeconds)
                progress.summary(fmt("sph: %s: expected to take about %s more: ~%lld steps x %s per step (the first "
                                     "%d)%s",
                                     scene.name.c_str(),
                                     app::formatDuration(perStep * static_cast<double>(left)).c_str(),
                                     static_cast<long long>(left), app::formatDuration(perStep).c_str(), kTimedSteps,
                                     opt.estimate.dtFixed ? "" : "; the steps estimated from the initial time step"));
        }
    }
    if (lastSnapshotStep != sim->stepCount()) snapshot(false);
    if (interrupted) writer->writeSnapshotAttribute("interrupted", 1);
    // Interrupted: always a checkpoint to continue from; at the end of a checkpointing run, one to extend it from.
    if (interrupted || scene.output.checkpointEvery > 0) checkpoint();
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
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
                         static_cast<long long>(sim->stepCount()), sim->time(), app::formatDuration(wall).c_str(),
                         app::formatDuration(ioSeconds).c_str(), writer->snapshotCount(), h5.string().c_str()));
    progress.summary(fmt("  %zu particles, %d thread(s): %s particle-steps/s, %s pair interactions/s (%zu pairs, %.0f "
                         "evaluations)",
                         n, sim->stepThreads(), app::formatRate(wall > 0 ? double(n) * steps / wall : 0).c_str(),
                         app::formatRate(wall > 0 ? double(sim->pairCount()) * evaluations / wall : 0).c_str(),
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
    const bool walls = sim->setup().boundaryCount > 0 || !sim->setup().mirror.empty();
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
    const double peak = app::peakResidentBytes() - opt.baselineBytes;
    const double est = static_cast<double>(opt.estimate.memory.peak());
    progress.summary(fmt("  memory   %s peak resident above the start (estimated %s: measured / estimated %.2f)",
                         app::formatBytes(peak).c_str(), app::formatBytes(est).c_str(), est > 0 ? peak / est : 0));
    fs::path xmf = h5, snapshots = h5;
    xmf.replace_extension(".xmf");
    snapshots.replace_extension(".snapshots");
    auto bytes = [](const fs::path& f) {
        std::error_code ec;
        const auto size = fs::file_size(f, ec);
        return ec ? 0.0 : static_cast<double>(size);
    };
    const double disk = app::directoryBytes(snapshots) + bytes(h5) + bytes(xmf) + bytes(checkpointFile);
    progress.summary(fmt("  output   %s on disk (estimated %s for %lld snapshot(s): measured / estimated %.2f)",
                         app::formatBytes(disk).c_str(), app::formatBytes(double(opt.estimate.outputBytes)).c_str(),
                         static_cast<long long>(opt.estimate.snapshots),
                         opt.estimate.outputBytes ? disk / double(opt.estimate.outputBytes) : 0));
    if (interrupted) {
        std::fprintf(stderr,
                     "sph: interrupted at step %lld (t = %.9g); the state reached is the last snapshot of %s "
                     "(attribute interrupted = 1) and the checkpoint %s (continue with --restart %s)\n",
                     static_cast<long long>(sim->stepCount()), sim->time(), h5.string().c_str(),
                     checkpointFile.string().c_str(), checkpointFile.string().c_str());
        return kExitInterrupted;
    }
    return 0;
}

// ---- resources ---------------------------------------------------------------------------------------------------

// A run is refused when its estimated peak memory exceeds this share of the memory available: the rest is room for
// the estimate's error (measured within 20 %, docs/running.md) and for the program itself.
constexpr double kMemoryShare = 0.85;
// ... or its estimated output this share of the output file system's free space.
constexpr double kDiskShare = 0.95;

std::string mib(double bytes) {
    return app::formatBytes(bytes);
}

std::string memoryParts(const SceneEstimate& e) {
    const MemoryEstimate& m = e.memory;
    return fmt("store %s, neighbours %s, search %s, integrator %s, passes %s, largest buffer %s, runtime %s",
               mib(double(m.store)).c_str(), mib(double(m.neighbours)).c_str(), mib(double(m.search)).c_str(),
               mib(double(m.integrator)).c_str(), mib(double(m.passes)).c_str(), mib(double(m.transient)).c_str(),
               mib(double(m.runtime)).c_str());
}

// The fix for a resolution too fine: the largest spacing whose estimate fits (scenes/scene_estimate.hpp).
std::string spacingAdvice(const Scene& scene, const SceneEstimate& e, double budget, bool output) {
    const double fit = largestSpacingThatFits(scene, e.threads, budget, output);
    if (!(fit > 0)) return "no resolution fits (what a run needs at any size exceeds it)";
    return fmt("the largest spacing that fits is about %.3g (the finest now: %.6g; the %s grows about as "
               "spacing^-%d): set it on every block, e.g. --set particles.0.spacing=%.3g (a container's inside must "
               "stay a whole number of cells: take the next such spacing below)",
               fit, e.finestSpacing, output ? "output" : "memory", e.dimension, fit);
}

// Refuses (bad input, exit 2) a run that cannot fit, before anything is allocated: the memory estimate against the
// memory available, the output's estimate against the free space of the output directory's file system.
void checkResources(const Scene& scene, const SceneEstimate& e, const fs::path& out) {
    const double need = static_cast<double>(e.memory.peak());
    const app::Available mem = app::memoryAvailable();
    if (mem.bytes >= 0 && need > kMemoryShare * mem.bytes)
        throw BadInput(fmt("scene '%s' needs about %s of memory for %zu particles (%s), more than %.0f %% of the %s "
                           "available (%s); %s; or --force to run anyway",
                           scene.name.c_str(), mib(need).c_str(), e.particles, memoryParts(e).c_str(),
                           100 * kMemoryShare, mib(mem.bytes).c_str(), mem.source.c_str(),
                           spacingAdvice(scene, e, kMemoryShare * mem.bytes, false).c_str()));
    const double output = static_cast<double>(e.outputBytes);
    const app::Available disk = app::diskAvailable(out);
    if (disk.bytes >= 0 && output > kDiskShare * disk.bytes)
        throw BadInput(fmt("scene '%s' writes about %s of output (%lld snapshot(s) of %s), more than %.0f %% of the "
                           "%s free for %s (%s); write fewer snapshots or fields (output.interval, output.every, "
                           "output.fields), choose another --out, or a coarser resolution: %s; or --force to run "
                           "anyway",
                           scene.name.c_str(), mib(output).c_str(), static_cast<long long>(e.snapshots),
                           mib(double(e.snapshotBytes)).c_str(), 100 * kDiskShare, mib(disk.bytes).c_str(),
                           out.string().c_str(), disk.source.c_str(),
                           spacingAdvice(scene, e, kDiskShare * disk.bytes, true).c_str()));
}

// ---- info --------------------------------------------------------------------------------------------------------

// What `sph info` says from the scene alone (scenes/scene_estimate.hpp); with `build`, the built simulation's figures
// too.
template <int Dim>
int infoScene(const Scene& scene, const fs::path& file, bool build) {
    const SceneEstimate e = estimateScene(scene, omp_get_max_threads());
    const SimulationSetup<Dim> setup = describeSetup<Dim>(scene);
    const auto& box = setup.box;
    std::printf("scene        %s%s%s\n", scene.name.c_str(), scene.description.empty() ? "" : ": ",
                scene.description.c_str());
    std::printf("file         %s\n", file.string().c_str());
    std::printf("dimension    %d\n", Dim);
    if (e.fixed)
        std::printf("particles    %zu (%zu moving, %zu fixed boundary)\n", e.particles, e.moving, e.fixed);
    else
        std::printf("particles    %zu\n", e.particles);
    for (const BlockEstimate& b : e.blocks)
        std::printf("  %-14s %-22s %10zu  spacing %-11s h %-11s %s\n", b.path.c_str(), b.role.c_str(), b.particles,
                    formatNumber(b.spacing).c_str(), formatNumber(b.h).c_str(),
                    b.neighbours > 0 ? fmt("~%.0f neighbours", b.neighbours).c_str() : "");
    if (e.ghosts) std::printf("mirror       ~%zu ghost particles per evaluation\n", e.ghosts);
    std::printf("fields       %s\n", join(e.fields).c_str());
    for (std::size_t k = 0; k < setup.passes.size(); ++k)
        std::printf("%-13s%zu. %s\n", k == 0 ? "passes" : "", k + 1, describePass(setup.passes[k]).c_str());
    const bool sorted = setup.search == SearchType::SortedCells || setup.search == SearchType::SortedCellsMorton;
    const auto plan = PipelinePlan::make(setup.passes, setup.kernel, setup.hsym, sorted, setup.fusePasses)
                          .describe(setup.passes, setup.kernel, setup.hsym);
    for (std::size_t k = 0; k < plan.size(); ++k)
        std::printf("%-13s%s\n", k == 0 ? "plan" : "", plan[k].c_str());
    std::printf("kernel       %s (h symmetrisation %s)\n", std::string(kernelName(setup.kernel)).c_str(),
                std::string(hsymName(setup.hsym)).c_str());
    std::printf("search       %s (reorder every %d steps%s)\n", std::string(searchName(setup.search)).c_str(),
                setup.reorderEvery,
                setup.search == SearchType::VerletList
                    ? (", skin " + (setup.verletSkin > 0 ? formatNumber(setup.verletSkin) : "auto")).c_str()
                    : "");
    std::string domain;
    for (int d = 0; d < Dim; ++d)
        domain += (d ? " x " : "") + ("[" + formatNumber(box.lo[d]) + ", " + formatNumber(box.hi[d]) +
                                      (box.periodic[d] ? ") periodic" : "]"));
    std::printf("domain       %s\n", domain.c_str());
    std::printf("integrator   %s", std::string(integratorName(setup.integrator)).c_str());
    if (setup.integrator == IntegratorType::AdaptiveRK)
        std::printf(" (rtol %s, atol %s)", formatNumber(setup.adaptive.rtol).c_str(),
                    formatNumber(setup.adaptive.atol).c_str());
    std::printf("\n");
    const std::string until = std::isfinite(scene.endTime) ? "t = " + formatNumber(scene.endTime) : "";
    const std::string limit = scene.maxSteps > 0 ? "at most " + std::to_string(scene.maxSteps) + " steps" : "";
    std::printf("end          %s%s%s\n", until.c_str(), !until.empty() && !limit.empty() ? ", " : "", limit.c_str());
    if (setup.timestep.mode == TimeStepMode::Fixed)
        std::printf("time step    fixed dt = %s: %lld steps expected\n", formatNumber(setup.timestep.dt).c_str(),
                    static_cast<long long>(e.steps));
    else
        std::printf("time step    adaptive (cfl %s, force %s, viscous %s): first dt ~ %s estimated from the initial "
                    "state (~%lld steps at that rate)\n",
                    formatNumber(setup.timestep.cfl).c_str(), formatNumber(setup.timestep.force).c_str(),
                    formatNumber(setup.timestep.viscous).c_str(), formatNumber(e.dt).c_str(),
                    static_cast<long long>(e.steps));
    const auto& o = scene.output;
    std::string when = o.every > 0      ? "every " + std::to_string(o.every) + " steps"
                       : o.interval > 0 ? "every t = " + formatNumber(o.interval)
                                        : "first and last state only";
    std::printf("output       %s, fields: %s -> <out>/%s\n", when.c_str(),
                o.fields.empty() ? "all live" : join(o.fields).c_str(), o.file.c_str());
    std::printf("output size  ~%s per snapshot x %lld snapshot(s)%s: ~%s in all\n",
                mib(double(e.snapshotBytes)).c_str(), static_cast<long long>(e.snapshots),
                e.checkpointBytes ? (", checkpoint " + mib(double(e.checkpointBytes))).c_str() : "",
                mib(double(e.outputBytes)).c_str());
    if (const auto& r = scene.verification.riemann)
        std::printf("verification exact Riemann solution: left (rho %s, u %s, p %s) | right (rho %s, u %s, p %s) at x0 "
                    "= %s, gamma %s\n",
                    formatNumber(r->left.rho).c_str(), formatNumber(r->left.u).c_str(), formatNumber(r->left.p).c_str(),
                    formatNumber(r->right.rho).c_str(), formatNumber(r->right.u).c_str(),
                    formatNumber(r->right.p).c_str(), formatNumber(r->x0).c_str(), formatNumber(r->gamma).c_str());
    std::printf("neighbours   ~%.1f per particle, ~%.3g pairs per evaluation%s\n", e.neighbours, e.pairs,
                e.listFree ? " (list-free: no neighbour list stored)" : "");
    std::printf("memory       ~%s estimated at the peak (%s)\n", mib(double(e.memory.peak())).c_str(),
                memoryParts(e).c_str());
    const app::Available mem = app::memoryAvailable();
    if (mem.bytes >= 0)
        std::printf("available    %s of memory (%s)%s\n", mib(mem.bytes).c_str(), mem.source.c_str(),
                    double(e.memory.peak()) > kMemoryShare * mem.bytes ? ": sph run refuses this scene (--force)" : "");
    if (e.pairs < static_cast<double>(setup.serialBelowPairs))
        std::printf("threads      1 (~%.0f pairs per evaluation, below the %zu where a second thread pays)\n", e.pairs,
                    setup.serialBelowPairs);
    else
        std::printf("threads      %d\n", omp_get_max_threads());
    if (!build) return 0;

    // --build: the simulation itself.
    const double before = app::residentBytes();
    const auto t0 = std::chrono::steady_clock::now();
    auto sim = makeSimulation<Dim>(scene);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("built        %zu particles in %s (%zu fixed boundary), %zu pairs per evaluation\n",
                sim->particles().size(), app::formatDuration(seconds).c_str(), sim->setup().boundaryCount,
                sim->pairCount());
    if (sim->setup().relaxation) std::printf("relaxation   %s\n", relaxationLine(*sim->setup().relaxation).c_str());
    const auto built = sim->describePlan();
    for (std::size_t k = 0; k < built.size(); ++k)
        std::printf("%-13s%s\n", k == 0 ? "built plan" : "", built[k].c_str());
    if (setup.timestep.mode == TimeStepMode::Adaptive) {
        const double dt0 = sim->proposedDt();
        std::printf("built dt     first dt = %s", formatNumber(dt0).c_str());
        if (std::isfinite(scene.endTime) && dt0 > 0)
            std::printf(" (~%lld steps at that rate)", static_cast<long long>(expectedSteps(scene, dt0)));
        std::printf("\n");
    }
    std::printf("built memory %.2f MiB (store, neighbour list, search); %s resident since before the build\n",
                static_cast<double>(sim->memoryBytes()) / (1024.0 * 1024.0),
                mib(app::peakResidentBytes() - before).c_str());
    return 0;
}

template <class F>
int dispatch(int dim, F&& f) {
    switch (dim) {
    case 1:
        return f(std::integral_constant<int, 1>{});
    case 2:
        return f(std::integral_constant<int, 2>{});
    case 3:
        return f(std::integral_constant<int, 3>{});
    }
    throw BadInput("dimension " + std::to_string(dim) + " is not 1, 2 or 3");
}

int listScenes() {
    const auto scenes = builtinScenes();
    if (scenes.empty()) {
        std::fprintf(stderr, "sph: no built-in scenes found (looked in:");
        for (const auto& d : builtinDirs())
            std::fprintf(stderr, " %s", d.string().c_str());
        std::fprintf(stderr, ")\n");
        return 0;
    }
    std::size_t width = 0;
    for (const auto& s : scenes)
        width = std::max(width, s.name.size());
    const std::string* group = nullptr;
    for (const auto& s : scenes) {
        if (!group || *group != s.group) { // a heading per group folder
            std::string title = s.group.empty() ? "Other scenes" : s.group;
            for (const auto& g : kSceneGroups)
                if (g.folder == s.group) title = std::string(g.title);
            std::printf("%s%s (scenes/%s)\n", group ? "\n" : "", title.c_str(), s.group.c_str());
            group = &s.group;
        }
        std::string description;
        try {
            description = loadScene(s.file).description;
        } catch (const std::exception& e) {
            description = std::string("(invalid: ") + e.what() + ")";
        }
        std::printf("  %-*s  %s\n", static_cast<int>(width), s.name.c_str(), description.c_str());
    }
    return 0;
}

} // namespace

int main(int argc, char** argv) {
    CLI::App cli{"sph: smoothed particle hydrodynamics. Runs scene files (TOML, see scenes/README.md)."};
    cli.set_version_flag("--version", std::string("sph ") + SPH_VERSION);
    cli.require_subcommand(1);
    cli.footer(
        "Exit codes: 0 success; 1 the run failed part-way (its last state written, flagged failed = 1); 2 bad "
        "input (command line, scene, output location, checkpoint); 3 the run became unstable (a [health] check "
        "failed; the snapshots written before stay whole); 130 interrupted by SIGINT or SIGTERM (the step under "
        "way finished, its state written as the last snapshot and as DIR/checkpoint.h5 for --restart). sph run refuses "
        "(exit 2) a scene whose estimated memory exceeds 85 % of the memory available or whose output exceeds "
        "95 % of the free disk space, unless --force; the environment variables SPH_MEMORY_AVAILABLE and "
        "SPH_DISK_AVAILABLE (bytes) stand in for the machine's figures.");

    std::string sceneArg;
    RunOptions run;
    std::string out;
    int threads = 0;
    CLI::App* runCmd = cli.add_subcommand("run", "Run a scene and write its snapshots (HDF5 + XDMF)");
    runCmd->add_option("scene", sceneArg, "Scene file, or the name of a built-in scene (sph list)")->required();
    runCmd->add_option("--out", out, "Output directory (default: out/<scene name>)");
    runCmd->add_option("--set", run.sets, "Override a scene value: key.path=value (repeatable)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
    runCmd->add_option("--threads", threads, "OpenMP threads (default: OMP_NUM_THREADS or all cores)")
        ->check(CLI::Range(1, 4096));
    runCmd->add_flag("--quiet,-q", run.quiet, "Print nothing but errors");
    bool force = false;
    runCmd->add_flag("--force", force,
                     "Run even when the estimated memory or output exceeds what the machine has (sph info shows both)");
    std::string restart;
    runCmd->add_option("--restart", restart,
                       "Continue from a checkpoint (DIR/checkpoint.h5, written every output.checkpoint_every steps and "
                       "on SIGINT/SIGTERM) of this same scene; snapshots go to DIR/<file stem>_from_step_<N>.h5");

    CLI::App* listCmd = cli.add_subcommand("list", "List the built-in scenes");

    std::string infoScene_;
    std::vector<std::string> infoSets;
    CLI::App* infoCmd = cli.add_subcommand(
        "info", "Describe a scene from the file alone: particles, fields, passes, steps, memory, output size");
    infoCmd->add_option("scene", infoScene_, "Scene file, or the name of a built-in scene")->required();
    infoCmd->add_option("--set", infoSets, "Override a scene value: key.path=value (repeatable)")
        ->expected(1)
        ->multi_option_policy(CLI::MultiOptionPolicy::TakeAll)
        ->allow_extra_args(false);
    bool infoBuild = false;
    infoCmd->add_flag(
        "--build", infoBuild,
        "Also build the particles and the simulation and print the built figures (slow for a large scene)");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = cli.exit(e);
        return rc == 0 ? 0 : kExitBadInput;
    }

    try {
        if (listCmd->parsed()) return listScenes();
        if (threads > 0) omp_set_num_threads(threads);
        const bool isRun = runCmd->parsed();
        const std::string& arg = isRun ? sceneArg : infoScene_;
        const auto& sets = isRun ? run.sets : infoSets;
        const fs::path file = resolveScene(arg);
        Scene scene;
        const auto t0 = std::chrono::steady_clock::now();
        try {
            scene = loadScene(file, sets);
        } catch (const Error& e) {
            throw BadInput(e.what());
        }
        if (!isRun)
            return dispatch(scene.dimension,
                            [&](auto d) { return infoScene<decltype(d)::value>(scene, file, infoBuild); });
        run.sceneFile = file;
        run.out = out.empty() ? fs::path("out") / scene.name : fs::path(out);
        run.restart = restart;
        // The estimate, from the scene alone: a run that cannot fit is refused before anything is allocated.
        try {
            run.estimate = estimateScene(scene, omp_get_max_threads());
        } catch (const Error& e) {
            throw BadInput(e.what());
        }
        if (!force) checkResources(scene, run.estimate, run.out);
        run.parseSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        run.baselineBytes = app::residentBytes();
        return dispatch(scene.dimension, [&](auto d) { return runScene<decltype(d)::value>(scene, run); });
    } catch (const BadInput& e) {
        std::fprintf(stderr, "sph: error: %s\n", e.what());
        return kExitBadInput;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "sph: error: %s\n", e.what());
        return kExitFailed;
    }
}
