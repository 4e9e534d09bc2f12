/// @file
/// @brief The `sph` command: run a scene, list the built-in scenes, describe a scene.
///
///   sph run SCENE [--out DIR] [--set key=value ...] [--threads N] [--quiet] [--restart CHECKPOINT] [--force]
///   sph list
///   sph info SCENE [--set key=value ...] [--build | --passes-toml]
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

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/command.hpp"
#include "apps/info_command.hpp"
#include "apps/resource_limits.hpp"
#include "apps/resources.hpp"
#include "apps/run_command.hpp"
#include "apps/scene_lookup.hpp"
#include "core/error.hpp"
#include "core/simd_isa.hpp"
#include "scenes/scene.hpp"
#include "scenes/scene_estimate.hpp"

#ifndef SPH_VERSION
#define SPH_VERSION "unknown"
#endif

#ifdef SPH_MPI
#include <mpi.h>

#include "apps/distributed_run.hpp"
#endif

namespace fs = std::filesystem;
using namespace sph;

namespace {

// Under mpirun (a build with SPH_MPI): `sph run` is the distributed run, and only rank 0 reports errors.
bool g_distributed = false;
bool g_reports = true;

int sphMain(int argc, char** argv) {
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
    app::RunOptions run;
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
    bool infoPassesToml = false;
    infoCmd
        ->add_flag("--passes-toml", infoPassesToml,
                   "Print only the scene's [[passes]] as TOML, every default filled in (to copy a block from)")
        ->excludes("--build");

    try {
        cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        const int rc = cli.exit(e);
        return rc == 0 ? 0 : app::kExitBadInput;
    }

    try {
        if (listCmd->parsed()) return app::listScenes();
        if (const auto bad = unknownPairIsaRequest())
            throw app::BadInput(std::string("SPH_PAIR_ISA = '") + *bad +
                                "' names no build of the pair loops: scalar, portable, avx2 or avx512 (or unset it: "
                                "the widest build this CPU runs)");
        if (threads > 0) omp_set_num_threads(threads);
        const bool isRun = runCmd->parsed();
        const std::string& arg = isRun ? sceneArg : infoScene_;
        const auto& sets = isRun ? run.sets : infoSets;
        const fs::path file = app::resolveScene(arg);
        Scene scene;
        const auto t0 = std::chrono::steady_clock::now();
        try {
            scene = loadScene(file, sets);
        } catch (const Error& e) {
            throw app::BadInput(e.what());
        }
        if (!isRun) return app::infoCommand(scene, file, infoBuild, infoPassesToml);
        run.sceneFile = file;
        run.out = out.empty() ? fs::path("out") / scene.name : fs::path(out);
        run.restart = restart;
        // The estimate, from the scene alone: a run that cannot fit is refused before anything is allocated.
        try {
            run.estimate = estimateScene(scene, omp_get_max_threads());
        } catch (const Error& e) {
            throw app::BadInput(e.what());
        }
        if (!force)
            app::checkResources(scene, run.estimate, run.out,
                                app::replacedOutputBytes(scene, run.out, !restart.empty()));
        run.parseSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        run.baselineBytes = app::residentBytes();
#ifdef SPH_MPI
        if (g_distributed) return app::runDistributed(scene, run);
#endif
        return app::runCommand(scene, run);
    } catch (const app::BadInput& e) {
        if (g_reports) std::fprintf(stderr, "sph: error: %s\n", e.what());
        return app::kExitBadInput;
    } catch (const std::exception& e) {
        if (g_reports) std::fprintf(stderr, "sph: error: %s\n", e.what());
        return app::kExitFailed;
    }
}

} // namespace

int main(int argc, char** argv) {
#ifdef SPH_MPI
    if (app::launchedByMpi()) {
        MPI_Init(&argc, &argv);
        int rank = 0;
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        g_distributed = true;
        g_reports = rank == 0;
        if (rank != 0) { // one rank speaks for all: the others' output would repeat it
            if (!std::freopen("/dev/null", "w", stdout)) std::fclose(stdout);
        }
        const int rc = sphMain(argc, argv);
        int worst = rc;
        MPI_Allreduce(&rc, &worst, 1, MPI_INT, MPI_MAX, MPI_COMM_WORLD);
        MPI_Finalize();
        return worst;
    }
#endif
    return sphMain(argc, argv);
}
