// The three builds of a pair source on SIMD lanes over particles, written once: SPH_LANES_SOURCE (a quoted include
// path, defined before this file is included, inside namespace sph) is compiled into namespace portable (any x86-64:
// SSE2), into namespace avx2 (`#pragma GCC target("avx2")`) and into namespace avx512 (AVX-512 F, VL, DQ and BW), each
// after that build's Isa<Real> (core/simd_isa_split.inc, core/simd_isa_avx512.inc), the lane type
// (core/simd_lanes.inc) and the blocks (lane_block.inc). The including file then picks one at run time with
// SPH_LANES_PICK (core/simd_isa.hpp). Used by physics/gas/gas_lanes.cpp, physics/common/pair_lanes.cpp and
// physics/water/water_lanes.cpp. None of the builds contracts a * b + c into an FMA (-ffp-contract=off,
// CMakeLists.txt). No include guard: included once per file.

// The 64-byte vectors never cross a call boundary (everything is inlined into the block functions), so GCC's note that
// passing them changes the ABI without AVX-512 does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace portable {
#ifdef SPH_LANES_PORTABLE_ONLY
#include "core/simd_isa_generic.inc"
#else
constexpr int kPartBytes = 16;
// In this order: each uses the ones before it.
#include "core/simd_isa_split.inc"
#endif

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include SPH_LANES_SOURCE
} // namespace portable

#ifndef SPH_LANES_PORTABLE_ONLY
#pragma GCC push_options
#pragma GCC target("avx2")
namespace avx2 {
constexpr int kPartBytes = 32;
#include "core/simd_isa_split.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include SPH_LANES_SOURCE
} // namespace avx2
#pragma GCC pop_options

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
#include "core/simd_isa_avx512.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include SPH_LANES_SOURCE
} // namespace avx512
#pragma GCC pop_options
#endif

// &avx512::BLOCK, &avx2::BLOCK or &portable::BLOCK for the build ISA (a PairIsa; Scalar takes the portable one, for
// the callers that have no scalar loop). BLOCK may hold commas (template arguments). With only the portable build, both
// arms are the same: ISA is still read, so that the callers need no build-specific code.
#ifdef SPH_LANES_PORTABLE_ONLY
#define SPH_LANES_PICK(ISA, ...) ((ISA) == PairIsa::Scalar ? &portable::__VA_ARGS__ : &portable::__VA_ARGS__)
#else
#define SPH_LANES_PICK(ISA, ...)                                                                                       \
    ((ISA) == PairIsa::Avx512 ? &avx512::__VA_ARGS__                                                                   \
     : (ISA) == PairIsa::Avx2 ? &avx2::__VA_ARGS__                                                                     \
                              : &portable::__VA_ARGS__)
#endif
