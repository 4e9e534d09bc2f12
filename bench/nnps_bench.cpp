// Micro-benchmarks of the neighbour-search (NNPS) variants: BM_Search_<Variant>_Build times the spatial structure,
// BM_Search_<Variant>_List the full CSR list from it. Jittered lattice, support radius 2 dx (about 33 neighbours
// in 3-D, 12 in 2-D), in a sorted store as the simulation keeps it. nanoflann's k-d tree radius search runs over
// the same points as the outside reference. BM_Search_ConvexHullShell is the lecture's fourth method, a different
// notion of neighbour (the minimal surrounding shell), from the sorted-cell candidates.
#include <benchmark/benchmark.h>

#include <omp.h>

#include <array>
#include <cmath>
#include <map>
#include <random>
#include <vector>

#include "search/convex_hull_shell.hpp"
#include "search/neighbour_search.hpp"

#ifdef SPH_HAVE_NANOFLANN
#include <nanoflann.hpp>
#endif

namespace {

using namespace sph;

template <int Dim>
struct Lattice {
    std::array<AlignedVector<double>, Dim> x;
    AlignedVector<double> r;
    Box<Dim> box;
    PointSet<Dim, double> view() const {
        PointSet<Dim, double> p;
        p.n = r.size();
        for (int d = 0; d < Dim; ++d)
            p.x[d] = x[d].data();
        p.radius = r.data();
        return p;
    }
};

/// Jittered lattice of about n points in the unit box, radius 2 dx, sorted into cell order once (as the simulation
/// keeps its store after every rebuild). Cached per (Dim, n): building 1e6 points is not what is measured.
template <int Dim>
const Lattice<Dim>& lattice(std::size_t n) {
    static std::map<std::size_t, Lattice<Dim>> cache;
    auto it = cache.find(n);
    if (it != cache.end()) return it->second;
    Lattice<Dim> L;
    const int perAxis = std::max(1, static_cast<int>(std::lround(std::pow(double(n), 1.0 / Dim))));
    const double dx = 1.0 / perAxis;
    std::mt19937_64 rng(12345);
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    std::array<int, Dim> idx{};
    for (;;) {
        for (int d = 0; d < Dim; ++d)
            L.x[d].push_back((idx[d] + 0.5) * dx + jitter(rng));
        L.r.push_back(2.0 * dx);
        int d = 0;
        while (d < Dim && ++idx[d] == perAxis)
            idx[d++] = 0;
        if (d == Dim) break;
    }
    std::array<double, Dim> lo{}, hi{};
    for (int d = 0; d < Dim; ++d)
        hi[d] = 1.0;
    L.box = Box<Dim>::make(lo, hi);
    SortedCellSearch<Dim> sorter;
    sorter.build(L.view(), L.box);
    const auto order = sorter.order();
    for (int d = 0; d < Dim; ++d) {
        AlignedVector<double> y(order.size());
        for (std::size_t k = 0; k < order.size(); ++k)
            y[k] = L.x[d][order[k]];
        L.x[d].swap(y);
    }
    return cache.emplace(n, std::move(L)).first->second;
}

void setCounters(benchmark::State& state, std::size_t n, std::size_t pairs) {
    const auto iters = static_cast<double>(state.iterations());
    state.counters["particles/s"] = benchmark::Counter(double(n) * iters, benchmark::Counter::kIsRate);
    state.counters["pairs/s"] = benchmark::Counter(double(pairs) * iters, benchmark::Counter::kIsRate);
    state.counters["nb/particle"] = n ? double(pairs) / double(n) : 0.0;
    state.counters["threads"] = omp_get_max_threads();
}

template <int Dim, SearchType T>
void BM_Build(benchmark::State& state) {
    const auto& L = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
    NeighbourSearch<Dim> search(T, 0.1 * L.r[0]);
    NeighbourList list;
    for (auto _ : state) {
        // The Verlet list's build is its candidate rebuild: force one each time by building from scratch.
        if constexpr (T == SearchType::VerletList) search = NeighbourSearch<Dim>(T, 0.1 * L.r[0]);
        search.build(L.view(), L.box);
        benchmark::ClobberMemory();
    }
    search.neighbours(list);
    setCounters(state, L.r.size(), 0);
    state.counters["nb/particle"] = double(list.pairCount()) / double(L.r.size());
}

template <int Dim, SearchType T>
void BM_List(benchmark::State& state) {
    const auto& L = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
    NeighbourSearch<Dim> search(T, 0.1 * L.r[0]);
    search.build(L.view(), L.box);
    NeighbourList list;
    search.neighbours(list); // warm-up: buffers reach their steady size
    for (auto _ : state) {
        search.neighbours(list);
        benchmark::DoNotOptimize(list.indices.data());
    }
    setCounters(state, L.r.size(), list.pairCount());
}

/// The lecture's convex-hull search (search/convex_hull_shell.hpp): the shell of every particle from its sorted-cell
/// candidates (the list is built once, outside the timing): a hull of about 12 (2-D) or 33 (3-D) mapped points per
/// particle. "pairs/s" counts the candidates processed, "shell/particle" the mean shell.
template <int Dim>
void BM_ConvexHullShell(benchmark::State& state) {
    const auto& L = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
    NeighbourSearch<Dim> search(SearchType::SortedCells);
    search.build(L.view(), L.box);
    NeighbourList candidates;
    search.neighbours(candidates);
    std::size_t shell = 0;
    for (auto _ : state) {
        const ConvexHullShell s = convexHullShell(L.view(), L.box, candidates);
        shell = s.shell.pairCount();
        benchmark::DoNotOptimize(s.shell.indices.data());
    }
    setCounters(state, L.r.size(), candidates.pairCount());
    state.counters["shell/particle"] = double(shell) / double(L.r.size());
}

#ifdef SPH_HAVE_NANOFLANN
template <int Dim>
struct NanoflannCloud {
    const Lattice<Dim>* L;
    std::size_t kdtree_get_point_count() const { return L->r.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return L->x[d][i]; }
    template <class BBox>
    bool kdtree_get_bbox(BBox&) const {
        return false;
    }
};
template <int Dim>
using NanoflannTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, NanoflannCloud<Dim>>,
                                                          NanoflannCloud<Dim>, Dim, std::uint32_t>;

template <int Dim>
void BM_Build_Nanoflann(benchmark::State& state) {
    const auto& L = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
    NanoflannCloud<Dim> cloud{&L};
    for (auto _ : state) {
        NanoflannTree<Dim> tree(Dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12));
        benchmark::DoNotOptimize(&tree);
    }
    setCounters(state, L.r.size(), 0);
}

/// Full radius search for every particle with nanoflann (unsorted results), parallel over particles like ours,
/// its results left in nanoflann's own per-query vectors: no CSR assembly, which if anything favours it.
template <int Dim>
void BM_List_Nanoflann(benchmark::State& state) {
    const auto& L = lattice<Dim>(static_cast<std::size_t>(state.range(0)));
    NanoflannCloud<Dim> cloud{&L};
    NanoflannTree<Dim> tree(Dim, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(12));
    const std::size_t n = L.r.size();
    const double R2 = L.r[0] * L.r[0]; // nanoflann's L2 adaptor works with squared distances
    std::vector<std::size_t> counts(n + 1);
    std::vector<std::vector<std::pair<std::uint32_t, double>>> scratch(static_cast<std::size_t>(omp_get_max_threads()));
    std::size_t pairs = 0;
    for (auto _ : state) {
        pairs = 0;
#pragma omp parallel reduction(+ : pairs)
        {
            auto& res = scratch[static_cast<std::size_t>(omp_get_thread_num())];
            nanoflann::SearchParams params(32, 0, false);
#pragma omp for schedule(static)
            for (std::size_t i = 0; i < n; ++i) {
                double q[Dim];
                for (int d = 0; d < Dim; ++d)
                    q[d] = L.x[d][i];
                res.clear();
                tree.radiusSearch(q, R2, res, params);
                counts[i + 1] = res.size() - 1; // without the particle itself
                pairs += res.size() - 1;
            }
        }
        benchmark::DoNotOptimize(counts.data());
    }
    setCounters(state, n, pairs);
}
#endif

// Sizes: the SPH_BENCH_SMALL environment variable (set by CI's smoke run) caps them at 1e4.
void sizes(benchmark::internal::Benchmark* b, bool allPairs) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    const bool tiny = small && small[0] == '1';
    for (long n : {10000L, 100000L, 1000000L}) {
        if ((allPairs || tiny) && n > 10000) break;
        b->Arg(tiny ? 2000 : n);
    }
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}
void sizesAll(benchmark::internal::Benchmark* b) {
    sizes(b, false);
}
void sizesAllPairs(benchmark::internal::Benchmark* b) {
    sizes(b, true);
}

#define SPH_SEARCH_BENCH(DIM, TYPE, NAME, SIZES)                                                                       \
    BENCHMARK(BM_Build<DIM, SearchType::TYPE>)->Name("BM_Search_" NAME "_Build/" #DIM "D")->Apply(SIZES);              \
    BENCHMARK(BM_List<DIM, SearchType::TYPE>)->Name("BM_Search_" NAME "_List/" #DIM "D")->Apply(SIZES)

#define SPH_SEARCH_BENCH_DIM(DIM)                                                                                      \
    SPH_SEARCH_BENCH(DIM, AllPairs, "AllPairs", sizesAllPairs);                                                        \
    SPH_SEARCH_BENCH(DIM, LinkedList, "LinkedList", sizesAll);                                                         \
    SPH_SEARCH_BENCH(DIM, SortedCells, "SortedCells", sizesAll);                                                       \
    SPH_SEARCH_BENCH(DIM, SortedCellsMorton, "SortedCellsMorton", sizesAll);                                           \
    SPH_SEARCH_BENCH(DIM, KdTree, "KdTree", sizesAll);                                                                 \
    SPH_SEARCH_BENCH(DIM, VerletList, "VerletList", sizesAll);                                                         \
    SPH_SEARCH_BENCH(DIM, MultilevelCells, "MultilevelCells", sizesAll)

SPH_SEARCH_BENCH_DIM(3);
SPH_SEARCH_BENCH_DIM(2);
BENCHMARK(BM_ConvexHullShell<3>)->Name("BM_Search_ConvexHullShell/3D")->Apply(sizesAllPairs);
BENCHMARK(BM_ConvexHullShell<2>)->Name("BM_Search_ConvexHullShell/2D")->Apply(sizesAllPairs);

#ifdef SPH_HAVE_NANOFLANN
BENCHMARK(BM_Build_Nanoflann<3>)->Name("BM_Search_Nanoflann_Build/3D")->Apply(sizesAll);
BENCHMARK(BM_List_Nanoflann<3>)->Name("BM_Search_Nanoflann_List/3D")->Apply(sizesAll);
BENCHMARK(BM_Build_Nanoflann<2>)->Name("BM_Search_Nanoflann_Build/2D")->Apply(sizesAll);
BENCHMARK(BM_List_Nanoflann<2>)->Name("BM_Search_Nanoflann_List/2D")->Apply(sizesAll);
#endif

} // namespace
