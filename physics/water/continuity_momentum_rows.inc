// The fast row kernel of continuity + momentum (Wendland C2) (continuity_momentum.hpp), written once and included into
// one namespace per instruction set by continuity_momentum.cpp. The including namespace provides Isa<Real>: the 64-byte
// lane type N (core/simd_lanes.inc), its lane count W, sqrt(N) and gather(base, idx).
// No include guard: included once per namespace.

#include "core/simd_lanes.inc" // Vec<Real>, Mask<Real>, vsel

/// Lane l of x where idx[l] < bound, else 0.
template <class Real>
[[gnu::always_inline]] inline Vec<Real> keepBelow(const std::uint32_t* idx, std::uint32_t bound, Vec<Real> x) {
    return Vec<Real>(Isa<Real>::select(Isa<Real>::below(idx, bound), x.v, Vec<Real>(Real(0)).v));
}

/// (1 - u)^a - 1 by the binomial series of HydrostaticOffset (its coefficients, the same Horner order, so the same
/// bits as its scalar series()), in lanes.
template <class Real>
[[gnu::always_inline]] inline Vec<Real> hydrostaticSeries(const HydrostaticOffset& h, Vec<Real> u) {
    Vec<Real> s(Real(h.coeff[HydrostaticOffset::kTerms - 1]));
    for (int k = HydrostaticOffset::kTerms - 2; k >= 0; --k)
        s = Vec<Real>(Real(h.coeff[static_cast<std::size_t>(k)])) + u * s;
    return u * s;
}

template <class Real>
[[gnu::always_inline]] inline Vec<Real> vmax0(Vec<Real> a) {
    return vsel<Real>(a.v > Vec<Real>(Real(0)).v, a, Vec<Real>(Real(0)));
}

/// (1/r) dW/dr = sigma/h^d (1/h^2) (1/q) df/dq for each kernel but the Gaussian, from q = r/h and normOverH2 =
/// sigma/h^(d+2), 0 at and beyond the support (the kernels' shape(), kernels/*.hpp, divided by q in closed form):
/// - Wendland (t = q/2, u = max(1 - t, 0)): df/dq carries the factor t, so (1/q) df/dq is a polynomial in u and t,
///   finite at r = 0 (where grad W = 0 anyway): C2 -5 u^3 (1-D: -3 u^2); C4 -(14/3) u^5 (1 + 5t) (1-D: -7/2 u^4 (1 +
///   4t)); C6 -11/2 u^7 (1 + t (7 + 16 t)) (1-D: -3/2 u^6 (3 + t (18 + 35 t)));
/// - the splines: the inner piece (q < 1) is a polynomial with no constant term (cubic -3 + 9/4 q, quintic
///   -120 + q^2 (120 - 50 q)); the outer pieces are divided by q >= 1 (cubic -3/4 (2-q)^2 / q, quintic
///   -5 ((3-q)^4 - 6 (2-q)^4) / q with both terms clamped at 0).
template <class K, int Dim, class Real>
[[gnu::always_inline]] inline Vec<Real> gradFactor(Vec<Real> q, Vec<Real> normOverH2) {
    using V = Vec<Real>;
    if constexpr (std::is_same_v<K, CubicSpline<Dim>> || std::is_same_v<K, QuinticSpline<Dim>>) {
        V inner, outer;
        if constexpr (std::is_same_v<K, CubicSpline<Dim>>) {
            inner = V(Real(-3)) + V(Real(2.25)) * q;
            const V a = vmax0(V(Real(2)) - q);
            outer = V(Real(-0.75)) * (a * a) / q;
        } else {
            const V q2 = q * q;
            inner = V(Real(-120)) + q2 * (V(Real(120)) - V(Real(50)) * q);
            const V a = vmax0(V(Real(3)) - q), b = vmax0(V(Real(2)) - q);
            const V a4 = (a * a) * (a * a), b4 = (b * b) * (b * b);
            outer = V(Real(-5)) * (a4 - V(Real(6)) * b4) / q;
        }
        return normOverH2 * vsel<Real>(q.v < V(Real(1)).v, inner, outer); // q = 0 (padding) takes the inner piece
    } else {
        const V t = V(Real(0.5)) * q;
        const V u = vmax0(V(Real(1)) - t); // 0 at and beyond the support
        const V u2 = u * u;
        if constexpr (std::is_same_v<K, WendlandC2<Dim>>) {
            if constexpr (Dim == 1)
                return normOverH2 * (V(Real(-3)) * u2);
            else
                return normOverH2 * (V(Real(-5)) * (u2 * u));
        } else if constexpr (std::is_same_v<K, WendlandC4<Dim>>) {
            if constexpr (Dim == 1)
                return normOverH2 * (V(Real(-3.5)) * (u2 * u2) * (V(Real(1)) + V(Real(4)) * t));
            else
                return normOverH2 * (V(Real(-14.0 / 3.0)) * (u2 * u2 * u) * (V(Real(1)) + V(Real(5)) * t));
        } else {
            static_assert(std::is_same_v<K, WendlandC6<Dim>>, "gradFactor: no closed form for this kernel");
            if constexpr (Dim == 1)
                return normOverH2 *
                       (V(Real(-1.5)) * (u2 * u2 * u2) * (V(Real(3)) + t * (V(Real(18)) + V(Real(35)) * t)));
            else
                return normOverH2 *
                       (V(Real(-5.5)) * (u2 * u2 * u2 * u) * (V(Real(1)) + t * (V(Real(7)) + V(Real(16)) * t)));
        }
    }
}

template <class K, int Dim, class Real, bool Av, bool UniformH, bool Periodic, bool Diffusion>
SPH_LANE_FUNCTION void continuityMomentumRowT(const ContinuityMomentumArgs<Dim, Real>& a, std::size_t i,
                                              const std::uint32_t* idx, std::size_t count) {
    using V = Vec<Real>;
    constexpr int W = Isa<Real>::W;
    const V zero(Real(0)), half(Real(0.5)), one(Real(1));
    V xi[Dim], vi[Dim], accA[Dim], len[Dim], hlen[Dim], mhlen[Dim];
    for (int d = 0; d < Dim; ++d) {
        xi[d] = V(a.x[d][i]);
        vi[d] = V(a.v[d][i]);
        accA[d] = zero;
        len[d] = V(a.length[d]);
        hlen[d] = V(Real(0.5) * a.length[d]);
        mhlen[d] = V(-(Real(0.5) * a.length[d]));
    }
    const bool symmetric = a.symmetric, weighted = a.weighted, uniformM = a.uniformMass, morris = a.morris;
    const V mu2(a.mu2), morrisEta2(a.morrisEta2);
    // Pressure factors (pressure_factors.hpp): q = p / rho^2 (symmetric form) or p with w = 1 / rho (average form).
    const V hi(a.h[i]), rhoi(a.rho[i]), invi(Real(1) / a.rho[i]), ci(a.c[i]), mUniform(a.m[i]), qi(a.q[i]);
    const V alpha(-a.alpha), beta(a.beta), eta(a.eta), sigma(K::template sigma<Real>());
    // With one h for the row (UniformH: every particle has the same h), the kernel's scale factors are the row's.
    const Real hInvRow = Real(1) / a.h[i];
    Real normRow = K::template sigma<Real>();
    for (int d = 0; d < K::dim; ++d)
        normRow *= hInvRow;
    const V hInvI(hInvRow), normOverH2I(normRow * hInvRow * hInvRow);
    V accC = zero, accD = zero;
    // Density diffusion: u = uPerGdx g . dx of the hydrostatic offset (density_diffusion.cpp), once per row.
    const V uPerGdx(Diffusion && a.hydrostatic ? a.ddRho0OverB / a.ddPower(a.rho[i] / a.ddRho0) : Real(0));
    const auto fluid = static_cast<std::uint32_t>(std::min<std::size_t>(a.fluid, UINT32_MAX));
    const V uMax(Real(HydrostaticOffset::kMaxU));
    alignas(64) std::uint32_t tail[W];
    for (std::size_t k = 0; k < count; k += W) {
        const std::uint32_t* jj = idx + k;
        if (count - k < static_cast<std::size_t>(W)) { // pad the last chunk with i itself: dx = 0 adds exact zeros
            for (int l = 0; l < W; ++l)
                tail[l] = k + static_cast<std::size_t>(l) < count ? idx[k + static_cast<std::size_t>(l)]
                                                                  : static_cast<std::uint32_t>(i);
            jj = tail;
        }
        // The neighbours' x, v, rho, c: from the packed records (the same values) or gathered field by field.
        V xj[Dim], vj[Dim], rhoj, cj;
        bool loaded = false;
        if constexpr (Isa<Real>::packed)
            if (a.packed) {
                typename Isa<Real>::N cols[8];
                Isa<Real>::loadTransposed(a.packed, jj, cols);
                for (int d = 0; d < Dim; ++d)
                    xj[d] = V(cols[d]), vj[d] = V(cols[Dim + d]);
                rhoj = V(cols[2 * Dim]);
                cj = V(cols[2 * Dim + 1]);
                loaded = true;
            }
        if (!loaded) {
            for (int d = 0; d < Dim; ++d)
                xj[d] = V(Isa<Real>::gather(a.x[d], jj)), vj[d] = V(Isa<Real>::gather(a.v[d], jj));
            rhoj = V(Isa<Real>::gather(a.rho, jj));
            cj = Av ? V(Isa<Real>::gather(a.c, jj)) : zero;
        }
        V dx[Dim], vij[Dim];
        V r2 = zero;
        for (int d = 0; d < Dim; ++d) {
            dx[d] = xi[d] - xj[d];
            if constexpr (Periodic) // the selects of Box::minimumImage
                if (a.periodic[d]) {
                    dx[d] = vsel<Real>(dx[d].v > hlen[d].v, dx[d] - len[d], dx[d]);
                    dx[d] = vsel<Real>(dx[d].v < mhlen[d].v, dx[d] + len[d], dx[d]);
                }
            r2 = r2 + dx[d] * dx[d];
        }
        const V r(Isa<Real>::sqrt(r2.v));
        V h, hInv, normOverH2;
        if constexpr (UniformH) {
            h = hi, hInv = hInvI, normOverH2 = normOverH2I;
        } else {
            h = half * (hi + V(Isa<Real>::gather(a.h, jj)));
            hInv = one / h;
            V norm = sigma;
            for (int d = 0; d < K::dim; ++d)
                norm = norm * hInv;
            normOverH2 = norm * hInv * hInv;
        }
        const V fr = gradFactor<K, Dim>(r * hInv, normOverH2);
        V gradW[Dim];
        for (int d = 0; d < Dim; ++d) {
            gradW[d] = fr * dx[d];
            vij[d] = vi[d] - vj[d];
        }
        const V mj = uniformM ? mUniform : V(Isa<Real>::gather(a.m, jj));
        // Continuity (density.cpp): sum m_j v_ij . grad W, or m_j / rho_j v_ij . grad W.
        V vdotg = zero;
        for (int d = 0; d < Dim; ++d)
            vdotg = vdotg + vij[d] * gradW[d];
        if (weighted)
            accC = accC + (mj / rhoj) * vdotg;
        else
            accC = accC + mj * vdotg;
        // Momentum (force_bodies.hpp, MomentumBody): P_ij = q_i + q_j, or (p_i + p_j) w_i w_j.
        const V qj(Isa<Real>::gather(a.q, jj));
        V P;
        if (symmetric)
            P = qi + qj;
        else
            P = (qi + qj) * (invi * (one / rhoj));
        if constexpr (Av) { // ArtificialViscosity::operator()
            V vdotx = zero;
            for (int d = 0; d < Dim; ++d)
                vdotx = vdotx + vij[d] * dx[d];
            const V e = eta * h;
            const V denom = r2 + e * e;
            const V hv = h * vdotx;
            const V cbar = half * (ci + cj);
            const V rhobar = half * (rhoi + rhoj);
            const V pi = (alpha * cbar * hv * denom + beta * hv * hv) / (denom * denom * rhobar);
            P = P + vsel<Real>(vdotx.v < zero.v, pi, zero);
        }
        const V mP = mj * P;
        for (int d = 0; d < Dim; ++d)
            accA[d] = accA[d] - mP * gradW[d];
        if (morris) { // MomentumBody's Morris term: m_j 2 mu / (rho_i rho_j) x.grad W / (r^2 + eta^2 h^2) (v_i - vv_j)
            const V denom = r2 + morrisEta2 * h * h;
            const V ratio = vsel<Real>(denom.v > zero.v, (fr * r2) / denom, zero); // x.grad W = fr r^2
            const V mK = mj * (mu2 / (rhoi * rhoj) * ratio);
            for (int d = 0; d < Dim; ++d)
                accA[d] = accA[d] + mK * (vi[d] - V(Isa<Real>::gather(a.vv[d], jj)));
        }
        if constexpr (Diffusion) { // DensityDiffusion's pair body (density_diffusion.cpp), x_ji . grad W = -r^2 fr
            V drho = rhoj - rhoi;
            if (a.hydrostatic) {
                V gdx = zero;
                for (int d = 0; d < Dim; ++d)
                    gdx = gdx + V(a.ddG[d]) * dx[d];
                const V u = uPerGdx * gdx;
                V off = hydrostaticSeries(*a.offset, u);
                const auto far = vsel<Real>(u.v < zero.v, -u, u).v > uMax.v;
                if (Isa<Real>::any(
                        far)) // beyond the series' range (never in water at Mach 0.1): the exact form, lane by lane
                    for (int l = 0; l < W; ++l)
                        if (far[l]) off.set(l, a.offset->exact(u[l]));
                drho = drho - rhoi * off;
            }
            const V xg = -(fr * r2);
            const V term = V(Real(2)) * drho * xg / (r2 + V(Real(0.01)) * h * h) * h * mj / rhoj;
            // only fluid neighbours (walls carry an extrapolated density)
            accD = accD + keepBelow<Real>(jj, fluid, term);
        }
    }
    // The lanes in lane order: the same sum on every instruction set and thread count.
    Real c = 0;
    for (int l = 0; l < W; ++l)
        c += accC.v[l];
    Real rate = weighted ? a.rho[i] * c : c;
    if constexpr (Diffusion) {
        Real s = 0;
        for (int l = 0; l < W; ++l)
            s += accD.v[l];
        rate += a.ddScale * s;
    }
    a.drho[i] = rate;
    for (int d = 0; d < Dim; ++d) {
        Real s = 0;
        for (int l = 0; l < W; ++l)
            s += accA[d].v[l];
        a.acc[d][i] = s + a.g[d];
    }
}

template <class K, int Dim, class Real, int... Keys>
constexpr std::array<ContinuityMomentumRow<Dim, Real>, sizeof...(Keys)> rowTable(std::integer_sequence<int, Keys...>) {
    return {
        &continuityMomentumRowT<K, Dim, Real, (Keys & 4) != 0, (Keys & 2) != 0, (Keys & 1) != 0, (Keys & 8) != 0>...};
}

/// The instantiation for what is fixed during a call: artificial viscosity, one h, a periodic axis, diffusion.
template <class K, int Dim, class Real>
ContinuityMomentumRow<Dim, Real> pickRow(const ContinuityMomentumArgs<Dim, Real>& a) {
    static constexpr auto table = rowTable<K, Dim, Real>(std::make_integer_sequence<int, 16>{});
    bool periodic = false;
    for (int d = 0; d < Dim; ++d)
        periodic = periodic || a.periodic[d];
    return table[static_cast<std::size_t>((a.diffusion ? 8 : 0) + (a.av ? 4 : 0) + (a.uniformH ? 2 : 0) +
                                          (periodic ? 1 : 0))];
}

/// The row kernel for kernel type k; nullptr for the Gaussian.
template <int Dim, class Real>
ContinuityMomentumRow<Dim, Real> pick(KernelType k, const ContinuityMomentumArgs<Dim, Real>& a) {
    switch (k) {
    case KernelType::CubicSpline:
        return pickRow<CubicSpline<Dim>>(a);
    case KernelType::QuinticSpline:
        return pickRow<QuinticSpline<Dim>>(a);
    case KernelType::WendlandC2:
        return pickRow<WendlandC2<Dim>>(a);
    case KernelType::WendlandC4:
        return pickRow<WendlandC4<Dim>>(a);
    case KernelType::WendlandC6:
        return pickRow<WendlandC6<Dim>>(a);
    default:
        return nullptr;
    }
}
