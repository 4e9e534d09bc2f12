#include "physics/water/transport_velocity_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/simd_isa.hpp"

namespace sph {

#define SPH_LANES_SOURCE "physics/water/transport_velocity_lanes.inc"
#include "physics/lane_builds.inc"
#undef SPH_LANES_SOURCE

template <int Dim, class Real>
BackgroundPressureBlock<Dim, Real> backgroundPressureBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> BackgroundPressureBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::backgroundPressureBlockT<K, Dim, Real>
                    : &portable::backgroundPressureBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
ExtraStressBlock<Dim, Real> extraStressBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> ExtraStressBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::extraStressBlockT<K, Dim, Real> : &portable::extraStressBlockT<K, Dim, Real>;
    });
}

#define SPH_TV_LANES(D)                                                                                                \
    template BackgroundPressureBlock<D, double> backgroundPressureBlock<D, double>(KernelType);                        \
    template ExtraStressBlock<D, double> extraStressBlock<D, double>(KernelType);
SPH_TV_LANES(1)
SPH_TV_LANES(2)
SPH_TV_LANES(3)
#undef SPH_TV_LANES

#pragma GCC diagnostic pop // (pushed in lane_builds.inc)

} // namespace sph
