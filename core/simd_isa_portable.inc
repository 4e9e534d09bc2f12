// The 64-byte vector type of the portable build (any x86-64), included into its namespace by
// physics/water/continuity_momentum.cpp and physics/gas/gas_lanes.cpp. No include guard: included once per namespace.
// Plain GCC vectors: the compiler lowers them to SSE2 (or whatever the build targets); gathers and sqrt lane by lane.
template <class Real>
struct Isa {
    static constexpr int W = 64 / static_cast<int>(sizeof(Real));
    static constexpr bool packed = false;
    typedef Real N __attribute__((vector_size(64)));
    static N sqrt(N x) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = std::sqrt(x[l]);
        return r;
    }
    /// Whether any lane of a comparison's result is set.
    static bool any(decltype(N{} < N{}) m) {
        bool r = false;
        for (int l = 0; l < W; ++l)
            r |= m[l] != 0;
        return r;
    }
    static N gather(const Real* base, const std::uint32_t* idx) {
        N r;
        for (int l = 0; l < W; ++l)
            r[l] = base[idx[l]];
        return r;
    }
};
