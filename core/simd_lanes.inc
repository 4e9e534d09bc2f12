// One register of lanes (8 doubles or 16 floats) with the arithmetic, comparisons and selects of the vectorised pair
// kernels, written once and included into one namespace per instruction set (physics/water/continuity_momentum.cpp,
// physics/gas/gas_lanes.cpp) after that namespace's Isa<Real>: the 64-byte GCC vector type N, its lane count W,
// sqrt(N) and gather(base, idx). Every operation is the IEEE operation lane by lane, so with FMA contraction off a
// lane computes the same bits as the scalar expression it mirrors. ifElse, minOf, maxOf and expOf are the lane forms of
// kernels/lane_ops.hpp: the kernels' shape() then runs on lanes unchanged. The functions the kernels call (operators,
// comparisons, ifElse, minOf, maxOf, expOf) are plain inline: the kernels are compiled outside the target pragma, and
// GCC refuses to force an AVX-512 function into them; the rest are always inlined, so no 64-byte vector is returned
// from a call (GCC's -Wpsabi note on the changed ABI).
// No include guard: included once per namespace.

template <class Real>
struct Vec;

/// The lanes where a comparison held (all bits set) or not (0).
template <class Real>
struct Mask {
    using M = decltype(typename Isa<Real>::N{} < typename Isa<Real>::N{});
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
    explicit Vec(Real s) {
        for (int l = 0; l < Isa<Real>::W; ++l)
            v[l] = s;
    }
    /// W consecutive values from p (any alignment).
    [[gnu::always_inline]] static Vec load(const Real* p) {
        Vec r;
        std::memcpy(&r.v, p, sizeof r.v);
        return r;
    }
    [[gnu::always_inline]] void store(Real* p) const { std::memcpy(p, &v, sizeof v); }
    Real operator[](int l) const { return v[l]; }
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
inline Vec<Real> vsel(decltype(Vec<Real>{}.v < Vec<Real>{}.v) m, Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(m ? a.v : b.v);
}

template <class Real>
inline Vec<Real> ifElse(Mask<Real> c, Vec<Real> a, Vec<Real> b) {
    return Vec<Real>(c.m ? a.v : b.v);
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
        r.v[l] = std::exp(x.v[l]);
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
