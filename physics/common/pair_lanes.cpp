#include "physics/common/pair_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/simd_isa.hpp"

namespace sph {

// The 64-byte vectors never cross a call boundary of this file (everything is inlined into the block functions), so
// GCC's note that passing them changes the ABI without AVX-512 does not apply.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wpsabi"

namespace portable {
// In this order: each uses the ones before it.
#include "core/simd_isa_portable.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include "physics/common/pair_lanes.inc"
} // namespace portable

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
// In this order: each uses the ones before it.
#include "core/simd_isa_avx512.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include "physics/common/pair_lanes.inc"
} // namespace avx512
#pragma GCC pop_options

template <int Dim, class Real>
SummationBlock<Dim, Real> summationBlock(KernelType k) {
    static_assert(portable::Isa<Real>::W == kPairLanes && avx512::Isa<Real>::W == kPairLanes);
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> SummationBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::summationBlockT<K, Dim, Real> : &portable::summationBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
TextbookBlock<Dim, Real> textbookBlock(KernelType k, bool symmetric) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [=](auto kernel) -> TextbookBlock<Dim, Real> {
        using K = decltype(kernel);
        if (wide)
            return symmetric ? &avx512::textbookBlockT<K, Dim, Real, true>
                             : &avx512::textbookBlockT<K, Dim, Real, false>;
        return symmetric ? &portable::textbookBlockT<K, Dim, Real, true>
                         : &portable::textbookBlockT<K, Dim, Real, false>;
    });
}

#define SPH_PAIR_LANES(D)                                                                                              \
    template SummationBlock<D, double> summationBlock<D, double>(KernelType);                                          \
    template TextbookBlock<D, double> textbookBlock<D, double>(KernelType, bool);
SPH_PAIR_LANES(1)
SPH_PAIR_LANES(2)
SPH_PAIR_LANES(3)
#undef SPH_PAIR_LANES

} // namespace sph

#pragma GCC diagnostic pop // after the namespace: GCC checks the ABI of the instantiated templates at the end of it
