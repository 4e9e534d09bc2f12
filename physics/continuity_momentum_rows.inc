// The fast row kernel of continuity + momentum (Wendland C2) (continuity_momentum.hpp), written once and included into
// one namespace per instruction set by continuity_momentum.cpp. The including namespace provides Isa<Real>: the native
// 512-bit vector type N (GCC vector extension), its lane count W, sqrt(N) and gather(base, idx).
// No include guard: included once per namespace.

/// One register of lanes (8 doubles or 16 floats) with the arithmetic of the kernel and the passes.
template <class Real>
struct Vec {
    using N = typename Isa<Real>::N;
    N v;
    Vec() = default;
    Vec(N x) : v(x) {}
    explicit Vec(Real s) {
        for (int l = 0; l < Isa<Real>::W; ++l)
            v[l] = s;
    }
    friend Vec operator+(Vec a, Vec b) { return Vec(a.v + b.v); }
    friend Vec operator-(Vec a, Vec b) { return Vec(a.v - b.v); }
    friend Vec operator*(Vec a, Vec b) { return Vec(a.v * b.v); }
    friend Vec operator/(Vec a, Vec b) { return Vec(a.v / b.v); }
    friend Vec operator-(Vec a) { return Vec(-a.v); }
};

template <class Real>
inline Vec<Real> vsel(decltype(Vec<Real>{}.v < Vec<Real>{}.v) m, Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(m ? a.v : b.v);
}

/// (1/r) dW/dr of Wendland C2 (kernels/wendland.hpp) without a division: with q = r/h, t = q/2, u = 1 - t,
/// dW/dr = sigma/h^d (1/h) df/dq and df/dq = -10 t u^3 (d = 2, 3) or -6 t u^2 (d = 1), so
/// (1/r) dW/dr = sigma/h^d (1/h^2) (-5 u^3) (or -3 u^2): finite at r = 0, where grad W = 0 anyway. u is clamped to
/// 0 outside the support, so the value vanishes there as the kernel's does.
template <int Dim, class Real>
inline Vec<Real> wendlandC2GradFactor(Vec<Real> u, Vec<Real> normOverH2) {
    if constexpr (Dim == 1)
        return normOverH2 * (Vec<Real>(Real(-3)) * (u * u));
    else
        return normOverH2 * (Vec<Real>(Real(-5)) * (u * u * u));
}

template <class K, int Dim, class Real, bool Av, bool UniformH, bool Periodic>
void continuityMomentumRowT(const ContinuityMomentumArgs<Dim, Real>& a, std::size_t i, const std::uint32_t* idx,
                            std::size_t count) {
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
    const bool symmetric = a.symmetric, weighted = a.weighted, uniformM = a.uniformMass;
    // Pressure factors (pressure_factors.hpp): q = p / rho^2 (symmetric form) or p with w = 1 / rho (average form).
    const V hi(a.h[i]), rhoi(a.rho[i]), invi(Real(1) / a.rho[i]), ci(a.c[i]), mUniform(a.m[i]), qi(a.q[i]);
    const V alpha(-a.alpha), beta(a.beta), eta(a.eta), sigma(K::template sigma<Real>());
    // With one h for the row (UniformH: every particle has the same h), the kernel's scale factors are the row's.
    const Real hInvRow = Real(1) / a.h[i];
    Real normRow = K::template sigma<Real>();
    for (int d = 0; d < K::dim; ++d)
        normRow *= hInvRow;
    const V hInvI(hInvRow), normOverH2I(normRow * hInvRow * hInvRow);
    V accC = zero;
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
        const V t = half * (r * hInv);
        const V u0 = one - t;
        const V u = vsel<Real>(u0.v > zero.v, u0, zero); // 0 at and beyond the support
        const V fr = wendlandC2GradFactor<Dim>(u, normOverH2);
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
    }
    // The lanes in lane order: the same sum on every instruction set and thread count.
    Real c = 0;
    for (int l = 0; l < W; ++l)
        c += accC.v[l];
    a.drho[i] = weighted ? a.rho[i] * c : c;
    for (int d = 0; d < Dim; ++d) {
        Real s = 0;
        for (int l = 0; l < W; ++l)
            s += accA[d].v[l];
        a.acc[d][i] = s + a.g[d];
    }
}

template <class K, int Dim, class Real, int... Keys>
constexpr std::array<ContinuityMomentumRow<Dim, Real>, sizeof...(Keys)> rowTable(std::integer_sequence<int, Keys...>) {
    return {&continuityMomentumRowT<K, Dim, Real, (Keys & 4) != 0, (Keys & 2) != 0, (Keys & 1) != 0>...};
}

/// The instantiation for what is fixed during a call: artificial viscosity, one h, a periodic axis.
template <class K, int Dim, class Real>
ContinuityMomentumRow<Dim, Real> pickRow(const ContinuityMomentumArgs<Dim, Real>& a) {
    static constexpr auto table = rowTable<K, Dim, Real>(std::make_integer_sequence<int, 8>{});
    bool periodic = false;
    for (int d = 0; d < Dim; ++d)
        periodic = periodic || a.periodic[d];
    return table[static_cast<std::size_t>((a.av ? 4 : 0) + (a.uniformH ? 2 : 0) + (periodic ? 1 : 0))];
}
