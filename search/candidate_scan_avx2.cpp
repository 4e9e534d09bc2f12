// The AVX2 candidate scan (see candidate_scan.hpp): 4 doubles or 8 floats per step. AVX2 has no compress, so the
// hits are packed with a shuffle table indexed by the lane mask (16 byte-shuffles for 4 lanes, 256 permutations for
// 8), then stored whole and the cursor advanced by the number of hits.
#include "search/candidate_scan.hpp"

#include <immintrin.h>

#include <array>
#include <type_traits>

namespace sph {

#pragma GCC push_options
#pragma GCC target("avx2,popcnt")

namespace {

// For each 4-bit mask: the byte shuffle moving the selected 32-bit lanes to the front.
struct Pack4 {
    alignas(16) std::uint8_t bytes[16][16];
    Pack4() {
        for (int m = 0; m < 16; ++m) {
            int k = 0;
            for (int lane = 0; lane < 4; ++lane)
                if (m & (1 << lane)) {
                    for (int b = 0; b < 4; ++b)
                        bytes[m][4 * k + b] = static_cast<std::uint8_t>(4 * lane + b);
                    ++k;
                }
            for (int b = 4 * k; b < 16; ++b)
                bytes[m][b] = 0x80; // zero the rest
        }
    }
};

// For each 8-bit mask: the lane permutation moving the selected 32-bit lanes to the front.
struct Pack8 {
    alignas(32) std::int32_t lanes[256][8];
    Pack8() {
        for (int m = 0; m < 256; ++m) {
            int k = 0;
            for (int lane = 0; lane < 8; ++lane)
                if (m & (1 << lane)) lanes[m][k++] = lane;
            for (; k < 8; ++k)
                lanes[m][k] = 0;
        }
    }
};

const Pack4& pack4() {
    static const Pack4 t;
    return t;
}
const Pack8& pack8() {
    static const Pack8 t;
    return t;
}

template <class Real>
struct Avx2Lanes;

template <>
struct Avx2Lanes<double> {
    static constexpr int width = 4;
    using V = __m256d;
    using I = __m128i;    // 4 x 32-bit indices
    using Live = __m256i; // 64-bit lane mask for the loads
    static Live live(std::size_t rest) {
        const long long r = static_cast<long long>(rest < 4 ? rest : 4);
        return _mm256_cmpgt_epi64(_mm256_set1_epi64x(r), _mm256_setr_epi64x(0, 1, 2, 3));
    }
    static int liveBits(std::size_t rest) { return rest >= 4 ? 0xF : (1 << rest) - 1; }
    static V load(const double* p, Live m) { return _mm256_maskload_pd(p, m); }
    static V loadFull(const double* p) { return _mm256_loadu_pd(p); }
    static I loadIndexFull(const std::uint32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); }
    static V set1(double x) { return _mm256_set1_pd(x); }
    static V sub(V a, V b) { return _mm256_sub_pd(a, b); }
    static V add(V a, V b) { return _mm256_add_pd(a, b); }
    static V mul(V a, V b) { return _mm256_mul_pd(a, b); }
    static V gt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
    static V lt(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
    static V select(V mask, V yes, V no) { return _mm256_blendv_pd(no, yes, mask); }
    static int bits(V mask) { return _mm256_movemask_pd(mask); }
    static I iota(std::uint32_t j) {
        return _mm_add_epi32(_mm_set1_epi32(static_cast<int>(j)), _mm_setr_epi32(0, 1, 2, 3));
    }
    static I loadIndex(const std::uint32_t* p, std::size_t rest) {
        const int r = static_cast<int>(rest < 4 ? rest : 4);
        const __m128i m = _mm_cmpgt_epi32(_mm_set1_epi32(r), _mm_setr_epi32(0, 1, 2, 3));
        return _mm_maskload_epi32(reinterpret_cast<const int*>(p), m);
    }
    static int eqBits(I a, std::uint32_t s) {
        return _mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(a, _mm_set1_epi32(static_cast<int>(s)))));
    }
    static int gtuBits(I a, std::uint32_t s) { // unsigned a > s via the sign-flip trick
        const __m128i flip = _mm_set1_epi32(static_cast<int>(0x80000000u));
        const __m128i c =
            _mm_cmpgt_epi32(_mm_xor_si128(a, flip), _mm_xor_si128(_mm_set1_epi32(static_cast<int>(s)), flip));
        return _mm_movemask_ps(_mm_castsi128_ps(c));
    }
    static std::uint32_t* store(std::uint32_t* w, int m, I idx) {
        const __m128i shuffle = _mm_load_si128(reinterpret_cast<const __m128i*>(pack4().bytes[m]));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(w), _mm_shuffle_epi8(idx, shuffle));
        return w + __builtin_popcount(static_cast<unsigned>(m));
    }
};

template <>
struct Avx2Lanes<float> {
    static constexpr int width = 8;
    using V = __m256;
    using I = __m256i;
    using Live = __m256i;
    static Live live(std::size_t rest) {
        const int r = static_cast<int>(rest < 8 ? rest : 8);
        return _mm256_cmpgt_epi32(_mm256_set1_epi32(r), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    }
    static int liveBits(std::size_t rest) { return rest >= 8 ? 0xFF : (1 << rest) - 1; }
    static V load(const float* p, Live m) { return _mm256_maskload_ps(p, m); }
    static V loadFull(const float* p) { return _mm256_loadu_ps(p); }
    static I loadIndexFull(const std::uint32_t* p) { return _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)); }
    static V set1(float x) { return _mm256_set1_ps(x); }
    static V sub(V a, V b) { return _mm256_sub_ps(a, b); }
    static V add(V a, V b) { return _mm256_add_ps(a, b); }
    static V mul(V a, V b) { return _mm256_mul_ps(a, b); }
    static V gt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_GT_OQ); }
    static V lt(V a, V b) { return _mm256_cmp_ps(a, b, _CMP_LT_OQ); }
    static V select(V mask, V yes, V no) { return _mm256_blendv_ps(no, yes, mask); }
    static int bits(V mask) { return _mm256_movemask_ps(mask); }
    static I iota(std::uint32_t j) {
        return _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(j)), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    }
    static I loadIndex(const std::uint32_t* p, std::size_t rest) {
        return _mm256_maskload_epi32(reinterpret_cast<const int*>(p), live(rest));
    }
    static int eqBits(I a, std::uint32_t s) {
        return _mm256_movemask_ps(_mm256_castsi256_ps(_mm256_cmpeq_epi32(a, _mm256_set1_epi32(static_cast<int>(s)))));
    }
    static int gtuBits(I a, std::uint32_t s) {
        const __m256i flip = _mm256_set1_epi32(static_cast<int>(0x80000000u));
        const __m256i c = _mm256_cmpgt_epi32(_mm256_xor_si256(a, flip),
                                             _mm256_xor_si256(_mm256_set1_epi32(static_cast<int>(s)), flip));
        return _mm256_movemask_ps(_mm256_castsi256_ps(c));
    }
    static std::uint32_t* store(std::uint32_t* w, int m, I idx) {
        const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(pack8().lanes[m]));
        _mm256_storeu_si256(reinterpret_cast<__m256i*>(w), _mm256_permutevar8x32_epi32(idx, perm));
        return w + __builtin_popcount(static_cast<unsigned>(m));
    }
};

template <int Dim, class Real, bool Uniform, bool Periodic, bool Identity, bool Half>
std::uint32_t* scanAvx2Loop(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count, std::uint32_t* w) {
    using L = Avx2Lanes<Real>;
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
    const auto ri = L::set1(q.ri);
    const auto r2u = L::mul(ri, ri);
    // One step over candidates j .. j+W-1; Full: all W exist (plain loads), else the first `rest` (masked loads).
    auto step = [&](std::size_t j, std::size_t rest, auto full) {
        constexpr bool Full = decltype(full)::value;
        typename L::Live live{};
        if constexpr (!Full) live = L::live(rest);
        auto load = [&](const Real* p) {
            if constexpr (Full)
                return L::loadFull(p);
            else
                return L::load(p, live);
        };
        auto d2 = L::set1(Real(0));
        for (int d = 0; d < Dim; ++d) {
            auto dx = L::sub(xi[d], load(xs[d] + j));
            if constexpr (Periodic) {
                if (periodic[d]) { // the selects of Box::minimumImage
                    dx = L::select(L::gt(dx, half[d]), L::sub(dx, len[d]), dx);
                    dx = L::select(L::lt(dx, mhalf[d]), L::add(dx, len[d]), dx);
                }
            }
            d2 = L::add(d2, L::mul(dx, dx));
        }
        auto r2 = r2u;
        if constexpr (!Uniform) {
            const auto rj = load(q.rs + j);
            const auto r = L::select(L::gt(ri, rj), ri, rj); // ri > rj ? ri : rj, as in the scalar rule
            r2 = L::mul(r, r);
        }
        typename L::I idx;
        if constexpr (Identity)
            idx = L::iota(static_cast<std::uint32_t>(j));
        else if constexpr (Full)
            idx = L::loadIndexFull(q.order + j);
        else
            idx = L::loadIndex(q.order + j, rest);
        int keep = L::bits(L::lt(d2, r2)) & ~L::eqBits(idx, q.self);
        if constexpr (!Full) keep &= L::liveBits(rest);
        if constexpr (Half) keep &= L::gtuBits(idx, q.self);
        w = L::store(w, keep, idx);
    };
    for (int k = 0; k < count; ++k) {
        const std::size_t je = ranges[k].end;
        std::size_t j = ranges[k].begin;
        for (; j + W <= je; j += W)
            step(j, W, std::true_type{});
        if (j < je) step(j, je - j, std::false_type{});
    }
    return w;
}

template <int Dim, class Real, bool Uniform>
std::uint32_t* scanAvx2(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count, std::uint32_t* w) {
    bool periodic = false;
    for (int d = 0; d < Dim; ++d)
        periodic = periodic || q.periodic[d];
    switch ((periodic ? 4 : 0) + (q.order ? 0 : 2) + (q.half ? 1 : 0)) {
    case 0:
        return scanAvx2Loop<Dim, Real, Uniform, false, false, false>(q, ranges, count, w);
    case 1:
        return scanAvx2Loop<Dim, Real, Uniform, false, false, true>(q, ranges, count, w);
    case 2:
        return scanAvx2Loop<Dim, Real, Uniform, false, true, false>(q, ranges, count, w);
    case 3:
        return scanAvx2Loop<Dim, Real, Uniform, false, true, true>(q, ranges, count, w);
    case 4:
        return scanAvx2Loop<Dim, Real, Uniform, true, false, false>(q, ranges, count, w);
    case 5:
        return scanAvx2Loop<Dim, Real, Uniform, true, false, true>(q, ranges, count, w);
    case 6:
        return scanAvx2Loop<Dim, Real, Uniform, true, true, false>(q, ranges, count, w);
    default:
        return scanAvx2Loop<Dim, Real, Uniform, true, true, true>(q, ranges, count, w);
    }
}

} // namespace
#pragma GCC pop_options

template <int Dim, class Real, bool Uniform>
std::uint32_t* scanCandidatesAvx2(const ScanQuery<Dim, Real>& q, const CandidateRange* ranges, int count,
                                  std::uint32_t* w) {
    return scanAvx2<Dim, Real, Uniform>(q, ranges, count, w);
}

#define SPH_SCAN_AVX2_INSTANTIATE(DIM, REAL)                                                                           \
    template std::uint32_t* scanCandidatesAvx2<DIM, REAL, true>(const ScanQuery<DIM, REAL>&, const CandidateRange*,    \
                                                                int, std::uint32_t*);                                  \
    template std::uint32_t* scanCandidatesAvx2<DIM, REAL, false>(const ScanQuery<DIM, REAL>&, const CandidateRange*,   \
                                                                 int, std::uint32_t*)

SPH_SCAN_AVX2_INSTANTIATE(1, double);
SPH_SCAN_AVX2_INSTANTIATE(2, double);
SPH_SCAN_AVX2_INSTANTIATE(3, double);
SPH_SCAN_AVX2_INSTANTIATE(1, float);
SPH_SCAN_AVX2_INSTANTIATE(2, float);
SPH_SCAN_AVX2_INSTANTIATE(3, float);

} // namespace sph
