// BM_Pass_<pass>: the cost of one pass of the pipeline on its own, so a user can see what a correction or a solid
// model adds to a step. A periodic 2-D lattice (jittered by 0.1 dx, h = 1.3 dx, about 21 neighbours), spatially
// sorted, with density, pressure (Tait, gamma = 1), velocity, stress and the correction matrix filled in by one
// run of the pipeline before timing; then only the named pass runs. Reports pair interactions/s (full list).
#include <benchmark/benchmark.h>

#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "physics/pass.hpp"
#include "search/neighbour_search.hpp"

namespace {

using namespace sph;

struct Bed {
    Particles<2> p{0};
    Box<2> box = Box<2>::make({0, 0}, {1, 1}, {true, true});
    NeighbourList list;
    double dx = 0;
};

Bed makeBed(std::size_t n) {
    Bed b;
    const int m = std::max(4, static_cast<int>(std::lround(std::sqrt(double(n)))));
    b.dx = 1.0 / m;
    b.p = Particles<2>(std::size_t(m) * m);
    auto& p = b.p;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    std::mt19937_64 rng(3);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    std::size_t i = 0;
    for (int a = 0; a < m; ++a)
        for (int c = 0; c < m; ++c, ++i) {
            p.data("position", 0)[i] = (c + 0.5 + u(rng)) * b.dx;
            p.data("position", 1)[i] = (a + 0.5 + u(rng)) * b.dx;
            p.data("velocity", 0)[i] = 0.01 * u(rng);
            p.data("velocity", 1)[i] = 0.01 * u(rng);
            p.data("mass")[i] = b.dx * b.dx;
            p.data("smoothing_length")[i] = 1.3 * b.dx;
            p.data("density")[i] = 1;
        }
    return b;
}

void buildList(Bed& b) {
    AlignedVector<double> radius(b.p.size(), 2 * 1.3 * b.dx);
    NeighbourSearch<2> search(SearchType::SortedCells);
    search.build(PointSet<2, double>::of(b.p, radius), b.box);
    const auto order = search.order();
    b.p.reorder(order);
    search.build(PointSet<2, double>::of(b.p, radius), b.box);
    search.neighbours(b.list, ListKind::Full);
}

void runPass(benchmark::State& state, const Pass& timed) {
    Bed b = makeBed(static_cast<std::size_t>(state.range(0)));
    StressMomentum solid;
    solid.deviatoric = true;
    const std::vector<Pass> setup = {SummationDensity{},
                                     EquationOfState{EosType::Tait, 1.0, 1.0, 10.0},
                                     GradientCorrection{},
                                     ElasticStress{1.0, false},
                                     solid,
                                     timed};
    for (const auto& pass : setup)
        for (const auto& f : std::visit([](const auto& q) { return q.fields(); }, pass))
            b.p.addField(f.name, f.kind);
    buildList(b);
    const PassContext<2, double> ctx{b.p, b.list, b.box, KernelType::CubicSpline, HSymmetrisation::ArithmeticMean};
    for (const auto& pass : setup)
        std::visit([&](const auto& q) { q.run(ctx); }, pass);
    for (auto _ : state)
        std::visit([&](const auto& q) { q.run(ctx); }, timed);
    state.counters["pair-interactions/s"] =
        benchmark::Counter(double(b.list.pairCount()) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["nb/particle"] = double(b.list.pairCount()) / double(b.p.size());
    state.counters["threads"] = omp_get_max_threads();
}

const ArtificialViscosity kAv{1.0, 1.0, 0.1};

void BM_Pass_SummationDensity(benchmark::State& s) {
    runPass(s, SummationDensity{});
}
void BM_Pass_NormalisedDensity(benchmark::State& s) {
    runPass(s, NormalisedDensity{});
}
void BM_Pass_ReconstructedDensity(benchmark::State& s) {
    runPass(s, ReconstructedDensity{});
}
void BM_Pass_GradientCorrectionKernel(benchmark::State& s) {
    runPass(s, GradientCorrection{});
}
void BM_Pass_GradientCorrectionCspm(benchmark::State& s) {
    runPass(s, GradientCorrection{GradientCorrectionForm::Cspm});
}
void BM_Pass_StrainRate(benchmark::State& s) {
    runPass(s, StrainRate{});
}
void BM_Pass_StrainRateCorrected(benchmark::State& s) {
    runPass(s, StrainRate{true});
}
void BM_Pass_Xsph(benchmark::State& s) {
    runPass(s, Xsph{});
}
void BM_Pass_ElasticStress(benchmark::State& s) {
    runPass(s, ElasticStress{1.0, false});
}
void BM_Pass_Momentum(benchmark::State& s) {
    runPass(s, Momentum{PressureForm::Symmetric, kAv, 0.0, {0, 0, 0}});
}
void BM_Pass_StressMomentum(benchmark::State& s) {
    StressMomentum m;
    m.deviatoric = true;
    m.artificialViscosity = kAv;
    runPass(s, m);
}
void BM_Pass_StressMomentumArtificialStress(benchmark::State& s) {
    StressMomentum m;
    m.deviatoric = true;
    m.artificialViscosity = kAv;
    m.artificialStress = ArtificialStress{0.3, 4, 1.0 / std::sqrt(double(s.range(0)))};
    runPass(s, m);
}
void BM_Pass_StressMomentumCorrected(benchmark::State& s) {
    StressMomentum m;
    m.deviatoric = true;
    m.artificialViscosity = kAv;
    m.correctedGradient = true;
    runPass(s, m);
}

void passSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    b->Arg(small && small[0] == '1' ? 2000 : 1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_Pass_SummationDensity)->Apply(passSizes);
BENCHMARK(BM_Pass_NormalisedDensity)->Apply(passSizes);
BENCHMARK(BM_Pass_ReconstructedDensity)->Apply(passSizes);
BENCHMARK(BM_Pass_GradientCorrectionKernel)->Apply(passSizes);
BENCHMARK(BM_Pass_GradientCorrectionCspm)->Apply(passSizes);
BENCHMARK(BM_Pass_StrainRate)->Apply(passSizes);
BENCHMARK(BM_Pass_StrainRateCorrected)->Apply(passSizes);
BENCHMARK(BM_Pass_Xsph)->Apply(passSizes);
BENCHMARK(BM_Pass_ElasticStress)->Apply(passSizes);
BENCHMARK(BM_Pass_Momentum)->Apply(passSizes);
BENCHMARK(BM_Pass_StressMomentum)->Apply(passSizes);
BENCHMARK(BM_Pass_StressMomentumArtificialStress)->Apply(passSizes);
BENCHMARK(BM_Pass_StressMomentumCorrected)->Apply(passSizes);

} // namespace

// ---- The passes of the 3-D dam break (bench/dam_break_3d.hpp) on their own --------------------------------------
// BM_DamBreak3D_<part>/N: N fluid particles plus the walls, the state after the two warm-up steps of
// BM_Step_DamBreak3D (so velocities, density and pressure are those of a running dam break), the store in the order
// of the scene (walls last, as the engine keeps it). pair-interactions/s counts each ordered pair of the full list
// once per run of the timed part (for the fused loop: once for both passes, as the target counts them).
#include "bench/dam_break_3d.hpp"
#include "bench/float_walk.hpp"
#include "physics/water/continuity_momentum.hpp"

namespace {

using bench::DamBed;

template <class F>
void timeDamPart(benchmark::State& state, F&& part) {
    DamBed& b = bench::steppedDamBed(static_cast<std::size_t>(state.range(0)));
    part(b); // warm-up
    for (auto _ : state)
        part(b);
    state.counters["pair-interactions/s"] =
        benchmark::Counter(double(b.list.pairCount()) * double(state.iterations()), benchmark::Counter::kIsRate);
    state.counters["nb/particle"] = double(b.list.pairCount()) / double(b.p.size());
    state.counters["threads"] = omp_get_max_threads();
}

PassContext<3, double> damContext(DamBed& b) {
    return {b.p, b.list, b.box, b.kernel, HSymmetrisation::ArithmeticMean, b.fluid};
}

void BM_DamBreak3D_Search(benchmark::State& s) {
    NeighbourSearch<3> search(SearchType::SortedCells);
    timeDamPart(s, [&](DamBed& b) {
        search.build(PointSet<3, double>::of(b.p, b.radius), b.box);
        search.neighbours(b.list, ListKind::Full);
    });
}
void BM_DamBreak3D_Continuity(benchmark::State& s) {
    timeDamPart(s, [](DamBed& b) { b.continuity.run(damContext(b)); });
}
void BM_DamBreak3D_Momentum(benchmark::State& s) {
    timeDamPart(s, [](DamBed& b) { b.momentum.run(damContext(b)); });
}
// Both passes in one loop with the bodies of the separate passes (bit-identical to them), and the fast row kernel.
void BM_DamBreak3D_ContinuityMomentumGeneric(benchmark::State& s) {
    timeDamPart(s, [](DamBed& b) { runContinuityAndMomentum(b.continuity, b.momentum, damContext(b), false); });
}
void BM_DamBreak3D_ContinuityMomentum(benchmark::State& s) {
    timeDamPart(s, [](DamBed& b) { runContinuityAndMomentum(b.continuity, b.momentum, damContext(b), true); });
}

// The fast row kernel in float (16 lanes): the same loop over the same list, on float copies of the fields.
void BM_DamBreak3D_ContinuityMomentumFloat(benchmark::State& s) {
    DamBed& b = bench::steppedDamBed(static_cast<std::size_t>(s.range(0)));
    bench::FloatContinuityMomentum walk(b.p, b.momentum);
    walk.run(b.list, b.p.size());
    for (auto _ : s)
        walk.run(b.list, b.p.size());
    s.counters["pair-interactions/s"] =
        benchmark::Counter(double(b.list.pairCount()) * double(s.iterations()), benchmark::Counter::kIsRate);
    s.counters["threads"] = omp_get_max_threads();
}

void damSizes(benchmark::internal::Benchmark* b) {
    const char* small = std::getenv("SPH_BENCH_SMALL");
    if (small && small[0] == '1')
        b->Arg(2000);
    else
        b->Arg(100000)->Arg(1000000);
    b->Unit(benchmark::kMillisecond)->UseRealTime();
}

BENCHMARK(BM_DamBreak3D_Search)->Apply(damSizes);
BENCHMARK(BM_DamBreak3D_Continuity)->Apply(damSizes);
BENCHMARK(BM_DamBreak3D_Momentum)->Apply(damSizes);
BENCHMARK(BM_DamBreak3D_ContinuityMomentumGeneric)->Apply(damSizes);
BENCHMARK(BM_DamBreak3D_ContinuityMomentum)->Apply(damSizes);
BENCHMARK(BM_DamBreak3D_ContinuityMomentumFloat)->Apply(damSizes);

} // namespace
