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
    static_assert(portable::Isa<Real>::W == kGasLanes);
    const PairIsa isa = pairIsa();
    return visitKernel<Dim>(k, [isa](auto kernel) -> GradhBlock<Dim, Real> {
        using K = decltype(kernel);
        return SPH_LANES_PICK(isa, gradhBlockT<K, Dim, Real>);
    });
}

template <int Dim, class Real>
GasForceBlock<Dim, Real> gasForceBlock(KernelType k, bool pressureEnergy, bool conduction) {
    const PairIsa isa = pairIsa();
    return visitKernel<Dim>(k, [=](auto kernel) -> GasForceBlock<Dim, Real> {
        using K = decltype(kernel);
        if (pressureEnergy)
            return conduction ? SPH_LANES_PICK(isa, gasForceBlockT<K, Dim, Real, true, true>)
                              : SPH_LANES_PICK(isa, gasForceBlockT<K, Dim, Real, true, false>);
        return conduction ? SPH_LANES_PICK(isa, gasForceBlockT<K, Dim, Real, false, true>)
                          : SPH_LANES_PICK(isa, gasForceBlockT<K, Dim, Real, false, false>);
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
