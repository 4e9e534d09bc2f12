#include "physics/gas/gas_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "core/simd_isa.hpp"

namespace sph {

#define SPH_LANES_SOURCE "physics/gas/gas_lanes.inc"
#include "physics/lane_builds.inc"
#undef SPH_LANES_SOURCE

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

#pragma GCC diagnostic pop // (pushed in lane_builds.inc)

} // namespace sph
