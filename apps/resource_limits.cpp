/// @file
/// @brief The refusals of runs that cannot fit (apps/resource_limits.hpp).
#include "apps/resource_limits.hpp"

#include "apps/command.hpp"
#include "apps/resources.hpp"

namespace fs = std::filesystem;

namespace sph::app {

namespace {

std::string mib(double bytes) {
    return formatBytes(bytes);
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

} // namespace

std::string memoryParts(const SceneEstimate& e) {
    const MemoryEstimate& m = e.memory;
    return fmt("store %s, neighbours %s, search %s, integrator %s, passes %s, largest buffer %s, runtime %s",
               mib(double(m.store)).c_str(), mib(double(m.neighbours)).c_str(), mib(double(m.search)).c_str(),
               mib(double(m.integrator)).c_str(), mib(double(m.passes)).c_str(), mib(double(m.transient)).c_str(),
               mib(double(m.runtime)).c_str());
}

double replacedOutputBytes(const Scene& scene, const fs::path& out, bool restart) {
    if (restart) return 0;
    const fs::path h5 = out / scene.output.file;
    fs::path xmf = h5, snapshots = h5;
    xmf.replace_extension(".xmf");
    snapshots.replace_extension(".snapshots");
    double bytes = directoryBytes(snapshots);
    for (const fs::path& f : {h5, xmf}) {
        std::error_code ec;
        if (fs::is_regular_file(f, ec)) bytes += static_cast<double>(fs::file_size(f, ec));
    }
    return bytes;
}

// Refuses (bad input, exit 2) a run that cannot fit, before anything is allocated: the memory estimate against the
// memory available, the output's estimate against the free space of the output directory's file system.
void checkResources(const Scene& scene, const SceneEstimate& e, const fs::path& out, double replaced) {
    const double need = static_cast<double>(e.memory.peak());
    const Available mem = memoryAvailable();
    if (mem.bytes >= 0 && need > kMemoryShare * mem.bytes)
        throw BadInput(fmt("scene '%s' needs about %s of memory for %zu particles (%s), more than %.0f %% of the %s "
                           "available (%s); %s; or --force to run anyway",
                           scene.name.c_str(), mib(need).c_str(), e.particles, memoryParts(e).c_str(),
                           100 * kMemoryShare, mib(mem.bytes).c_str(), mem.source.c_str(),
                           spacingAdvice(scene, e, kMemoryShare * mem.bytes, false).c_str()));
    const double output = static_cast<double>(e.outputBytes);
    Available disk = diskAvailable(out);
    if (disk.bytes >= 0 && replaced > 0) { // an earlier run's output that this one removes first
        disk.bytes += replaced;
        disk.source +=
            ", and " + mib(replaced) + " of an earlier run's output in " + out.string() + " that it replaces";
    }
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

} // namespace sph::app
