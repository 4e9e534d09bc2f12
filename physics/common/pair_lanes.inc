// Summation density, the textbook momentum + energy and the momentum pass on blocks of kPairLanes particles
// (pair_lanes.hpp), written once and included into one namespace per instruction set by pair_lanes.cpp, after that
// namespace's Isa<Real>, core/simd_lanes.inc and physics/lane_block.inc. Each expression is runPairLoop's
// (pair_loop.hpp) or the body's, in their order, on lanes; the padding of a short row is kept out of the sums by a
// select. No include guard: included once per namespace.

#include "physics/pair_geometry_lanes.inc" // symmetricHOf, PairGeometryLanes

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void summationBlockT(const SummationLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    V xi[Dim];
    for (int d = 0; d < Dim; ++d)
        xi[d] = b.gather(a.in.x[d]);
    const V hi = b.gather(a.in.h);
    V acc(Real(0));
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        acc = ifElse(V(Real(k)) < length, acc + gatherOf(a.m, jj) * g.w, acc);
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        a.rho[i] = acc[l] + a.m[i] * K::W(Real(0), a.in.h[i]);
    }
}

template <class K, int Dim, class Real, bool Symmetric>
SPH_LANE_FUNCTION void textbookBlockT(const TextbookLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), half(Real(0.5)), alpha(Real(a.alpha)), beta(Real(a.beta)), eta(Real(a.eta));
    V xi[Dim], vi[Dim], acc[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        vi[d] = b.gather(a.v[d]);
        acc[d] = zero;
    }
    const V hi = b.gather(a.in.h), qi = b.gather(a.q), wi = b.gather(a.w), ci = b.gather(a.c), rhoi = b.gather(a.rho);
    V de = zero;
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        V vij[Dim], vdotx = zero, vdotg = zero;
        for (int d = 0; d < Dim; ++d) {
            vij[d] = vi[d] - gatherOf(a.v[d], jj);
            vdotx += vij[d] * g.dx[d];
        }
        // Monaghan's Pi_ij (artificial_viscosity.hpp): 0 unless approaching.
        const V e = eta * g.hij;
        const V denom = g.r2 + e * e;
        const V hv = g.hij * vdotx;
        const V cbar = half * (ci + gatherOf(a.c, jj));
        const V rhobar = half * (rhoi + gatherOf(a.rho, jj));
        const V Pi =
            ifElse(vdotx < zero, (-alpha * cbar * hv * denom + beta * hv * hv) / (denom * denom * rhobar), zero);
        const V qj = gatherOf(a.q, jj), mj = gatherOf(a.m, jj);
        V P, Pe;
        if constexpr (Symmetric) {
            P = qi + qj + Pi;
            Pe = qi + qj;
        } else {
            const V wj = gatherOf(a.w, jj);
            P = (qi + qj) * (wi * wj) + Pi;
            Pe = (qi + qj) * wi * wj;
        }
        for (int d = 0; d < Dim; ++d)
            acc[d] = ifElse(inRow, acc[d] - mj * P * g.gradW[d], acc[d]);
        for (int d = 0; d < Dim; ++d)
            vdotg += vij[d] * g.gradW[d];
        de = ifElse(inRow, de + half * mj * (Pe + Pi) * vdotg, de);
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        for (int d = 0; d < Dim; ++d)
            a.acc[d][i] = acc[d][l] + a.g[static_cast<std::size_t>(d)];
        a.de[i] = de[l];
    }
}

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION void momentumBlockT(const MomentumLaneArgs<Dim, Real>& a, std::int64_t first, PairLaneScratch& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.in.list;
    const LaneBlock<Real> b(list, first, a.in.rows);
    fit(s.j, b.longest * W);
    const V length = b.layOut(list, s.j.data());
    const V zero(Real(0)), half(Real(0.5)), alpha(Real(a.alpha)), beta(Real(a.beta)), eta(Real(a.eta));
    const V twoMu(Real(2) * a.mu), eta2(a.eta2);
    const bool velocity = a.av || a.morris;
    V xi[Dim], vi[Dim], acc[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.in.x[d]);
        vi[d] = velocity ? b.gather(a.v[d]) : zero;
        acc[d] = zero;
    }
    const V hi = b.gather(a.in.h), qi = b.gather(a.q);
    const V wi = a.symmetric ? zero : b.gather(a.w), ci = a.av ? b.gather(a.c) : zero;
    const V rhoi = velocity ? b.gather(a.rho) : zero;
    for (std::size_t k = 0; k < b.longest; ++k) {
        const std::uint32_t* jj = s.j.data() + k * W;
        const Mask<Real> inRow = V(Real(k)) < length;
        const PairGeometryLanes<K, Dim, Real> g(a.in, xi, hi, jj);
        const V qj = gatherOf(a.q, jj), mj = gatherOf(a.m, jj);
        V P = a.symmetric ? qi + qj : (qi + qj) * (wi * gatherOf(a.w, jj));
        const V rhoj = velocity ? gatherOf(a.rho, jj) : zero;
        if (a.av) { // Monaghan's Pi_ij (artificial_viscosity.hpp): 0 unless approaching
            V vdotx = zero;
            for (int d = 0; d < Dim; ++d)
                vdotx += (vi[d] - gatherOf(a.v[d], jj)) * g.dx[d];
            const V e = eta * g.hij;
            const V denom = g.r2 + e * e;
            const V hv = g.hij * vdotx;
            const V cbar = half * (ci + gatherOf(a.c, jj));
            const V rhobar = half * (rhoi + rhoj);
            P += ifElse(vdotx < zero, (-alpha * cbar * hv * denom + beta * hv * hv) / (denom * denom * rhobar), zero);
        }
        for (int d = 0; d < Dim; ++d)
            acc[d] = ifElse(inRow, acc[d] - mj * P * g.gradW[d], acc[d]);
        if (a.morris) { // MomentumBody::morrisCoefficient: 2 mu / (rho_i rho_j) x.grad W / (r^2 + eta2 h^2)
            V xdotg = zero;
            for (int d = 0; d < Dim; ++d)
                xdotg += g.dx[d] * g.gradW[d];
            const V denom = g.r2 + eta2 * g.hij * g.hij;
            const V coeff = twoMu / (rhoi * rhoj) * ifElse(denom > zero, xdotg / denom, zero);
            for (int d = 0; d < Dim; ++d)
                acc[d] = ifElse(inRow, acc[d] + mj * coeff * (vi[d] - gatherOf(a.vv[d], jj)), acc[d]);
        }
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        for (int d = 0; d < Dim; ++d)
            a.acc[d][i] = acc[d][l] + a.g[static_cast<std::size_t>(d)];
    }
}
