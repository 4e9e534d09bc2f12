// The 64-byte lane type of the builds without AVX-512: the portable one (any x86-64: four 16-byte SSE2 parts) and the
// AVX2 one (two 32-byte parts), included into their namespaces (physics/lane_builds.inc,
// physics/water/continuity_momentum.cpp) after `constexpr int kPartBytes` and inside that build's `#pragma GCC target`.
// No include guard: included once per namespace.
//
// Why parts, not one 64-byte GCC vector: without AVX-512, GCC 12 lowers a 64-byte vector's arithmetic to the native
// width, but its comparisons and selects lane by lane, with a branch per lane (`a < b ? a : b` on 8 doubles became 8
// vcomisd and 8 jumps under AVX2; on 32-byte vectors it is one vcmppd and one vblendvpd). So the lanes are held as
// native vectors, and every operation is that operation part by part: the same IEEE operation lane by lane, hence the
// same bits as the AVX-512 build and the scalar loops.
// Every function is always inlined, or plain inline where the kernels (compiled outside the target pragma) call it:
// see core/simd_lanes.inc.

template <class Real>
struct Lanes {
    static constexpr int L = kPartBytes / static_cast<int>(sizeof(Real)); // lanes per part
    static constexpr int P = 64 / kPartBytes;                             // parts
    typedef Real Part __attribute__((vector_size(kPartBytes)));
    Part p[P];
    Real operator[](int l) const { return p[l / L][l % L]; }
    void set(int l, Real x) { p[l / L][l % L] = x; }
};

/// A comparison's result: all bits set where it held, lane by lane (the integer of Real's width).
template <class Real>
struct LaneMask {
    using I = std::conditional_t<sizeof(Real) == 8, std::int64_t, std::int32_t>;
    static constexpr int L = Lanes<Real>::L, P = Lanes<Real>::P;
    typedef I Part __attribute__((vector_size(kPartBytes)));
    Part p[P];
    I operator[](int l) const { return p[l / L][l % L]; }
};

// The operators, part by part (namespace-scope templates, as core/simd_lanes.inc explains).
#define SPH_LANES_PARTWISE(RESULT, OP, A, B, EXPR)                                                                     \
    template <class Real>                                                                                              \
    inline RESULT<Real> operator OP(A<Real> a, B<Real> b) {                                                            \
        RESULT<Real> r;                                                                                                \
        for (int k = 0; k < Lanes<Real>::P; ++k)                                                                       \
            r.p[k] = EXPR;                                                                                             \
        return r;                                                                                                      \
    }
SPH_LANES_PARTWISE(Lanes, +, Lanes, Lanes, a.p[k] + b.p[k])
SPH_LANES_PARTWISE(Lanes, -, Lanes, Lanes, a.p[k] - b.p[k])
SPH_LANES_PARTWISE(Lanes, *, Lanes, Lanes, a.p[k] * b.p[k])
SPH_LANES_PARTWISE(Lanes, /, Lanes, Lanes, a.p[k] / b.p[k])
SPH_LANES_PARTWISE(LaneMask, <, Lanes, Lanes, a.p[k] < b.p[k])
SPH_LANES_PARTWISE(LaneMask, >, Lanes, Lanes, a.p[k] > b.p[k])
SPH_LANES_PARTWISE(LaneMask, <=, Lanes, Lanes, a.p[k] <= b.p[k])
SPH_LANES_PARTWISE(LaneMask, >=, Lanes, Lanes, a.p[k] >= b.p[k])
SPH_LANES_PARTWISE(LaneMask, ==, Lanes, Lanes, a.p[k] == b.p[k])
SPH_LANES_PARTWISE(LaneMask, &, LaneMask, LaneMask, a.p[k] & b.p[k])
SPH_LANES_PARTWISE(LaneMask, |, LaneMask, LaneMask, a.p[k] | b.p[k])
#undef SPH_LANES_PARTWISE

template <class Real>
inline Lanes<Real> operator-(Lanes<Real> a) {
    for (int k = 0; k < Lanes<Real>::P; ++k)
        a.p[k] = -a.p[k];
    return a;
}

template <class Real>
inline LaneMask<Real> operator~(LaneMask<Real> a) {
    for (int k = 0; k < Lanes<Real>::P; ++k)
        a.p[k] = ~a.p[k];
    return a;
}

template <class Real>
struct Isa {
    static constexpr int W = 64 / static_cast<int>(sizeof(Real));
    static constexpr bool packed = false;
    using N = Lanes<Real>;
    using M = LaneMask<Real>;
    static constexpr int P = N::P;
    /// m ? a : b, lane by lane.
    [[gnu::always_inline]] static N select(M m, N a, N b) {
        N r;
        for (int k = 0; k < P; ++k)
            r.p[k] = m.p[k] ? a.p[k] : b.p[k];
        return r;
    }
    [[gnu::always_inline]] static N broadcast(Real s) {
        N r;
        for (int k = 0; k < P; ++k)
            r.p[k] = typename N::Part{} + s;
        return r;
    }
    [[gnu::always_inline]] static N sqrt(N x) {
        for (int k = 0; k < P; ++k) {
            if constexpr (kPartBytes == 32 && sizeof(Real) == 8)
                x.p[k] = _mm256_sqrt_pd(x.p[k]);
            else if constexpr (kPartBytes == 32)
                x.p[k] = _mm256_sqrt_ps(x.p[k]);
            else if constexpr (sizeof(Real) == 8)
                x.p[k] = _mm_sqrt_pd(x.p[k]);
            else
                x.p[k] = _mm_sqrt_ps(x.p[k]);
        }
        return x;
    }
    // std::min(a, b) and std::max(a, b) lane by lane.
    [[gnu::always_inline]] static N min(N a, N b) { return select(b < a, b, a); }
    [[gnu::always_inline]] static N max(N a, N b) { return select(a < b, b, a); }
    /// Whether any lane of a comparison's result is set.
    [[gnu::always_inline]] static bool any(M m) {
        typename M::Part all = m.p[0];
        for (int k = 1; k < P; ++k)
            all |= m.p[k];
        if constexpr (kPartBytes == 32)
            return !_mm256_testz_si256(reinterpret_cast<__m256i>(all), reinterpret_cast<__m256i>(all));
        else
            return _mm_movemask_epi8(reinterpret_cast<__m128i>(all)) != 0;
    }
    /// The lanes where idx[l] < bound.
    [[gnu::always_inline]] static M below(const std::uint32_t* idx, std::uint32_t bound) {
        M m;
        for (int l = 0; l < W; ++l)
            m.p[l / N::L][l % N::L] = idx[l] < bound ? -1 : 0;
        return m;
    }
    [[gnu::always_inline]] static N gather(const Real* base, const std::uint32_t* idx) {
        N r = broadcast(Real(0));
        for (int l = 0; l < W; ++l)
            r.set(l, base[idx[l]]);
        return r;
    }
};
