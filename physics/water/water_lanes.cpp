#include "physics/water/water_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/simd_isa.hpp"

namespace sph {

#define SPH_LANES_SOURCE "physics/water/water_lanes.inc"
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

template <int Dim, class Real>
EdacBlock<Dim, Real> edacBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> EdacBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::edacBlockT<K, Dim, Real> : &portable::edacBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
ShiftingBlock<Dim, Real> shiftingBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> ShiftingBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::shiftingBlockT<K, Dim, Real> : &portable::shiftingBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
EulerianBlock<Dim, Real> eulerianBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> EulerianBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::eulerianBlockT<K, Dim, Real> : &portable::eulerianBlockT<K, Dim, Real>;
    });
}

template <int Dim, class Real>
WallPressureBlock<Dim, Real> wallPressureBlock(KernelType k) {
    const bool wide = avx512PairKernels();
    return visitKernel<Dim>(k, [wide](auto kernel) -> WallPressureBlock<Dim, Real> {
        using K = decltype(kernel);
        return wide ? &avx512::wallPressureBlockT<K, Dim, Real> : &portable::wallPressureBlockT<K, Dim, Real>;
    });
}

#define SPH_WATER_LANES(D)                                                                                             \
    template BackgroundPressureBlock<D, double> backgroundPressureBlock<D, double>(KernelType);                        \
    template ExtraStressBlock<D, double> extraStressBlock<D, double>(KernelType);                                      \
    template EdacBlock<D, double> edacBlock<D, double>(KernelType);                                                    \
    template ShiftingBlock<D, double> shiftingBlock<D, double>(KernelType);                                            \
    template EulerianBlock<D, double> eulerianBlock<D, double>(KernelType);                                            \
    template WallPressureBlock<D, double> wallPressureBlock<D, double>(KernelType);
SPH_WATER_LANES(1)
SPH_WATER_LANES(2)
SPH_WATER_LANES(3)
#undef SPH_WATER_LANES

#pragma GCC diagnostic pop // (pushed in lane_builds.inc)

} // namespace sph
