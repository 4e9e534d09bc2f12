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
/// @throws BadInput (exit 2) naming the estimate, what is available and the largest spacing that fits
void checkResources(const Scene& scene, const SceneEstimate& e, const std::filesystem::path& out);

} // namespace sph::app
