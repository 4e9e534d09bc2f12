// The 64-byte vector type of the AVX-512 build, included into its namespace by physics/water/continuity_momentum.cpp
// and physics/gas/gas_lanes.cpp between `#pragma GCC push_options` / `target("avx512f,avx512vl,avx512dq,avx512bw")` and
// pop_options. Isa<Real> gives N, its comparison result M, its lane count W, select, broadcast, below, sqrt, gather,
// and (packed = true) loadTransposed of 64-byte (double) or 32-byte (float) records.
// No include guard: included once per namespace.
template <class Real>
struct Isa;
template <>
struct Isa<double> {
    static constexpr int W = 8;
    static constexpr bool packed = true;
    typedef double N __attribute__((vector_size(64)));
    using M = decltype(N{} < N{});
    [[gnu::always_inline]] static N select(M m, N a, N b) { return m ? a : b; }
    [[gnu::always_inline]] static N broadcast(double s) { return N{} + s; }
    /// The lanes where idx[l] < bound (the indices widened to the lanes' width: exact).
    [[gnu::always_inline]] static M below(const std::uint32_t* idx, std::uint32_t bound) {
        typedef std::uint32_t U __attribute__((vector_size(4 * W)));
        typedef std::uint64_t Wide __attribute__((vector_size(64)));
        U raw;
        std::memcpy(&raw, idx, sizeof raw);
        return __builtin_convertvector(raw, Wide) < (Wide{} + std::uint64_t(bound));
    }
    // out[f][l] = base[8 idx[l] + f]: the 64-byte records of 8 particles loaded and transposed (unpack, 2-source
    // permute, 128-bit shuffle: 24 shuffles for 8 gathers). Always inlined: as a call, its 8 outputs went through the
    // stack and the row ran 25 % slower.
    [[gnu::always_inline]] static void loadTransposed(const double* base, const std::uint32_t* idx, N (&out)[8]) {
        // (The maskz forms with every lane set: GCC 12 warns that the plain ones use an undefined source.)
        const __mmask8 all = 0xFF;
        __m512d r[8], t[8], u[8];
        for (int l = 0; l < 8; ++l)
            r[l] = _mm512_load_pd(base + 8 * static_cast<std::size_t>(idx[l]));
        for (int k = 0; k < 4; ++k) { // t[2k]: fields 0, 2, 4, 6 of rows 2k, 2k+1; t[2k+1]: fields 1, 3, 5, 7
            t[2 * k] = _mm512_maskz_unpacklo_pd(all, r[2 * k], r[2 * k + 1]);
            t[2 * k + 1] = _mm512_maskz_unpackhi_pd(all, r[2 * k], r[2 * k + 1]);
        }
        const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13),
                      hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
        for (int k = 0; k < 2; ++k) { // u[4k..4k+3]: fields (0|4), (2|6), (1|5), (3|7) of rows 4k .. 4k+3
            u[4 * k] = _mm512_permutex2var_pd(t[4 * k], lo, t[4 * k + 2]);
            u[4 * k + 1] = _mm512_permutex2var_pd(t[4 * k], hi, t[4 * k + 2]);
            u[4 * k + 2] = _mm512_permutex2var_pd(t[4 * k + 1], lo, t[4 * k + 3]);
            u[4 * k + 3] = _mm512_permutex2var_pd(t[4 * k + 1], hi, t[4 * k + 3]);
        }
        constexpr int field[4] = {0, 2, 1, 3};
        for (int k = 0; k < 4; ++k) {
            out[field[k]] = _mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0x44);
            out[field[k] + 4] = _mm512_maskz_shuffle_f64x2(all, u[k], u[4 + k], 0xEE);
        }
    }
    [[gnu::always_inline]] static N sqrt(N x) { return _mm512_maskz_sqrt_pd(__mmask8(0xFF), x); }
    // minOf / maxOf in one instruction: vminpd(x, y) is x < y ? x : y and vmaxpd(x, y) is x > y ? x : y (the second
    // operand on NaN and on equal zeros), so min(b, a) is b < a ? b : a (std::min(a, b)) and max(b, a) is
    // a < b ? b : a (std::max(a, b)).
    // (The maskz forms with every lane set, as above.)
    [[gnu::always_inline]] static N min(N a, N b) { return _mm512_maskz_min_pd(__mmask8(0xFF), b, a); }
    [[gnu::always_inline]] static N max(N a, N b) { return _mm512_maskz_max_pd(__mmask8(0xFF), b, a); }
    /// Whether any lane of a comparison's result is set.
    [[gnu::always_inline]] static bool any(decltype(N{} < N{}) m) {
        const __m512i b = reinterpret_cast<__m512i>(m);
        return _mm512_test_epi64_mask(b, b) != 0;
    }
    // Eight scalar loads and three inserts, not vgatherdpd: on this machine's AMD Zen 5 the hardware gather of the
    // pressure factor alone made the whole row about 25 % slower (docs/performance.md).
    [[gnu::always_inline]] static N gather(const double* base, const std::uint32_t* idx) {
        __m128d q[4];
        for (int k = 0; k < 4; ++k)
            q[k] = _mm_loadh_pd(_mm_load_sd(base + idx[2 * k]), base + idx[2 * k + 1]);
        const __m256d lo = _mm256_insertf128_pd(_mm256_zextpd128_pd256(q[0]), q[1], 1);
        const __m256d hi = _mm256_insertf128_pd(_mm256_zextpd128_pd256(q[2]), q[3], 1);
        return _mm512_maskz_insertf64x4(__mmask8(0xFF), _mm512_castpd256_pd512(lo), hi, 1);
    }
};
template <>
struct Isa<float> {
    static constexpr int W = 16;
    static constexpr bool packed = true;
    typedef float N __attribute__((vector_size(64)));
    using M = decltype(N{} < N{});
    [[gnu::always_inline]] static N select(M m, N a, N b) { return m ? a : b; }
    [[gnu::always_inline]] static N broadcast(float s) { return N{} + s; }
    /// The lanes where idx[l] < bound (the indices widened to the lanes' width: exact).
    [[gnu::always_inline]] static M below(const std::uint32_t* idx, std::uint32_t bound) {
        typedef std::uint32_t U __attribute__((vector_size(4 * W)));
        typedef std::uint32_t Wide __attribute__((vector_size(64)));
        U raw;
        std::memcpy(&raw, idx, sizeof raw);
        return __builtin_convertvector(raw, Wide) < (Wide{} + std::uint32_t(bound));
    }
    // out[f][l] = base[8 idx[l] + f]: the 32-byte records of 16 particles, record l and l + 8 in the two halves of one
    // register, then the 8 x 8 transpose of both halves at once (unpack, in-lane shuffle, 2-source permute: 24
    // shuffles for 16 neighbours, 2 per neighbour against 3 in double).
    [[gnu::always_inline]] static void loadTransposed(const float* base, const std::uint32_t* idx, N (&out)[8]) {
        const __mmask16 all = 0xFFFF;
        __m512 r[8], t[8], u[8];
        for (int k = 0; k < 8; ++k)
            r[k] = _mm512_maskz_insertf32x8(all, _mm512_castps256_ps512(_mm256_load_ps(base + 8 * std::size_t(idx[k]))),
                                            _mm256_load_ps(base + 8 * std::size_t(idx[k + 8])), 1);
        for (int k = 0; k < 4; ++k) { // t[2k]: fields (0, 1 | 4, 5) of rows 2k, 2k+1; t[2k+1]: fields (2, 3 | 6, 7)
            t[2 * k] = _mm512_maskz_unpacklo_ps(all, r[2 * k], r[2 * k + 1]);
            t[2 * k + 1] = _mm512_maskz_unpackhi_ps(all, r[2 * k], r[2 * k + 1]);
        }
        for (int k = 0; k < 2; ++k) { // u[4k + f]: field f (| f + 4) of rows 4k .. 4k+3
            u[4 * k] = _mm512_maskz_shuffle_ps(all, t[4 * k], t[4 * k + 2], 0x44);
            u[4 * k + 1] = _mm512_maskz_shuffle_ps(all, t[4 * k], t[4 * k + 2], 0xEE);
            u[4 * k + 2] = _mm512_maskz_shuffle_ps(all, t[4 * k + 1], t[4 * k + 3], 0x44);
            u[4 * k + 3] = _mm512_maskz_shuffle_ps(all, t[4 * k + 1], t[4 * k + 3], 0xEE);
        }
        const __m512i lo = _mm512_setr_epi32(0, 1, 2, 3, 16, 17, 18, 19, 8, 9, 10, 11, 24, 25, 26, 27);
        const __m512i hi = _mm512_setr_epi32(4, 5, 6, 7, 20, 21, 22, 23, 12, 13, 14, 15, 28, 29, 30, 31);
        for (int f = 0; f < 4; ++f) {
            out[f] = _mm512_permutex2var_ps(u[f], lo, u[4 + f]);
            out[f + 4] = _mm512_permutex2var_ps(u[f], hi, u[4 + f]);
        }
    }
    [[gnu::always_inline]] static N sqrt(N x) { return _mm512_maskz_sqrt_ps(__mmask16(0xFFFF), x); }
    [[gnu::always_inline]] static N min(N a, N b) { return _mm512_maskz_min_ps(__mmask16(0xFFFF), b, a); }
    [[gnu::always_inline]] static N max(N a, N b) { return _mm512_maskz_max_ps(__mmask16(0xFFFF), b, a); }
    [[gnu::always_inline]] static bool any(decltype(N{} < N{}) m) {
        const __m512i b = reinterpret_cast<__m512i>(m);
        return _mm512_test_epi32_mask(b, b) != 0;
    }
    // Scalar loads, as for double (8 % faster).
    [[gnu::always_inline]] static N gather(const float* base, const std::uint32_t* idx) {
        __m128 q[4];
        for (int k = 0; k < 4; ++k) {
            const std::uint32_t* j = idx + 4 * k;
            q[k] = _mm_setr_ps(base[j[0]], base[j[1]], base[j[2]], base[j[3]]);
        }
        const __m256 lo = _mm256_insertf128_ps(_mm256_castps128_ps256(q[0]), q[1], 1);
        const __m256 hi = _mm256_insertf128_ps(_mm256_castps128_ps256(q[2]), q[3], 1);
        return _mm512_castpd_ps(_mm512_maskz_insertf64x4(__mmask8(0xFF), _mm512_castpd256_pd512(_mm256_castps_pd(lo)),
                                                         _mm256_castps_pd(hi), 1));
    }
};
