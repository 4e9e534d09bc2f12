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

// Each walk's block for a kernel, on the build the CPU runs (core/simd_isa.hpp).
#define SPH_LANE_PICK(NAME, TYPE)                                                                                      \
    template <int Dim, class Real>                                                                                     \
    TYPE<Dim, Real> NAME(KernelType k) {                                                                               \
        const PairIsa isa = pairIsa();                                                                                 \
        return visitKernel<Dim>(k, [isa](auto kernel) -> TYPE<Dim, Real> {                                             \
            using K = decltype(kernel);                                                                                \
            return SPH_LANES_PICK(isa, NAME##T<K, Dim, Real>);                                                         \
        });                                                                                                            \
    }
SPH_LANE_PICK(backgroundPressureBlock, BackgroundPressureBlock)
SPH_LANE_PICK(extraStressBlock, ExtraStressBlock)
SPH_LANE_PICK(edacBlock, EdacBlock)
SPH_LANE_PICK(shiftingBlock, ShiftingBlock)
SPH_LANE_PICK(eulerianBlock, EulerianBlock)
SPH_LANE_PICK(wallPressureBlock, WallPressureBlock)
#undef SPH_LANE_PICK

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
