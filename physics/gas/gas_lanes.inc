// The gas passes' blocks of kGasLanes particles (gas_lanes.hpp), written once and included into one namespace per
// instruction set by gas_lanes.cpp, after that namespace's Isa<Real> and core/simd_lanes.inc. Each expression is the
// scalar pass's (gradh_density.hpp, gas_force.hpp) in the scalar order, on lanes; where the scalar loop skips a pair,
// the lanes keep their sums by a select.
// No include guard: included once per namespace (after physics/lane_block.inc).

// ---- grad-h density ----------------------------------------------------------------------------------------------

template <class K, int Dim, class Real>
SPH_LANE_FUNCTION std::int64_t gradhBlockT(const GradhLaneArgs<Dim, Real>& a, std::int64_t first,
                                           GasLaneScratch<Real>& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.list;
    const LaneBlock<Real> b(list, first, a.n);
    const std::size_t kmax = b.longest;
    fit(s.j, kmax * W);
    fit(s.r, kmax * W);
    fit(s.m, kmax * W);
    fit(s.dw, kmax * W);
    std::uint32_t* __restrict J = s.j.data();
    Real* __restrict R = s.r.data();
    Real* __restrict M = s.m.data();
    Real* __restrict DW = s.dw.data();
    const V length = b.layOut(list, J);
    const V zero(Real(0)), etaD(a.etaD), tol(a.tol), far(std::numeric_limits<Real>::max());
    const V dim = V(Real(Dim));
    V xi[Dim], vi[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.x[d]);
        vi[d] = b.gather(a.v[d]);
    }
    // r_ij and m_j laid out [k][lane]; a short row padded beyond every support with no mass (W = 0 and
    // m (d W + r dW/dr) = 0 there: exact zeros added).
    for (std::size_t k = 0; k < kmax; ++k) {
        const std::uint32_t* jj = J + k * W;
        V r2 = zero;
        for (int d = 0; d < Dim; ++d) {
            const V dx = minimumImageOf(a.box, xi[d] - gatherOf(a.x[d], jj), d);
            r2 += dx * dx;
        }
        const Mask<Real> inRow = V(Real(k)) < length;
        ifElse(inRow, sqrtOf(r2), far).store(R + k * W);
        ifElse(inRow, gatherOf(a.m, jj), zero).store(M + k * W);
    }
    const V mi = b.gather(a.m);
    V hi = b.gather(a.h);
    const V hCover = V(a.grow) * hi; // the list holds every neighbour within kappa hCover
    V rhoi = zero, drho = zero;
    Mask<Real> active = zero == zero;
    for (int it = 0; it < a.maxIterations; ++it) {
        // rho(h) = sum_j m_j W(r_j, h) and sum_j m_j dW/dh = -sum_j m_j (d W + r dW/dr) / h, self term first. A lane
        // that has converged is evaluated again at its accepted h: the same values.
        V w0, dw0;
        K::evaluate(zero, hi, w0, dw0);
        V sum = mi * w0, sumH = mi * dim * w0;
        for (std::size_t k = 0; k < kmax; ++k) {
            const V r = V::load(R + k * W), m = V::load(M + k * W);
            V w, dwk;
            K::evaluate(r, hi, w, dwk);
            sum += m * w;
            sumH += m * (dim * w + r * dwk);
            dwk.store(DW + k * W);
        }
        rhoi = sum;
        drho = -sumH / hi;
        V hd = hi;
        for (int d = 1; d < Dim; ++d)
            hd *= hi;
        const V target = mi * etaD / hd;
        const V f = rhoi - target, fp = drho + dim * target / hi;
        // Newton-Raphson, each step kept within a factor 1.5 (and a plain halving/growth if f' <= 0).
        V hn = ifElse(fp > zero, hi - f / fp, ifElse(f > zero, V(Real(0.8)) * hi, V(Real(1.2)) * hi));
        hn = minOf(maxOf(hn, V(Real(0.5)) * hi), V(Real(1.5)) * hi);
        // Converged: keep this h. At the list's edge: stop there, and grow on in the next evaluation.
        active = active & !((absOf(hn - hi) < tol * hi) | ((hn >= hCover) & (hi == hCover)));
        if (!active.any()) break;
        hi = ifElse(active, minOf(hn, hCover), hi);
    }
    // div v and curl v with grad_i W(h_i) (dW/dr of the accepted h) and the grad-h factor (Price 2012).
    V dv = zero, c[3] = {zero, zero, zero};
    for (std::size_t k = 0; k < kmax; ++k) {
        const std::uint32_t* jj = J + k * W;
        const V r = V::load(R + k * W), mj = V::load(M + k * W), dw = V::load(DW + k * W);
        const Mask<Real> pair = (r > zero) & (V(Real(k)) < length);
        if (!pair.any()) continue;
        V dx[Dim], vij[Dim];
        for (int d = 0; d < Dim; ++d) {
            const V dxd = minimumImageOf(a.box, xi[d] - gatherOf(a.x[d], jj), d);
            if constexpr (Dim == 1)
                dx[d] = signOf(dxd); // r = |dx| exactly (sqrt(dx^2) is correctly rounded)
            else
                dx[d] = dxd / r;
            vij[d] = vi[d] - gatherOf(a.v[d], jj);
            dv = ifElse(pair, dv + mj * vij[d] * dx[d] * dw, dv);
        }
        if constexpr (Dim == 2) c[2] = ifElse(pair, c[2] + mj * (vij[0] * dx[1] - vij[1] * dx[0]) * dw, c[2]);
        if constexpr (Dim == 3)
            for (int d = 0; d < 3; ++d)
                c[d] = ifElse(
                    pair, c[d] + mj * (vij[(d + 1) % 3] * dx[(d + 2) % 3] - vij[(d + 2) % 3] * dx[(d + 1) % 3]) * dw,
                    c[d]);
    }
    std::int64_t failed = -1;
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        if (active.lane(l)) { // did not converge: nothing written
            if (failed < 0) failed = static_cast<std::int64_t>(i);
            continue;
        }
        const Real h = hi[l], rho = rhoi[l];
        a.h[i] = h;
        a.rho[i] = rho;
        const Real omega = 1 + h / (Dim * rho) * drho[l];
        a.omega[i] = omega;
        const Real scale = -1 / (omega * rho);
        a.divv[i] = scale * dv[l];
        a.curl[i] = std::abs(scale) * std::sqrt(c[0][l] * c[0][l] + c[1][l] * c[1][l] + c[2][l] * c[2][l]);
    }
    return failed;
}

// ---- the gas force -----------------------------------------------------------------------------------------------

template <class K, int Dim, class Real, bool PE, bool Conduct>
SPH_LANE_FUNCTION void gasForceBlockT(const GasForceLaneArgs<Dim, Real>& a, std::int64_t first,
                                      GasLaneScratch<Real>& s) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const NeighbourList& list = *a.list;
    const LaneBlock<Real> b(list, first, a.n);
    const std::size_t kmax = b.longest;
    // The neighbours laid out [k][lane]; a short row padded with the particle itself (r = 0: dropped as the scalar
    // loop drops it).
    fit(s.j, kmax * W);
    std::uint32_t* __restrict J = s.j.data();
    b.layOut(list, J);
    const V zero(Real(0)), half(Real(0.5)), one(Real(1)), beta(a.beta), au(a.conductivity);
    const V kappa(static_cast<Real>(K::kappa));
    const V kappa2 = kappa * kappa;
    V xi[Dim], vi[Dim], acc[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = b.gather(a.x[d]);
        vi[d] = b.gather(a.v[d]);
        acc[d] = zero;
    }
    const V hi = b.gather(a.h), hInvI = b.gather(a.hInv), qi = b.gather(a.q), ai = b.gather(a.alpha),
            rhoI = b.gather(a.rho), cI = b.gather(a.c);
    const V guI = PE ? b.gather(a.gu) : one;
    const V prI = Conduct ? b.gather(a.pr) : zero, uI = Conduct ? b.gather(a.u) : zero;
    V dui = zero, dissU = zero;
    for (std::size_t k = 0; k < kmax; ++k) {
        const std::uint32_t* jj = J + k * W;
        V dx[Dim], r2 = zero;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = minimumImageOf(a.box, xi[d] - gatherOf(a.x[d], jj), d);
            r2 += dx[d] * dx[d];
        }
        const V hj = gatherOf(a.h, jj);
        const V hmax = ifElse(hi > hj, hi, hj);
        const Mask<Real> pair = (r2 < kappa2 * hmax * hmax) & (r2 > zero); // within either support, not the particle
        if (!pair.any()) continue;
        const V r = sqrtOf(r2);
        V wi, dwi, wj, dwj;
        K::evaluate(r, hi, hInvI, wi, dwi);
        K::evaluate(r, hj, gatherOf(a.hInv, jj), wj, dwj);
        V w = zero; // v_ij . rhat_ij
        for (int d = 0; d < Dim; ++d) {
            if constexpr (Dim == 1)
                dx[d] = signOf(dx[d]); // r = |dx| exactly
            else
                dx[d] = dx[d] / r;
            w += (vi[d] - gatherOf(a.v[d], jj)) * dx[d];
        }
        const V mj = gatherOf(a.m, jj), qj = gatherOf(a.q, jj);
        const V fbar = half * (dwi + dwj); // gradbar W = fbar rhat
        V f;
        if constexpr (PE) { // (gamma-1)^2 u_i u_j (dW_i/P_i + dW_j/P_j)
            const V guJ = gatherOf(a.gu, jj);
            f = guJ * qi * dwi + guI * qj * dwj;
            dui = ifElse(pair, dui + guJ * qi * mj * w * dwi, dui);
        } else {
            f = qi * dwi + qj * dwj;
            dui = ifElse(pair, dui + one * qi * mj * w * dwi, dui);
        }
        const V rhobar = half * (rhoI + gatherOf(a.rho, jj));
        const Mask<Real> approaching = pair & (w < zero);
        if (approaching.any()) {
            const V aij = half * (ai + gatherOf(a.alpha, jj));
            const V vsig = cI + gatherOf(a.c, jj) - beta * w;
            const V Pi = -half * aij * vsig * w / rhobar;
            f = ifElse(approaching, f + Pi * fbar, f);
            dissU = ifElse(approaching, dissU + half * mj * Pi * w * fbar, dissU);
        }
        if constexpr (Conduct) {
            const V vu = a.bySpeed ? absOf(w) : sqrtOf(absOf(prI - gatherOf(a.pr, jj)) / rhobar);
            dissU = ifElse(pair, dissU + mj * au * vu * (uI - gatherOf(a.u, jj)) / rhobar * fbar, dissU);
        }
        for (int d = 0; d < Dim; ++d)
            acc[d] = ifElse(pair, acc[d] - mj * f * dx[d], acc[d]);
    }
    for (int l = 0; l < b.lanes; ++l) {
        const std::size_t i = b.i[l];
        for (int d = 0; d < Dim; ++d)
            a.acc[d][i] = acc[d][l];
        a.du[i] = dui[l] + dissU[l];
    }
}
