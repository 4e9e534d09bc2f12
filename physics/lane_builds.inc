// The two builds of a pair source on SIMD lanes over particles, written once: SPH_LANES_SOURCE (a quoted include path,
// defined before this file is included, inside namespace sph) is compiled into namespace portable (any x86-64) and
// into namespace avx512 (AVX-512 F, VL, DQ and BW, by `#pragma GCC target`), each after that build's Isa<Real>, the
// lane type (core/simd_lanes.inc) and the blocks (lane_block.inc). The including file then picks one at run time
// (core/simd_isa.hpp). Used by physics/gas/gas_lanes.cpp and physics/common/pair_lanes.cpp.
// No include guard: included once per file.

// The 64-byte vectors never cross a call boundary (everything is inlined into the block functions), so GCC's note that
// passing them changes the ABI without AVX-512 does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace portable {
// In this order: each uses the ones before it.
#include "core/simd_isa_portable.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include SPH_LANES_SOURCE
} // namespace portable

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
#include "core/simd_isa_avx512.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include SPH_LANES_SOURCE
} // namespace avx512
#pragma GCC pop_options
