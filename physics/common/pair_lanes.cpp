#include "physics/common/pair_lanes.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/simd_isa.hpp"

namespace sph {

#define SPH_LANES_SOURCE "physics/common/pair_lanes.inc"
#include "physics/lane_builds.inc"
#undef SPH_LANES_SOURCE

template <int Dim, class Real>
SummationBlock<Dim, Real> summationBlock(KernelType k) {
    static_assert(portable::Isa<Real>::W == kPairLanes);
    const PairIsa isa = pairIsa();
    return visitKernel<Dim>(k, [isa](auto kernel) -> SummationBlock<Dim, Real> {
        using K = decltype(kernel);
        return SPH_LANES_PICK(isa, summationBlockT<K, Dim, Real>);
    });
}

template <int Dim, class Real>
TextbookBlock<Dim, Real> textbookBlock(KernelType k, bool symmetric) {
    const PairIsa isa = pairIsa();
    return visitKernel<Dim>(k, [=](auto kernel) -> TextbookBlock<Dim, Real> {
        using K = decltype(kernel);
        return symmetric ? SPH_LANES_PICK(isa, textbookBlockT<K, Dim, Real, true>)
                         : SPH_LANES_PICK(isa, textbookBlockT<K, Dim, Real, false>);
    });
}

template <int Dim, class Real>
MomentumBlock<Dim, Real> momentumBlock(KernelType k) {
    const PairIsa isa = pairIsa();
    return visitKernel<Dim>(k, [=](auto kernel) -> MomentumBlock<Dim, Real> {
        using K = decltype(kernel);
        return SPH_LANES_PICK(isa, momentumBlockT<K, Dim, Real>);
    });
}

#define SPH_PAIR_LANES(D)                                                                                              \
    template SummationBlock<D, double> summationBlock<D, double>(KernelType);                                          \
    template TextbookBlock<D, double> textbookBlock<D, double>(KernelType, bool);                                      \
    template MomentumBlock<D, double> momentumBlock<D, double>(KernelType);
SPH_PAIR_LANES(1)
SPH_PAIR_LANES(2)
SPH_PAIR_LANES(3)
#undef SPH_PAIR_LANES

#pragma GCC diagnostic pop // (pushed in lane_builds.inc)

} // namespace sph
