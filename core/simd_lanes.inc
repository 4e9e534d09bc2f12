// One register of lanes (8 doubles or 16 floats) with the arithmetic, comparisons and selects of the vectorised pair
// kernels, written once and included into one namespace per instruction set (physics/water/continuity_momentum.cpp,
// physics/gas/gas_lanes.cpp) after that namespace's Isa<Real>: the 64-byte lane type N (a GCC vector on AVX-512, native
// parts elsewhere: core/simd_isa_split.inc) and its comparison result M, the lane count W, select(M, N, N),
// broadcast, sqrt(N) and gather(base, idx). Every operation is the IEEE operation lane by lane, so with FMA contraction
// off a lane computes the same bits as the scalar expression it mirrors. ifElse, minOf, maxOf and expOf are the lane
// forms of kernels/lane_ops.hpp: the kernels' shape() then runs on lanes unchanged. The functions the kernels call
// (operators, comparisons, ifElse, minOf, maxOf, expOf) are plain inline: the kernels are compiled outside the target
// pragma, and GCC refuses to force a target function into them; the rest are always inlined. Every block and row
// function that uses them is [[gnu::flatten]], so every call is inlined there and no lane value is returned from a
// call: an out-of-line AVX-512 function returning one ends with vzeroupper, which clears its upper lanes (GCC 12; seen
// when a third build grew the files and the inliner left LaneBlock::gather out of line). No include guard: included
// once per namespace.

#ifndef SPH_LANE_FUNCTION
// What each block and row function is declared with. Not under the sanitizers (-O1): flattening them there took GCC 12
// over 20 minutes for one file; there the lane helpers that are not the kernels' are always inlined instead.
#if defined(__SANITIZE_ADDRESS__)
#define SPH_LANE_FUNCTION
#else
#define SPH_LANE_FUNCTION [[gnu::flatten]]
#endif
#endif

template <class Real>
struct Vec;

/// The lanes where a comparison held (all bits set) or not (0).
template <class Real>
struct Mask {
    using M = typename Isa<Real>::M;
    M m;
    bool lane(int l) const { return m[l] != 0; }
    [[gnu::always_inline]] bool any() const { return Isa<Real>::any(m); }
};

// The operators are namespace-scope templates, not friends defined in the class: GCC 12 compiles such friends without
// the enclosing `#pragma GCC target`, and a comparison compiled there is made lane by lane (measured: 8 vcomisd for
// one vcmppd).
template <class Real>
inline Mask<Real> operator&(Mask<Real> a, Mask<Real> b) {
    return {a.m & b.m};
}
template <class Real>
inline Mask<Real> operator|(Mask<Real> a, Mask<Real> b) {
    return {a.m | b.m};
}
template <class Real>
inline Mask<Real> operator!(Mask<Real> a) {
    return {~a.m};
}

template <class Real>
struct Vec {
    using N = typename Isa<Real>::N;
    N v;
    Vec() = default;
    Vec(N x) : v(x) {}
    explicit Vec(Real s) : v(Isa<Real>::broadcast(s)) {}
    /// W consecutive values from p (any alignment).
    [[gnu::always_inline]] static Vec load(const Real* p) {
        Vec r;
        std::memcpy(&r.v, p, sizeof r.v);
        return r;
    }
    [[gnu::always_inline]] void store(Real* p) const { std::memcpy(p, &v, sizeof v); }
    Real operator[](int l) const { return v[l]; }
    void set(int l, Real x) {
        if constexpr (requires { v.set(l, x); })
            v.set(l, x);
        else
            v[l] = x;
    }
};

template <class Real>
inline Vec<Real> operator+(Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(a.v + b.v);
}
template <class Real>
inline Vec<Real> operator-(Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(a.v - b.v);
}
template <class Real>
inline Vec<Real> operator*(Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(a.v * b.v);
}
template <class Real>
inline Vec<Real> operator/(Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(a.v / b.v);
}
template <class Real>
inline Vec<Real> operator-(Vec<Real> a) {
    return Vec<Real>(-a.v);
}
template <class Real>
inline Vec<Real>& operator+=(Vec<Real>& a, Vec<Real> b) {
    return a = a + b;
}
template <class Real>
inline Vec<Real>& operator-=(Vec<Real>& a, Vec<Real> b) {
    return a = a - b;
}
template <class Real>
inline Vec<Real>& operator*=(Vec<Real>& a, Vec<Real> b) {
    return a = a * b;
}
template <class Real>
inline Mask<Real> operator<(Vec<Real> a, Vec<Real> b) {
    return {a.v < b.v};
}
template <class Real>
inline Mask<Real> operator>(Vec<Real> a, Vec<Real> b) {
    return {a.v > b.v};
}
template <class Real>
inline Mask<Real> operator<=(Vec<Real> a, Vec<Real> b) {
    return {a.v <= b.v};
}
template <class Real>
inline Mask<Real> operator>=(Vec<Real> a, Vec<Real> b) {
    return {a.v >= b.v};
}
template <class Real>
inline Mask<Real> operator==(Vec<Real> a, Vec<Real> b) {
    return {a.v == b.v};
}

template <class Real>
inline Vec<Real> vsel(typename Isa<Real>::M m, Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(Isa<Real>::select(m, a.v, b.v));
}

template <class Real>
inline Vec<Real> ifElse(Mask<Real> c, Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(Isa<Real>::select(c.m, a.v, b.v));
}

template <class Real>
inline Vec<Real> minOf(Vec<Real> a, Vec<Real> b) { // b < a ? b : a
    return Vec<Real>(Isa<Real>::min(a.v, b.v));
}

template <class Real>
inline Vec<Real> maxOf(Vec<Real> a, Vec<Real> b) { // a < b ? b : a
    return Vec<Real>(Isa<Real>::max(a.v, b.v));
}

/// |x|, the sign bit cleared (std::abs).
template <class Real>
[[gnu::always_inline]] inline Vec<Real> absOf(Vec<Real> x) {
    return ifElse(x < Vec<Real>(Real(0)), -x, x) + Vec<Real>(Real(0)); // -0 + 0 = +0, as std::abs(-0)
}

template <class Real>
[[gnu::always_inline]] inline Vec<Real> sqrtOf(Vec<Real> x) {
    return Vec<Real>(Isa<Real>::sqrt(x.v));
}

/// std::exp lane by lane (the same bits as the scalar kernels; only the Gaussian calls it).
template <class Real>
inline Vec<Real> expOf(Vec<Real> x) {
    Vec<Real> r;
    for (int l = 0; l < Isa<Real>::W; ++l)
        r.set(l, std::exp(x[l]));
    return r;
}

/// copysign(1, x) for x != 0 (the unit vector of a 1-D pair).
template <class Real>
[[gnu::always_inline]] inline Vec<Real> signOf(Vec<Real> x) {
    return ifElse(x < Vec<Real>(Real(0)), Vec<Real>(Real(-1)), Vec<Real>(Real(1)));
}

/// The lanes of base[idx[l]].
template <class Real>
[[gnu::always_inline]] inline Vec<Real> gatherOf(const Real* base, const std::uint32_t* idx) {
    return Vec<Real>(Isa<Real>::gather(base, idx));
}

/// The lanes of Real(idx[l]) (exact below 2^53 in double, 2^24 in float).
template <class Real>
[[gnu::always_inline]] inline Vec<Real> lanesOf(const std::uint32_t* idx) {
    Real t[Isa<Real>::W];
    for (int l = 0; l < Isa<Real>::W; ++l)
        t[l] = Real(idx[l]);
    return Vec<Real>::load(t);
}
