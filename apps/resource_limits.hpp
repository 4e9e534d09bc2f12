#pragma once
/// @file
/// @brief The refusal of a run that cannot fit: its estimated memory against the memory available, its estimated
/// output against the free space of the output directory's file system (both before anything is allocated).
#include <filesystem>
#include <string>

#include "scenes/scene.hpp"
#include "scenes/scene_estimate.hpp"

namespace sph::app {

/// A run is refused when its estimated peak memory exceeds this share of the memory available: the rest is room for
/// the estimate's error (measured within 20 %, docs/running.md) and for the program itself.
inline constexpr double kMemoryShare = 0.85;
/// ... or its estimated output this share of the output file system's free space.
inline constexpr double kDiskShare = 0.95;

/// The parts of the memory estimate, as one line.
std::string memoryParts(const SceneEstimate& e);
/// The bytes of an earlier run's output at `out` that a new run of this scene removes before it writes its own (the
/// run file, its XDMF and its snapshot directory; not on a restart, which writes beside them): free space it gains.
double replacedOutputBytes(const Scene& scene, const std::filesystem::path& out, bool restart);
/// @throws BadInput (exit 2) naming the estimate, what is available and the largest spacing that fits. `replaced`:
/// replacedOutputBytes, counted as free.
void checkResources(const Scene& scene, const SceneEstimate& e, const std::filesystem::path& out, double replaced = 0);

} // namespace sph::app
