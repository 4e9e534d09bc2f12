#pragma once
/// @file
/// @brief Which build of the vectorised pair kernels runs (physics/water/continuity_momentum.cpp,
/// physics/gas/gas_lanes.cpp): each is compiled twice from one source, for AVX-512 and for any x86-64, and gives the
/// same bits on both.

namespace sph {

/// @brief Whether the AVX-512 build runs: the CPU has AVX-512 F, VL, DQ and BW, and neither the environment variable
/// SPH_PAIR_ISA = portable nor forcePortablePairKernel(true) asked for the portable build.
bool avx512PairKernels();

/// @brief Forces the portable build even where AVX-512 is available (tests compare the two this way).
void forcePortablePairKernel(bool on);

/// @brief Whether the passes that have a version on SIMD lanes over particles (physics/common/pair_lanes.hpp,
/// physics/water/water_lanes.hpp) run their scalar loop instead: the environment variable
/// SPH_PAIR_ISA = scalar or forceScalarPairLoops(true). The lanes give the scalar loop's bits; tests check it this way.
bool scalarPairLoops();

/// @brief Forces the scalar loops of the passes that have lanes (scalarPairLoops).
void forceScalarPairLoops(bool on);

} // namespace sph
