#pragma once
/// @file
/// @brief Which build of the vectorised pair walks runs. Each (physics/water/continuity_momentum.cpp,
/// physics/lane_builds.inc) is compiled from one source for AVX-512, for AVX2 and for any x86-64, and gives the same
/// bits on every build and as the scalar loops of the passes that have lanes.

#include <optional>

// The sanitizer builds (the `asan` preset, -O1) compile only the portable build of the lanes: the three builds of the
// four lane files took GCC 12 over 20 minutes each there. pairIsa() then never names AVX2 or AVX-512.
#if defined(__SANITIZE_ADDRESS__)
#define SPH_LANES_PORTABLE_ONLY 1
#endif

namespace sph {

/// The builds, from the scalar loops to the widest registers.
enum class PairIsa { Scalar, Portable, Avx2, Avx512 };

/// Its name as SPH_PAIR_ISA spells it: "scalar", "portable", "avx2" or "avx512".
const char* pairIsaName(PairIsa isa);

/// Whether this CPU can run the build (AVX-512: F, VL, DQ and BW; AVX2; the other two: always), and this library has it
/// (not AVX2 or AVX-512 under SPH_LANES_PORTABLE_ONLY).
bool cpuRuns(PairIsa isa);

/// The build that runs: the one forcePairIsa or the environment variable SPH_PAIR_ISA (scalar, portable, avx2 or
/// avx512) asks for, else the widest this CPU runs. A build the CPU cannot run is never chosen: asking for one gives
/// the widest below it. With `scalar`, the passes that have lanes run their scalar loops and the fused water row
/// kernel (which has no scalar loop) its portable build.
PairIsa pairIsa();

/// The value of SPH_PAIR_ISA when it names no build (so that `sph info` can say so), else nothing.
std::optional<const char*> unknownPairIsaRequest();

/// Forces a build (tests compare them this way); std::nullopt returns to the default.
void forcePairIsa(std::optional<PairIsa> isa);

/// Whether the passes that have a version on SIMD lanes over particles (physics/common/pair_lanes.hpp,
/// physics/water/water_lanes.hpp) run their scalar loop instead: pairIsa() is Scalar. (The gas passes have no scalar
/// loop: they run the portable build then.)
bool scalarPairLoops();

} // namespace sph
