// The 64-byte vector type of the portable build (any x86-64), included into its namespace by
// physics/water/continuity_momentum.cpp, physics/gas/gas_lanes.cpp and physics/common/pair_lanes.cpp. No include guard:
// included once per namespace. Plain GCC vectors: the compiler lowers them to SSE2 (or whatever the build targets);
// gathers and sqrt lane by lane. Every function is always inlined, here and in the AVX-512 build: a 64-byte vector
// returned from a call would cross GCC's changed ABI (-Wpsabi), and an out-of-line gather cost 1.5 % of a Sod step.
template <class Real>
struct Isa {
    static constexpr int W = 64 / static_cast<int>(sizeof(Real));
    static constexpr bool packed = false;
    typedef Real N __attribute__((vector_size(64)));
    [[gnu::always_inline]] static N sqrt(N x) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = std::sqrt(x[l]);
        return r;
    }
    // std::min(a, b) and std::max(a, b) lane by lane.
    [[gnu::always_inline]] static N min(N a, N b) { return b < a ? b : a; }
    [[gnu::always_inline]] static N max(N a, N b) { return a < b ? b : a; }
    /// Whether any lane of a comparison's result is set.
    [[gnu::always_inline]] static bool any(decltype(N{} < N{}) m) {
        bool r = false;
        for (int l = 0; l < W; ++l)
            r |= m[l] != 0;
        return r;
    }
    [[gnu::always_inline]] static N gather(const Real* base, const std::uint32_t* idx) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = base[idx[l]];
        return r;
    }
};
