// runPairLoop's pair geometry (pair_loop.hpp) on SIMD lanes over particles, for the pair sources on lanes
// (physics/common/pair_lanes.inc, physics/water/water_lanes.inc): included by each of them, in one
// namespace per instruction set, after that namespace's Isa<Real>, core/simd_lanes.inc and physics/lane_block.inc.
// No include guard: included once per namespace.

/// symmetricH (pair_loop.hpp) on lanes: the same expression for each rule.
template <class Real>
[[gnu::always_inline]] inline Vec<Real> symmetricHOf(HSymmetrisation s, Vec<Real> hi, Vec<Real> hj) {
    switch (s) {
    case HSymmetrisation::HarmonicMean:
        return Vec<Real>(Real(2)) * hi * hj / (hi + hj);
    case HSymmetrisation::Min:
        return ifElse(hi < hj, hi, hj);
    case HSymmetrisation::Max:
        return ifElse(hi > hj, hi, hj);
    case HSymmetrisation::None:
        return hi;
    default:
        return Vec<Real>(Real(0.5)) * (hi + hj);
    }
}

/// runPairLoop's pair geometry of neighbours jj of the block's particles at xi (h_i = hi): dx, r^2, W_ij, grad_i W_ij.
template <class K, int Dim, class Real>
struct PairGeometryLanes {
    Vec<Real> dx[Dim], r2, w, gradW[Dim], hij;
    [[gnu::always_inline]] PairGeometryLanes(const PairLaneInput<Dim, Real>& in, const Vec<Real> (&xi)[Dim],
                                             Vec<Real> hi, const std::uint32_t* jj) {
        const Vec<Real> zero(Real(0));
        r2 = zero;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = minimumImageOf(in.box, xi[d] - gatherOf(in.x[d], jj), d);
            r2 += dx[d] * dx[d];
        }
        const Vec<Real> r = sqrtOf(r2);
        hij = symmetricHOf(in.hsym, hi, gatherOf(in.h, jj));
        Vec<Real> dwdr;
        K::evaluate(r, hij, w, dwdr);
        const Vec<Real> f = ifElse(r > zero, dwdr / r, zero);
        for (int d = 0; d < Dim; ++d)
            gradW[d] = f * dx[d];
    }
};
