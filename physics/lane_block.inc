// What the pair loops on SIMD lanes over particles share (physics/gas/gas_lanes.inc, physics/common/pair_lanes.inc):
// a block of W consecutive particles, their rows laid out [k][lane], and Box::minimumImage on lanes. Included into one
// namespace per instruction set after that namespace's Isa<Real> and core/simd_lanes.inc.
// No include guard: included once per namespace.

/// Box::minimumImage on lanes: its two selects.
template <int Dim, class Real>
[[gnu::always_inline]] inline Vec<Real> minimumImageOf(const Box<Dim, Real>& box, Vec<Real> dx, int d) {
    if (!box.periodic[d]) return dx;
    const Real L = box.hi[d] - box.lo[d];
    const Vec<Real> len(L), half(Real(0.5) * L);
    dx = ifElse(dx > half, dx - len, dx);
    dx = ifElse(dx < -half, dx + len, dx);
    return dx;
}

/// The block's particles: first .. first + lanes - 1, the last repeated to fill the register.
template <class Real>
struct LaneBlock {
    static constexpr int W = Isa<Real>::W;
    std::size_t i[W];
    std::uint32_t i32[W];
    int lanes;
    std::size_t longest = 0; // the longest row
    [[gnu::always_inline]] LaneBlock(const NeighbourList& list, std::int64_t first, std::int64_t n)
        : lanes(static_cast<int>(std::min<std::int64_t>(W, n - first))) {
        for (int l = 0; l < W; ++l) {
            i[l] = static_cast<std::size_t>(first + std::min(l, lanes - 1));
            i32[l] = static_cast<std::uint32_t>(i[l]);
            longest = std::max(longest, list.count(i[l]));
        }
    }
    [[gnu::always_inline]] Vec<Real> gather(const Real* base) const { return gatherOf(base, i32); }
    /// The rows laid out [k][lane] in J (kmax = longest entries per lane), a short row padded with the particle
    /// itself; returns each lane's row length.
    [[gnu::always_inline]] Vec<Real> layOut(const NeighbourList& list, std::uint32_t* J) const {
        Vec<Real> length(Real(0));
        for (int l = 0; l < W; ++l) {
            const auto row = list.neighbours(i[l]);
            length.set(l, Real(row.size()));
            for (std::size_t k = 0; k < longest; ++k)
                J[k * W + static_cast<std::size_t>(l)] = k < row.size() ? row[k] : i32[l];
        }
        return length;
    }
};

template <class Real>
[[gnu::noinline]] void fit(std::vector<Real>& v, std::size_t size) {
    if (v.size() < size) v.resize(size); // only grows: entries [0, size) are written before they are read
}
