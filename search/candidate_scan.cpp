#include "search/candidate_scan.hpp"

#include <immintrin.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <string>

namespace sph {

namespace {
std::atomic<int>& isaLimit() {
    static std::atomic<int> limit = [] {
        const char* v = std::getenv("SPH_SCAN_ISA");
        const std::string s = v ? v : "";
        return static_cast<int>(s == "portable" ? ScanIsa::Portable : s == "avx2" ? ScanIsa::Avx2 : ScanIsa::Avx512);
    }();
    return limit;
}
} // namespace

ScanIsa scanIsa() {
    static const ScanIsa cpu = [] {
        if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
            __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512bw"))
            return ScanIsa::Avx512;
        if (__builtin_cpu_supports("avx2")) return ScanIsa::Avx2;
        return ScanIsa::Portable;
    }();
    return static_cast<ScanIsa>(std::min(static_cast<int>(cpu), isaLimit().load(std::memory_order_relaxed)));
}

void setScanIsaLimit(ScanIsa limit) {
    isaLimit().store(static_cast<int>(limit), std::memory_order_relaxed);
}

template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesScalar(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                    std::uint32_t* w) {
    const Real r2u = q.ri * q.ri;
    for (int k = 0; k < count; ++k)
        for (std::size_t j = ranges[k].begin; j < ranges[k].end; ++j) {
            Real d2 = 0;
            for (int d = 0; d < Dim; ++d) {
                Real dx = q.xi[d] - q.xs[d][j];
                if (q.periodic[d]) { // the selects of Box::minimumImage
                    const Real L = q.length[d], half = Real(0.5) * L;
                    dx = dx > half ? dx - L : dx;
                    dx = dx < -half ? dx + L : dx;
                }
                d2 += dx * dx;
            }
            Real r2 = r2u;
            if constexpr (!Uniform) {
                const Real r = q.ri > q.rs[j] ? q.ri : q.rs[j];
                r2 = r * r;
            }
            const std::uint32_t oj = q.order ? q.order[j] : static_cast<std::uint32_t>(j);
            const bool keep = (d2 < r2) & (oj != q.self) & (!q.half | (oj > q.self));
            *w = oj;
            w += keep;
        }
    return w;
}

// Everything between push_options and pop_options is compiled for AVX-512; only scanCandidatesAvx512 (below, plain
// pointers in and out) crosses into it, so no vector type crosses an ABI boundary.
#pragma GCC push_options
#pragma GCC target("avx512f,avx512vl,avx512dq,avx512bw")

namespace {

// Lane-count-generic helpers: 8 doubles with 8 x 32-bit indices, or 16 floats with 16 x 32-bit indices.
template <class Real>
struct Lanes;

template <>
struct Lanes<double> {
    static constexpr int width = 8;
    using V = __m512d;
    using M = __mmask8;
    using I = __m256i;
    static V load(const double* p, M m) { return _mm512_maskz_loadu_pd(m, p); }
    static V set1(double x) { return _mm512_set1_pd(x); }
    static V sub(V a, V b) { return _mm512_sub_pd(a, b); }
    static V add(V a, V b) { return _mm512_add_pd(a, b); }
    static V mul(V a, V b) { return _mm512_mul_pd(a, b); }
    static V blend(M m, V a, V b) { return _mm512_mask_blend_pd(m, a, b); }
    static V maskSub(V a, M m, V b) { return _mm512_mask_sub_pd(a, m, a, b); }
    static V maskAdd(V a, M m, V b) { return _mm512_mask_add_pd(a, m, a, b); }
    static M lt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
    static M gt(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
    static I iota(std::uint32_t j) {
        return _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    }
    static I loadIndex(const std::uint32_t* p, M m) { return _mm256_maskz_loadu_epi32(m, p); }
    static M neq(I a, std::uint32_t s) { return _mm256_cmpneq_epu32_mask(a, _mm256_set1_epi32(static_cast<int>(s))); }
    static M gtu(I a, std::uint32_t s) { return _mm256_cmpgt_epu32_mask(a, _mm256_set1_epi32(static_cast<int>(s))); }
    static std::uint32_t* compress(std::uint32_t* w, M m, I idx) {
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(w), _mm256_maskz_compress_epi32(m, idx));
        return w + __builtin_popcount(m);
    }
};

template <>
struct Lanes<float> {
    static constexpr int width = 16;
    using V = __m512;
    using M = __mmask16;
    using I = __m512i;
    static V load(const float* p, M m) { return _mm512_maskz_loadu_ps(m, p); }
    static V set1(float x) { return _mm512_set1_ps(x); }
    static V sub(V a, V b) { return _mm512_sub_ps(a, b); }
    static V add(V a, V b) { return _mm512_add_ps(a, b); }
    static V mul(V a, V b) { return _mm512_mul_ps(a, b); }
    static V blend(M m, V a, V b) { return _mm512_mask_blend_ps(m, a, b); }
    static V maskSub(V a, M m, V b) { return _mm512_mask_sub_ps(a, m, a, b); }
    static V maskAdd(V a, M m, V b) { return _mm512_mask_add_ps(a, m, a, b); }
    static M lt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_LT_OQ); }
    static M gt(V a, V b) { return _mm512_cmp_ps_mask(a, b, _CMP_GT_OQ); }
    static I iota(std::uint32_t j) {
        return _mm512_add_epi32(_mm512_set1_epi32(static_cast<int>(j)),
                                _mm512_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15));
    }
    static I loadIndex(const std::uint32_t* p, M m) { return _mm512_maskz_loadu_epi32(m, p); }
    static M neq(I a, std::uint32_t s) { return _mm512_cmpneq_epu32_mask(a, _mm512_set1_epi32(static_cast<int>(s))); }
    static M gtu(I a, std::uint32_t s) { return _mm512_cmpgt_epu32_mask(a, _mm512_set1_epi32(static_cast<int>(s))); }
    static std::uint32_t* compress(std::uint32_t* w, M m, I idx) {
        _mm512_storeu_si512(w, _mm512_maskz_compress_epi32(m, idx));
        return w + __builtin_popcount(m);
    }
};

// The loop specialised on what is fixed for a whole search (periodicity, identity order, half list), so the hot
// loop holds only loads, arithmetic, the compare and the compress.
template <int Dim, class Real, bool Uniform, bool Periodic, bool Identity, bool Half>
std::uint32_t* scanAvx512Loop(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                              std::uint32_t* w) {
    using L = Lanes<Real>;
    using M = typename L::M;
    constexpr int W = L::width;
    typename L::V xi[Dim], len[Dim], half[Dim], mhalf[Dim];
    const Real* xs[Dim];
    bool periodic[Dim];
    for (int d = 0; d < Dim; ++d) {
        xs[d] = q.xs[d];
        periodic[d] = q.periodic[d];
        xi[d] = L::set1(q.xi[d]);
        len[d] = L::set1(q.length[d]);
        half[d] = L::set1(Real(0.5) * q.length[d]);
        mhalf[d] = L::set1(-(Real(0.5) * q.length[d]));
    }
    const Real* rs = q.rs;
    const std::uint32_t* order = q.order;
    const std::uint32_t self = q.self;
    const auto ri = L::set1(q.ri);
    const auto r2u = L::mul(ri, ri);
    for (int k = 0; k < count; ++k) {
        const std::size_t je = ranges[k].end;
        for (std::size_t j = ranges[k].begin; j < je; j += W) {
            const std::size_t rest = je - j;
            const M live =
                rest >= static_cast<std::size_t>(W) ? static_cast<M>(~M(0)) : static_cast<M>((M(1) << rest) - 1);
            auto d2 = L::set1(Real(0));
            for (int d = 0; d < Dim; ++d) {
                auto dx = L::sub(xi[d], L::load(xs[d] + j, live));
                if constexpr (Periodic) {
                    if (periodic[d]) {
                        dx = L::maskSub(dx, L::gt(dx, half[d]), len[d]);
                        dx = L::maskAdd(dx, L::lt(dx, mhalf[d]), len[d]);
                    }
                }
                d2 = L::add(d2, L::mul(dx, dx));
            }
            auto r2 = r2u;
            if constexpr (!Uniform) {
                const auto rj = L::load(rs + j, live);
                const auto r = L::blend(L::gt(ri, rj), rj, ri); // ri > rj ? ri : rj, as in the scalar rule
                r2 = L::mul(r, r);
            }
            typename L::I idx;
            if constexpr (Identity)
                idx = L::iota(static_cast<std::uint32_t>(j));
            else
                idx = L::loadIndex(order + j, live);
            M keep = static_cast<M>(L::lt(d2, r2) & live & L::neq(idx, self));
            if constexpr (Half) keep = static_cast<M>(keep & L::gtu(idx, self));
            w = L::compress(w, keep, idx);
        }
    }
    return w;
}

template <int Dim, class Real, bool Uniform>
std::uint32_t* scanAvx512(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count, std::uint32_t* w) {
    bool periodic = false;
    for (int d = 0; d < Dim; ++d)
        periodic = periodic || q.periodic[d];
    const int key = (periodic ? 4 : 0) + (q.order ? 0 : 2) + (q.half ? 1 : 0);
    switch (key) {
    case 0:
        return scanAvx512Loop<Dim, Real, Uniform, false, false, false>(q, ranges, count, w);
    case 1:
        return scanAvx512Loop<Dim, Real, Uniform, false, false, true>(q, ranges, count, w);
    case 2:
        return scanAvx512Loop<Dim, Real, Uniform, false, true, false>(q, ranges, count, w);
    case 3:
        return scanAvx512Loop<Dim, Real, Uniform, false, true, true>(q, ranges, count, w);
    case 4:
        return scanAvx512Loop<Dim, Real, Uniform, true, false, false>(q, ranges, count, w);
    case 5:
        return scanAvx512Loop<Dim, Real, Uniform, true, false, true>(q, ranges, count, w);
    case 6:
        return scanAvx512Loop<Dim, Real, Uniform, true, true, false>(q, ranges, count, w);
    default:
        return scanAvx512Loop<Dim, Real, Uniform, true, true, true>(q, ranges, count, w);
    }
}

} // namespace
#pragma GCC pop_options

template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesAvx512(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                    std::uint32_t* w) {
    return scanAvx512<Dim, Real, Uniform>(q, ranges, count, w);
}

#define SPH_SCAN_INSTANTIATE(DIM, REAL)                                                                                \
    template std::uint32_t* scanCandidatesScalar<DIM, REAL, true>(const ScanQuery<DIM, REAL>&, const CandidateRange*,  \
                                                                  int, std::uint32_t*);                                \
    template std::uint32_t* scanCandidatesScalar<DIM, REAL, false>(const ScanQuery<DIM, REAL>&, const CandidateRange*, \
                                                                   int, std::uint32_t*);                               \
    template std::uint32_t* scanCandidatesAvx512<DIM, REAL, true>(const ScanQuery<DIM, REAL>&, const CandidateRange*,  \
                                                                  int, std::uint32_t*);                                \
    template std::uint32_t* scanCandidatesAvx512<DIM, REAL, false>(const ScanQuery<DIM, REAL>&, const CandidateRange*, \
                                                                   int, std::uint32_t*)

SPH_SCAN_INSTANTIATE(1, double);
SPH_SCAN_INSTANTIATE(2, double);
SPH_SCAN_INSTANTIATE(3, double);
SPH_SCAN_INSTANTIATE(1, float);
SPH_SCAN_INSTANTIATE(2, float);
SPH_SCAN_INSTANTIATE(3, float);

} // namespace sph
