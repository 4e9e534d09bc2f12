/// @file
/// @brief `sph info` (apps/info_command.hpp).
#include "apps/info_command.hpp"

#include <omp.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>

#include "apps/command.hpp"
#include "apps/resource_limits.hpp"
#include "apps/resources.hpp"
#include "core/simd_isa.hpp"
#include "core/text.hpp"
#include "engine/halo_plan.hpp"
#include "engine/pipeline_plan.hpp"
#include "scenes/pass_writer.hpp"
#include "scenes/scene_estimate.hpp"

namespace fs = std::filesystem;

namespace sph::app {

namespace {

std::string mib(double bytes) {
    return formatBytes(bytes);
}

// What `sph info` says from the scene alone (scenes/scene_estimate.hpp); with `build`, the built simulation's figures
// too.
template <int Dim>
int describeScene(const Scene& scene, const fs::path& file, bool build) {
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
    const PipelinePlan pipeline = PipelinePlan::make(setup.passes, setup.kernel, setup.hsym, sorted, setup.fusePasses);
    const auto plan = pipeline.describe(setup.passes, setup.kernel, setup.hsym);
    for (std::size_t k = 0; k < plan.size(); ++k)
        std::printf("%-13s%s\n", k == 0 ? "plan" : "", plan[k].c_str());
    const auto halo = HaloPlan::make(setup.passes, pipeline).describe(Dim);
    for (std::size_t k = 0; k < halo.size(); ++k)
        std::printf("%-13s%s\n", k == 0 ? "halo" : "", halo[k].c_str());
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
    const Available mem = memoryAvailable();
    if (mem.bytes >= 0)
        std::printf("available    %s of memory (%s)%s\n", mib(mem.bytes).c_str(), mem.source.c_str(),
                    double(e.memory.peak()) > kMemoryShare * mem.bytes ? ": sph run refuses this scene (--force)" : "");
    if (e.pairs < static_cast<double>(setup.serialBelowPairs))
        std::printf("threads      1 (~%.0f pairs per evaluation, below the %zu where a second thread pays)\n", e.pairs,
                    setup.serialBelowPairs);
    else
        std::printf("threads      %d\n", omp_get_max_threads());
    std::printf("pair loops   %s\n", app::pairLoopsLine().c_str());
    if (!build) return 0;

    // --build: the simulation itself.
    const double before = residentBytes();
    const auto t0 = std::chrono::steady_clock::now();
    auto sim = makeSimulation<Dim>(scene);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("built        %zu particles in %s (%zu fixed boundary), %zu pairs per evaluation\n",
                sim->particles().size(), formatDuration(seconds).c_str(), sim->setup().boundaryCount, sim->pairCount());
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
                static_cast<double>(sim->memoryBytes()) / (1024.0 * 1024.0), mib(peakResidentBytes() - before).c_str());
    return 0;
}

// --passes-toml: the [[passes]] blocks alone, valid TOML (a comment, then the blocks), for a file or a copy.
template <int Dim>
int printPasses(const Scene& scene, const fs::path& file) {
    std::printf("# The passes of %s (%s), every default filled in.\n%s", scene.name.c_str(), file.string().c_str(),
                passesAsToml(describeSetup<Dim>(scene).passes, Dim).c_str());
    return 0;
}

} // namespace

int infoCommand(const Scene& scene, const fs::path& file, bool build, bool passesToml) {
    return dispatchDimension(scene.dimension, [&](auto d) {
        return passesToml ? printPasses<decltype(d)::value>(scene, file)
                          : describeScene<decltype(d)::value>(scene, file, build);
    });
}

} // namespace sph::app
