// The lanes as one 64-byte GCC vector, lowered by the compiler to whatever the build targets: the portable build of the
// sanitizer builds (SPH_LANES_PORTABLE_ONLY, core/simd_isa.hpp), where it compiles in a third of the time of
// core/simd_isa_split.inc and speed does not matter (GCC 12 makes its comparisons and selects lane by lane). The
// same IEEE operations lane by lane, so the same bits. Included into namespace portable by physics/lane_builds.inc and
// physics/water/continuity_momentum.cpp. No include guard: included once per namespace.
template <class Real>
struct Isa {
    static constexpr int W = 64 / static_cast<int>(sizeof(Real));
    static constexpr bool packed = false;
    typedef Real N __attribute__((vector_size(64)));
    using M = decltype(N{} < N{});
    [[gnu::always_inline]] static N select(M m, N a, N b) { return m ? a : b; }
    [[gnu::always_inline]] static N broadcast(Real s) { return N{} + s; }
    [[gnu::always_inline]] static N sqrt(N x) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = std::sqrt(x[l]);
        return r;
    }
    // std::min(a, b) and std::max(a, b) lane by lane.
    [[gnu::always_inline]] static N min(N a, N b) { return b < a ? b : a; }
    [[gnu::always_inline]] static N max(N a, N b) { return a < b ? b : a; }
    [[gnu::always_inline]] static bool any(M m) {
        bool r = false;
        for (int l = 0; l < W; ++l)
            r |= m[l] != 0;
        return r;
    }
    /// The lanes where idx[l] < bound.
    [[gnu::always_inline]] static M below(const std::uint32_t* idx, std::uint32_t bound) {
        M m;
        for (int l = 0; l < W; ++l)
            m[l] = idx[l] < bound ? -1 : 0;
        return m;
    }
    [[gnu::always_inline]] static N gather(const Real* base, const std::uint32_t* idx) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = base[idx[l]];
        return r;
    }
};
