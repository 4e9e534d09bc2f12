// The water passes' walks on blocks of kPairLanes particles (water_lanes.hpp), written once and included into one
// namespace per instruction set by water_lanes.cpp (physics/lane_builds.inc). The expressions are those of the scalar
// bodies (transport_velocity.cpp's Body and StressBody, edac.cpp's, particle_shifting.cpp's, eulerian.cpp's,
// wall_pressure.cpp's row), in their order.
// No include guard: included once per namespace.

#include "physics/pair_geometry_lanes.inc" // symmetricHOf, PairGeometryLanes

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void backgroundPressureBlockT(const BackgroundPressureLaneArgs<Dim, Real>& a, std::int64_t first,
                                                PairLaneScratch& s) {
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
SPH_LANE_FUNCTION void extraStressBlockT(const ExtraStressLaneArgs<Dim, Real>& a, std::int64_t first,
                                         PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), half(Real(0.5)), halfDt(a.halfDt), moving(Real(a.moving));
    V xi[Dim], sum[Dim], Ai[Dim][Dim];
    const V rhoi = b.gather(a.rho), mi = b.gather(a.m);
    const Mask<Real> iStress = lanesOf<Real>(b.i32) < moving;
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
        const Mask<Real> jStress = lanesOf<Real>(jj) < moving;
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

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void edacBlockT(const EdacLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s,
                                  Real (*sums)[kEdacSums]) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), two(Real(2)), guard(Real(0.01));
    V xi[Dim], vi[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        vi[d] = b.gather(a.v[d]);
    }
    const V hi = b.gather(a.in.h), pi = b.gather(a.p);
    V divergence = zero, laplacian = zero;
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V vj = gatherOf(a.m, jj) / gatherOf(a.rho, jj);
        V dv = zero, xg = zero;
        for (int d = 0; d < Dim; ++d) {
            dv += (vi[d] - gatherOf(a.v[d], jj)) * g.gradW[d];
            xg += g.dx[d] * g.gradW[d];
        }
        divergence = ifElse(inRow, divergence + vj * dv, divergence);
        laplacian = ifElse(inRow, laplacian + two * vj * (pi - gatherOf(a.p, jj)) * xg / (g.r2 + guard * g.hij * g.hij),
                           laplacian);
    }
    for (int l = 0; l < b.lanes; ++l) {
        sums[l][0] = divergence[l];
        sums[l][1] = laplacian[l];
    }
}

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void shiftingBlockT(const ShiftingLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s,
                                      Real (*sums)[kShiftingSums<Dim>]) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), one(Real(1)), fifth(Real(0.2)), dp(a.dp);
    V xi[Dim], vi[Dim], du[Dim], gradV[Dim][Dim], gradC[Dim], divR = zero;
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        vi[d] = b.gather(a.v[d]);
        du[d] = gradC[d] = zero;
        for (int c = 0; c < Dim; ++c)
            gradV[c][d] = zero;
    }
    const V hi = b.gather(a.in.h);
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        V wdp, dwdp; // K::W(dp, h_ij)
        K::evaluate(dp, g.hij, wdp, dwdp);
        V f = g.w / wdp;
        f *= f;
        const V volume = gatherOf(a.m, jj) / gatherOf(a.rho, jj);
        const V sc = g.hij * volume * (one + fifth * f * f); // 1 + R f^4
        V vj[Dim];
        for (int c = 0; c < Dim; ++c)
            vj[c] = gatherOf(a.v[c], jj);
        for (int d = 0; d < Dim; ++d) {
            du[d] = ifElse(inRow, du[d] + sc * g.gradW[d], du[d]);
            gradC[d] = ifElse(inRow, gradC[d] + volume * g.gradW[d], gradC[d]);
            divR = ifElse(inRow, divR - volume * g.dx[d] * g.gradW[d], divR);
            for (int c = 0; c < Dim; ++c)
                gradV[c][d] = ifElse(inRow, gradV[c][d] + volume * (vj[c] - vi[c]) * g.gradW[d], gradV[c][d]);
        }
    }
    for (int l = 0; l < b.lanes; ++l) {
        Real* out = sums[l];
        for (int d = 0; d < Dim; ++d)
            *out++ = du[d][l];
        for (int c = 0; c < Dim; ++c)
            for (int d = 0; d < Dim; ++d)
                *out++ = gradV[c][d][l];
        for (int d = 0; d < Dim; ++d)
            *out++ = gradC[d][l];
        *out = divR[l];
    }
}

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void eulerianBlockT(const EulerianLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s,
                                      Real (*sums)[kEulerianSums<Dim>]) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0));
    V xi[Dim], vi[Dim], gv[Dim][Dim], fi[kEulerianScalars], gs[kEulerianScalars][Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        vi[d] = b.gather(a.v[d]);
        for (int c = 0; c < Dim; ++c)
            gv[d][c] = zero;
    }
    for (int q = 0; q < kEulerianScalars; ++q) {
        fi[q] = q < a.scalars ? b.gather(a.f[static_cast<std::size_t>(q)]) : zero;
        for (int d = 0; d < Dim; ++d)
            gs[q][d] = zero;
    }
    const V hi = b.gather(a.in.h);
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V vol = gatherOf(a.m, jj) / gatherOf(a.rho, jj);
        for (int c = 0; c < Dim; ++c) {
            const V dv = vol * (gatherOf(a.v[c], jj) - vi[c]);
            for (int d = 0; d < Dim; ++d)
                gv[c][d] = ifElse(inRow, gv[c][d] + dv * g.gradW[d], gv[c][d]);
        }
        for (int q = 0; q < a.scalars; ++q) {
            const V df = vol * (gatherOf(a.f[static_cast<std::size_t>(q)], jj) - fi[q]);
            for (int d = 0; d < Dim; ++d)
                gs[q][d] = ifElse(inRow, gs[q][d] + df * g.gradW[d], gs[q][d]);
        }
    }
    for (int l = 0; l < b.lanes; ++l) {
        Real* out = sums[l];
        for (int c = 0; c < Dim; ++c)
            for (int d = 0; d < Dim; ++d)
                *out++ = gv[c][d][l];
        for (int q = 0; q < kEulerianScalars; ++q)
            for (int d = 0; d < Dim; ++d)
                *out++ = gs[q][d][l];
    }
}

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void wallPressureBlockT(const WallPressureLaneArgs<Dim, Real>& a, std::int64_t first,
                                          PairLaneScratch& s, Real (*sums)[kWallPressureSums<Dim>]) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    // Each row laid out with its fluid neighbours only, in the row's order (the scalar loop skips the others): a wall
    // particle deep in the wall has none, and its lane costs nothing.
    std::uint32_t* J = s.j.data();
    V length(Real(0));
    std::size_t longest = 0;
    for (int l = 0; l < W; ++l) {
        std::size_t n = 0;
        for (const std::uint32_t j : list.neighbours(b.i[l]))
            if (j < a.fluid) J[n++ * W + static_cast<std::size_t>(l)] = j;
        length.set(l, Real(n));
        longest = std::max(longest, n);
    }
    for (int l = 0; l < W; ++l) // the padding: the particle itself, kept out of the sums
        for (auto k = static_cast<std::size_t>(length.v[l]); k < longest; ++k)
            J[k * W + static_cast<std::size_t>(l)] = b.i32[l];
    const V zero(Real(0));
    V xi[Dim], sumV[Dim], sumRhoX[Dim], sumW = zero, sumP = zero, minP = zero;
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        sumV[d] = sumRhoX[d] = zero;
    }
    const V hi = b.gather(a.in.h);
    for (std::size_t k = 0; k < longest; ++k) {
        const std::uint32_t* jj = J + k * W;
        const Mask<Real> use = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V pj = gatherOf(a.p, jj), rhoj = gatherOf(a.rho, jj);
        sumW = ifElse(use, sumW + g.w, sumW);
        sumP = ifElse(use, sumP + pj * g.w, sumP);
        minP = ifElse(use & (pj < minP), pj, minP); // std::min(minP, p_j)
        for (int d = 0; d < Dim; ++d) {
            sumV[d] = ifElse(use, sumV[d] + gatherOf(a.v[d], jj) * g.w, sumV[d]);
            sumRhoX[d] = ifElse(use, sumRhoX[d] + rhoj * g.dx[d] * g.w, sumRhoX[d]);
        }
    }
    for (int l = 0; l < b.lanes; ++l) {
        Real* out = sums[l];
        *out++ = sumW[l];
        *out++ = sumP[l];
        *out++ = minP[l];
        for (int d = 0; d < Dim; ++d)
            *out++ = sumV[d][l];
        for (int d = 0; d < Dim; ++d)
            *out++ = sumRhoX[d][l];
    }
}
