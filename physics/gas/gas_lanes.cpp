#include "physics/gas/gas_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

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

#include "physics/gas/gas_lanes.inc"
} // namespace portable

#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")
namespace avx512 {
// In this order: each uses the ones before it.
#include "core/simd_isa_avx512.inc"

#include "core/simd_lanes.inc"

#include "physics/lane_block.inc"

#include "physics/gas/gas_lanes.inc"
} // namespace avx512
#pragma GCC pop_options

template <int Dim, class Real>
GradhBlock<Dim, Real> gradhBlock(KernelType k) {
    static_assert(portable::Isa<Real>::W == kGasLanes && avx512::Isa<Real>::W == kGasLanes);
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> GradhBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::gradhBlockT<K, Dim, Real> : &portable::gradhBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
GasForceBlock<Dim, Real> gasForceBlock(KernelType k, bool pressureEnergy, bool conduction) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [=](auto kernel) -> GasForceBlock<Dim, Real> {
        using K = decltype(kernel);
        if (wide) {
            if (pressureEnergy)
                return conduction ? &avx512::gasForceBlockT<K, Dim, Real, true, true>
                                  : &avx512::gasForceBlockT<K, Dim, Real, true, false>;
            return conduction ? &avx512::gasForceBlockT<K, Dim, Real, false, true>
                              : &avx512::gasForceBlockT<K, Dim, Real, false, false>;
        }
        if (pressureEnergy)
            return conduction ? &portable::gasForceBlockT<K, Dim, Real, true, true>
                              : &portable::gasForceBlockT<K, Dim, Real, true, false>;
        return conduction ? &portable::gasForceBlockT<K, Dim, Real, false, true>
                          : &portable::gasForceBlockT<K, Dim, Real, false, false>;
    });
}

#define SPH_GAS_LANES(D)                                                                                               \
    template GradhBlock<D, double> gradhBlock<D, double>(KernelType);                                                  \
    template GasForceBlock<D, double> gasForceBlock<D, double>(KernelType, bool, bool);
SPH_GAS_LANES(1)
SPH_GAS_LANES(2)
SPH_GAS_LANES(3)
#undef SPH_GAS_LANES

} // namespace sph

#pragma GCC diagnostic pop // after the namespace: GCC checks the ABI of the instantiated templates at the end of it
