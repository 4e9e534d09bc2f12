// The transport-velocity walks on blocks of kPairLanes particles (transport_velocity_lanes.hpp), written once and
// included into one namespace per instruction set by transport_velocity_lanes.cpp (physics/lane_builds.inc). The
// expressions are transport_velocity.cpp's Body and StressBody, in their order.
// No include guard: included once per namespace.

#include "physics/pair_geometry_lanes.inc" // symmetricHOf, PairGeometryLanes

template <class K, int Dim, class Real>
void backgroundPressureBlockT(const BackgroundPressureLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0));
    V xi[Dim], sum[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        sum[d] = zero;
    }
    const V hi = b.gather(a.in.h), mi = b.gather(a.m);
    const V vi = mi / b.gather(a.rho);
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V vj = gatherOf(a.m, jj) / gatherOf(a.rho, jj);
        const V w = vi * vi + vj * vj;
        for (int d = 0; d < Dim; ++d)
            sum[d] = ifElse(inRow, sum[d] + w * g.gradW[d], sum[d]);
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        const Real f = -a.pb / a.m[i];
        for (int d = 0; d < Dim; ++d)
            a.ab[d][i] = f * sum[d][l];
    }
}

template <class K, int Dim, class Real>
void extraStressBlockT(const ExtraStressLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), half(Real(0.5)), halfDt(a.halfDt), moving(Real(a.moving));
    V xi[Dim], sum[Dim], Ai[Dim][Dim];
    const V rhoi = b.gather(a.rho), mi = b.gather(a.m);
    V iMoving;
    for (int l = 0; l < W; ++l)
        iMoving.v[l] = Real(b.i32[l]);
    const Mask<Real> iStress = iMoving < moving;
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        sum[d] = zero;
    }
    for (int x = 0; x < Dim; ++x)
        for (int y = 0; y < Dim; ++y) // StressBody::stress: rho v_x (dt/2) ab_y, 0 at the walls
            Ai[x][y] = ifElse(iStress, rhoi * b.gather(a.v[x]) * halfDt * b.gather(a.ab[y]), zero);
    const V hi = b.gather(a.in.h);
    const V vi = mi / rhoi;
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V rhoj = gatherOf(a.rho, jj);
        const V vj = gatherOf(a.m, jj) / rhoj;
        const V w = half * (vi * vi + vj * vj);
        V jIndex;
        for (int l = 0; l < W; ++l)
            jIndex.v[l] = Real(jj[l]);
        const Mask<Real> jStress = jIndex < moving;
        V vjx[Dim], abj[Dim];
        for (int d = 0; d < Dim; ++d) {
            vjx[d] = gatherOf(a.v[d], jj);
            abj[d] = gatherOf(a.ab[d], jj);
        }
        for (int x = 0; x < Dim; ++x)
            for (int y = 0; y < Dim; ++y) {
                const V Aj = ifElse(jStress, rhoj * vjx[x] * halfDt * abj[y], zero);
                sum[x] = ifElse(inRow, sum[x] + w * (Ai[x][y] + Aj) * g.gradW[y], sum[x]);
            }
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        for (int d = 0; d < Dim; ++d)
            a.acc[d][i] += sum[d][l] / a.m[i];
    }
}
