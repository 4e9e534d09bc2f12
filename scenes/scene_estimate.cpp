/// @file
/// @brief The cost of a run from the parsed scene (scenes/scene_estimate.hpp): the particle counts of the blocks,
/// the live fields of the engine's rules, the pairs of lattice boxes, and the arrays the engine allocates by size.
#include "scenes/scene_estimate.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "engine/live_fields.hpp"
#include "engine/pipeline_plan.hpp"
#include "kernels/cubic_spline.hpp"
#include "physics/fused_walks.hpp"
#include "physics/integrated_fields.hpp"
#include "scenes/lattice_pairs.hpp"
#include "scenes/scene_spec.hpp"

namespace sph {
using namespace scene_detail;
namespace {

constexpr double kReal = sizeof(double); // the store's values (Real = double)
constexpr double kIndex = sizeof(std::uint32_t);
constexpr double kOffset = sizeof(std::size_t);

// HDF5 overhead, measured on this writer's files (contiguous datasets, no compression): a file's superblock, root
// group and attributes, and each dataset's object header.
constexpr double kHdf5File = 2500;
constexpr double kHdf5Dataset = 350;
// What a run adds to its resident memory whatever its size: the peak resident memory of shock_tube_liu (422 particles,
// 2 threads; bench/estimate_accuracy.sh) above the start less its estimated arrays, 5.7 - 0.2 MiB.
constexpr double kRuntime = 5.5 * 1024 * 1024;

double meanSpacing(const Block& b, int dim) {
    if (!b.random) return b.spacing;
    double volume = 1;
    for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
        volume *= b.hi[d] - b.lo[d];
    return std::pow(volume / static_cast<double>(b.count), 1.0 / dim);
}

// An annulus block as lattice boxes: each run of kept points along axis 0 of each row is one box, which counts its
// pairs exactly. Past kMaxRows rows (a fine 3-D shell) the block is its bounding box with the kept share as weight:
// pairs are bilinear in the weights, so its pairs among themselves come out low by that share (the estimate's
// memory of the neighbour list with them).
std::vector<LatticeBox> annulusRuns(const Block& b, int dim, LatticeBox whole) {
    constexpr std::int64_t kMaxRows = 2048;
    std::int64_t rows = 1;
    for (std::size_t d = 1; d < static_cast<std::size_t>(dim); ++d)
        rows *= b.cells[d];
    if (rows > kMaxRows) {
        whole.weight = static_cast<double>(b.total) / static_cast<double>(whole.points());
        return {whole};
    }
    std::vector<LatticeBox> runs;
    double x[3] = {0, 0, 0};
    for (std::int64_t r = 0; r < rows; ++r) {
        LatticeBox row = whole;
        std::int64_t q = r;
        for (std::size_t d = 1; d < static_cast<std::size_t>(dim); ++d) {
            const std::int64_t k = q % b.cells[d];
            q /= b.cells[d];
            row.origin[d] = whole.origin[d] + static_cast<double>(k) * b.spacing;
            row.n[d] = 1;
            x[d] = b.lo[d] + (static_cast<double>(k) + b.offset) * b.spacing; // forLattice's expression
        }
        std::int64_t start = -1;
        for (std::int64_t k = 0; k <= b.cells[0]; ++k) {
            bool kept = false;
            if (k < b.cells[0]) {
                x[0] = b.lo[0] + (static_cast<double>(k) + b.offset) * b.spacing;
                kept = keepPoint(b, x, dim);
            }
            if (kept && start < 0) start = k;
            if (!kept && start >= 0) {
                LatticeBox run = row;
                run.origin[0] = whole.origin[0] + static_cast<double>(start) * b.spacing;
                run.n[0] = k - start;
                runs.push_back(run);
                start = -1;
            }
        }
    }
    return runs;
}

// The lattice boxes of a block's particles (scenes/lattice_pairs.hpp): x = lo + (k + offset) spacing.
std::vector<LatticeBox> boxesOf(const Block& b, int dim, double radius) {
    const auto D = static_cast<std::size_t>(dim);
    LatticeBox whole;
    whole.radius = radius;
    if (b.random) { // a uniform density of count / volume over [lo, hi)
        whole.cloud = true;
        const double perAxis = std::pow(static_cast<double>(b.count), 1.0 / dim);
        for (std::size_t d = 0; d < D; ++d) {
            whole.origin[d] = b.lo[d];
            whole.extent[d] = b.hi[d] - b.lo[d];
            whole.step[d] = whole.extent[d] / perAxis;
        }
        return {whole};
    }
    for (std::size_t d = 0; d < D; ++d) {
        whole.origin[d] = b.lo[d] + b.offset * b.spacing;
        whole.step[d] = b.spacing;
        whole.n[d] = b.cells[d];
    }
    if (b.container) { // the grown box minus the inside
        LatticeBox inside = whole;
        inside.weight = -1;
        for (std::size_t d = 0; d < D; ++d) {
            const std::int64_t lo = b.container->walled[2 * d] ? b.container->layers : 0;
            inside.origin[d] = whole.origin[d] + static_cast<double>(lo) * b.spacing;
            inside.n[d] = std::llround((b.container->hi[d] - b.container->lo[d]) / b.spacing);
        }
        return {whole, inside};
    }
    if (b.boxes.empty() && b.annulus) return annulusRuns(b, dim, whole);
    if (b.boxes.empty()) return {whole};
    // A union of boxes on one lattice: the points of each box; overlaps (rare) scaled out by the exact total.
    std::vector<LatticeBox> out;
    double sum = 0;
    for (const auto& [lo, hi] : b.boxes) {
        LatticeBox q = whole;
        for (std::size_t d = 0; d < D; ++d) {
            const auto k0 = static_cast<std::int64_t>(std::ceil((lo[d] - whole.origin[d]) / b.spacing - 1e-9));
            const auto k1 = static_cast<std::int64_t>(std::ceil((hi[d] - whole.origin[d]) / b.spacing - 1e-9));
            const std::int64_t a = std::clamp<std::int64_t>(k0, 0, whole.n[d]);
            const std::int64_t e = std::clamp<std::int64_t>(k1, 0, whole.n[d]);
            q.origin[d] = whole.origin[d] + static_cast<double>(a) * b.spacing;
            q.n[d] = std::max<std::int64_t>(0, e - a);
        }
        if (q.points() > 0) out.push_back(q), sum += static_cast<double>(q.points());
    }
    for (auto& q : out)
        q.weight = sum > 0 ? static_cast<double>(b.total) / sum : 1;
    return out;
}

struct Plane {
    std::size_t axis;
    double at;
    bool fluidAbove; // the fluid lies at x > at (the container's lo face)
};

// The part of a (positive) box within `reach` of the plane, mirrored across it; n = 0 when none.
LatticeBox mirrored(LatticeBox q, const Plane& p, double reach) {
    const std::size_t d = p.axis;
    const double o = q.origin[d], s = q.step[d];
    std::int64_t k0 = 0, k1 = q.n[d]; // the kept index range [k0, k1)
    if (p.fluidAbove)
        k1 = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::ceil((p.at + reach - o) / s - 1e-9)), 0, q.n[d]);
    else
        k0 = std::clamp<std::int64_t>(static_cast<std::int64_t>(std::floor((p.at - reach - o) / s + 1e-9)) + 1, 0,
                                      q.n[d]);
    q.n[d] = std::max<std::int64_t>(0, k1 - k0);
    const double last = o + static_cast<double>(k1 - 1) * s; // the kept point farthest along the axis
    q.origin[d] = 2 * p.at - last;
    return q;
}

// The sorted-cell search's arrays over n points of `cells` cells (search/sorted_cells.hpp): the coordinate and radius
// copies, the order and cell keys, the cell starts and ranks.
double sortedCellBytes(double n, double cells, int dim) {
    return n * (dim * kReal + kReal + 2 * kIndex) + cells * (kOffset + kIndex);
}

double sphereVolume(int dim, double r) {
    return dim == 1 ? 2 * r : dim == 2 ? M_PI * r * r : 4.0 / 3.0 * M_PI * r * r * r;
}

double cubicCentre(int dim, double h) { // W(0) of the cubic spline, the energy deposit's weight at its centre
    return dim == 1 ? CubicSpline<1>::W(0.0, h) : dim == 2 ? CubicSpline<2>::W(0.0, h) : CubicSpline<3>::W(0.0, h);
}

// The adaptive policy's step for the initial state (integrators/time_step.hpp), from the blocks' values: CFL with
// the sound speed of the equation of state (Tait, isothermal: c0; ideal gas: sqrt(gamma (gamma - 1) e), the energy
// deposit's centre included), the body force, the viscosity.
double initialDt(const Spec& s, int dim) {
    const TimeStepPolicy& ts = s.timestep;
    double c0 = 0, mu = 0;
    for (const auto& pass : s.passes) {
        mu = std::max(mu, passViscosity(pass));
        c0 = std::max(c0, soundSpeedAtRest(pass));
    }
    const double g = std::hypot(s.gravity[0], s.gravity[1], s.gravity[2]);
    double dt = std::numeric_limits<double>::infinity();
    for (const Block& b : s.blocks) {
        if (b.boundary || b.wall != BoundaryKind::None || b.total == 0) continue;
        double c = c0;
        if (s.idealGamma) {
            double e = b.internalEnergy.value_or(0);
            if (b.energyDeposit)
                e += b.energyDeposit->energy * cubicCentre(dim, b.energyDeposit->radius / CubicSpline<1>::kappa) /
                     b.density;
            const double gamma = *s.idealGamma;
            c = std::max(c, std::sqrt(std::max(0.0, gamma * (gamma - 1) * e)));
        }
        double v = 0;
        for (double x : b.velocity)
            v += x * x;
        if (b.velocityField) v += b.velocityField->amplitude * b.velocityField->amplitude;
        const double h = *b.h, speed = c + std::sqrt(v);
        if (speed > 0) dt = std::min(dt, ts.cfl * h / speed);
        if (g > 0) dt = std::min(dt, ts.force * std::sqrt(h / g));
        if (mu > 0) dt = std::min(dt, ts.viscous * b.density * h * h / mu);
    }
    if (!std::isfinite(dt)) dt = ts.dt;
    return std::clamp(dt, ts.dtMin, ts.dtMax);
}

} // namespace

std::int64_t expectedSteps(const Scene& scene, double dt) {
    if (!std::isfinite(scene.endTime)) return scene.maxSteps > 0 ? scene.maxSteps : -1;
    if (!(dt > 0)) return -1;
    std::int64_t steps = 0;
    double t = 0;
    std::int64_t k = 1;
    const double interval = scene.output.interval;
    while (t < scene.endTime * (1 - 1e-12)) {
        const double next = interval > 0 ? std::min(scene.endTime, static_cast<double>(k++) * interval) : scene.endTime;
        if (next <= t) continue;
        steps += static_cast<std::int64_t>(std::ceil((next - t) / dt * (1 - 1e-9)));
        t = next;
        if (steps > (std::int64_t{1} << 52) || (scene.maxSteps > 0 && steps >= scene.maxSteps)) break;
    }
    return scene.maxSteps > 0 ? std::min(steps, scene.maxSteps) : steps;
}

namespace {

// The scene with every block's spacing (and smoothing length) times f: the lattices keep their extents (the cell
// counts rounded), a container its inside and its layers, a random block its density of points per volume.
Spec scaled(Spec s, double f) {
    const auto D = static_cast<std::size_t>(s.header.dimension);
    for (Block& b : s.blocks) {
        if (b.h) *b.h *= f;
        if (b.wall == BoundaryKind::Mirror) continue;
        if (b.random) {
            b.count = b.total = std::max<std::int64_t>(
                1, std::llround(static_cast<double>(b.count) / std::pow(f, static_cast<double>(D))));
            continue;
        }
        const double old = b.spacing;
        double boxPoints = 1; // the bounding box's lattice points before the change: an annulus keeps a share of them
        for (std::int64_t c : b.cells)
            boxPoints *= static_cast<double>(c);
        const double kept = static_cast<double>(b.total) / boxPoints;
        b.spacing *= f;
        if (b.container)
            for (std::size_t d = 0; d < D; ++d) {
                const auto layers = static_cast<double>(b.container->layers);
                if (b.container->walled[2 * d]) b.lo[d] += layers * (old - b.spacing);
                if (b.container->walled[2 * d + 1]) b.hi[d] -= layers * (old - b.spacing);
            }
        b.total = 1;
        for (std::size_t d = 0; d < D; ++d) {
            b.cells[d] = std::max<std::int64_t>(1, std::llround((b.hi[d] - b.lo[d]) / b.spacing));
            b.total *= b.cells[d];
        }
        if (b.container) {
            std::int64_t inside = 1;
            for (std::size_t d = 0; d < D; ++d)
                inside *= std::llround((b.container->hi[d] - b.container->lo[d]) / b.spacing);
            b.total -= inside;
        } else if (!b.boxes.empty()) {
            b.total = 0;
            for (const auto& [lo, hi] : b.boxes) {
                std::int64_t n = 1;
                for (std::size_t d = 0; d < D; ++d)
                    n *= std::max<std::int64_t>(0, std::llround((hi[d] - lo[d]) / b.spacing));
                b.total += n;
            }
        }
        if (b.annulus) { // the same share of the new bounding box
            double box = 1;
            for (std::int64_t c : b.cells)
                box *= static_cast<double>(c);
            b.total = std::max<std::int64_t>(1, std::llround(kept * box));
        }
    }
    return s;
}

SceneEstimate estimateSpec(const Spec& s, const Scene& scene, int threads);

} // namespace

SceneEstimate estimateScene(const Scene& scene, int threads) {
    return estimateSpec(parseSpec(scene.table, scene.name), scene, threads);
}

double largestSpacingThatFits(const Scene& scene, int threads, double budget, bool output) {
    const Spec s = parseSpec(scene.table, scene.name);
    auto cost = [&](double f) {
        const SceneEstimate e = estimateSpec(f == 1 ? s : scaled(s, f), scene, threads);
        return static_cast<double>(output ? e.outputBytes : e.memory.peak());
    };
    const SceneEstimate now = estimateSpec(s, scene, threads);
    double lo = 1, hi = 2; // cost(lo) > budget; find hi with cost(hi) <= budget, then bisect
    while (cost(hi) > budget) {
        lo = hi, hi *= 2;
        if (hi > 1e6) return 0; // no spacing fits (e.g. the runtime alone exceeds the budget)
    }
    for (int k = 0; k < 30; ++k) {
        const double mid = 0.5 * (lo + hi);
        (cost(mid) > budget ? lo : hi) = mid;
    }
    return now.finestSpacing * hi;
}

namespace {

SceneEstimate estimateSpec(const Spec& s, const Scene& scene, int threads) {
    const int dim = s.header.dimension;
    const auto D = static_cast<std::size_t>(dim);
    SceneEstimate e;
    e.dimension = dim;
    e.threads = std::max(1, threads);
    const double kappa = visitKernel<1>(s.kernel, [](auto k) { return double(decltype(k)::kappa); });
    const double searchScale = searchScaleOf(s.passes); // as the simulation: room for gradh_density to grow h

    // ---- particles by block, and their lattice boxes
    std::array<double, 3> period{0, 0, 0};
    if (s.hasDomain)
        for (std::size_t d = 0; d < D; ++d)
            if (s.periodic[d]) period[d] = s.hi[d] - s.lo[d];
    std::vector<std::vector<LatticeBox>> boxes(s.blocks.size());
    std::vector<Plane> planes;
    std::vector<LatticeBox> all, fluid;
    double hmaxFluid = 0, rmax = 0;
    e.finestSpacing = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.blocks.size(); ++k) {
        const Block& b = s.blocks[k];
        BlockEstimate be;
        be.path = b.path;
        be.particles = static_cast<std::size_t>(b.total);
        be.spacing = meanSpacing(b, dim);
        be.h = b.h.value_or(0);
        if (b.wall == BoundaryKind::Mirror) {
            be.role = "mirror wall (no particles)";
            for (std::size_t d = 0; d < D; ++d)
                for (int side = 0; side < 2; ++side)
                    if (b.container->walled[2 * d + static_cast<std::size_t>(side)])
                        planes.push_back({d, side == 0 ? b.container->lo[d] : b.container->hi[d], side == 0});
        } else if (b.wall == BoundaryKind::Repulsive) {
            be.role = "repulsive wall points";
            e.wallPoints += be.particles;
        } else {
            be.role = b.boundary ? "fixed boundary" : "fluid";
            (b.boundary ? e.fixed : e.moving) += be.particles;
            e.finestSpacing = std::min(e.finestSpacing, be.spacing);
            const double radius = kappa * be.h * searchScale;
            rmax = std::max(rmax, radius);
            boxes[k] = boxesOf(b, dim, radius);
            all.insert(all.end(), boxes[k].begin(), boxes[k].end());
            if (!b.boundary) {
                hmaxFluid = std::max(hmaxFluid, be.h);
                fluid.insert(fluid.end(), boxes[k].begin(), boxes[k].end());
            }
        }
        e.blocks.push_back(be);
    }
    e.particles = e.moving + e.fixed;
    if (!std::isfinite(e.finestSpacing)) e.finestSpacing = 0;

    // ---- mirror ghosts: every box within reach of a plane, mirrored once per plane and per corner of planes
    std::vector<LatticeBox> ghosts;
    const double reach = 1.1 * kappa * searchScale * hmaxFluid; // engine/simulation.cpp, mirrorReach
    for (unsigned mask = 1; mask < (1u << planes.size()) && planes.size() <= 8; ++mask) {
        std::vector<const Plane*> subset;
        bool distinct = true;
        for (std::size_t p = 0; p < planes.size(); ++p)
            if (mask & (1u << p)) {
                for (const Plane* q : subset)
                    distinct = distinct && q->axis != planes[p].axis;
                subset.push_back(&planes[p]);
            }
        if (!distinct) continue;
        for (const LatticeBox& q : fluid) {
            if (q.weight <= 0 || q.cloud) continue;
            LatticeBox g = q;
            for (const Plane* p : subset)
                g = mirrored(g, *p, reach);
            if (g.points() > 0) ghosts.push_back(g), e.ghosts += static_cast<std::size_t>(g.points());
        }
    }
    all.insert(all.end(), ghosts.begin(), ghosts.end());

    // ---- neighbours
    double listPairs = 0;
    for (std::size_t k = 0; k < s.blocks.size(); ++k) {
        if (boxes[k].empty()) continue;
        const double rows = countPairs(boxes[k], all, dim, period);
        e.blocks[k].neighbours = e.blocks[k].particles ? rows / static_cast<double>(e.blocks[k].particles) : 0;
        listPairs += rows;
        if (!s.blocks[k].boundary) e.pairs += rows;
    }
    listPairs += countPairs(ghosts, all, dim, period);
    e.neighbours =
        e.particles ? (listPairs - countPairs(ghosts, all, dim, period)) / static_cast<double>(e.particles) : 0;

    // ---- the live fields (engine/live_fields.hpp), with buildSetup's initial fields
    std::vector<LiveField> initial = {{std::string(field::position), FieldKind::Vector},
                                      {std::string(field::mass), FieldKind::Scalar},
                                      {std::string(field::density), FieldKind::Scalar},
                                      {std::string(field::velocity), FieldKind::Vector}};
    if (s.anyEnergy || s.idealGamma) initial.push_back({std::string(field::internal_energy), FieldKind::Scalar});
    initial.push_back({std::string(field::smoothing_length), FieldKind::Scalar});
    const std::vector<LiveField> live = liveFieldsOf(initial, s.passes);
    for (const auto& f : live)
        e.fields.push_back(f.name);
    e.components = componentsOf(live, dim);
    const bool sorted = s.search == SearchType::SortedCells || s.search == SearchType::SortedCellsMorton;
    e.listFree = PipelinePlan::make(s.passes, s.kernel, s.hsym, sorted, true).listFree;

    // ---- memory
    const double n = static_cast<double>(e.particles + e.ghosts);
    const double moving = static_cast<double>(e.moving);
    MemoryEstimate& m = e.memory;
    m.store = static_cast<std::size_t>(n * (e.components * kReal + sizeof(std::int64_t)));
    // The rows of a thread's chunk and their candidates: a cell search scans 3^dim cells of side R for a ball of R.
    const double candidates =
        e.neighbours * std::pow(3.0, dim) * std::pow(rmax, dim) / std::max(1e-300, sphereVolume(dim, rmax));
    const double T = e.threads;
    // A list of `pairs` and the per-thread buffers it was assembled in (search/list_assembler.hpp): the buffers hold
    // every row too, and are touched (resident) as far as they are written, a row's candidates beyond the last one.
    auto assembled = [&](double pairs) { return 2 * pairs * kIndex + T * candidates * kIndex + n * kOffset; };
    double cells = 1;
    {
        std::array<double, 3> lo{kInf, kInf, kInf}, hi{-kInf, -kInf, -kInf};
        for (const LatticeBox& q : all)
            for (std::size_t d = 0; d < D; ++d) {
                lo[d] = std::min(lo[d], q.origin[d]);
                hi[d] =
                    std::max(hi[d], q.origin[d] + (q.cloud ? q.extent[d] : static_cast<double>(q.n[d]) * q.step[d]));
            }
        for (std::size_t d = 0; d < D && rmax > 0 && !all.empty(); ++d)
            cells *= std::max(1.0, std::ceil((hi[d] - lo[d]) / rmax));
        cells = std::min(cells, 4 * n + 1);
    }
    m.neighbours = static_cast<std::size_t>((n + 1) * kOffset + (e.listFree ? 0 : assembled(listPairs)));
    switch (s.search) {
    case SearchType::SortedCells:
    case SearchType::SortedCellsMorton:
        m.search = static_cast<std::size_t>(sortedCellBytes(n, cells, dim));
        break;
    case SearchType::MultilevelCells: // the sorted-cell arrays plus each particle's level and sorted cell
        m.search = static_cast<std::size_t>(sortedCellBytes(n, cells, dim) + n * (kIndex + 1));
        break;
    case SearchType::KdTree: // the index and about 2 n / 9 nodes (leaves of 12 split at half)
        m.search = static_cast<std::size_t>(n * kIndex + 2 * n / 9 * (2 * dim * kReal + kReal + 16));
        break;
    case SearchType::VerletList: { // the candidates within R + skin, kept between builds, found by a cell search
        const double skin = s.verletSkin > 0 ? s.verletSkin : 0.1 * rmax;
        const double grow = std::pow((rmax + skin) / std::max(rmax, 1e-300), dim);
        m.search = static_cast<std::size_t>(sortedCellBytes(n, cells, dim) + assembled(listPairs * grow) +
                                            n * (dim + 2) * kReal);
        break;
    }
    case SearchType::LinkedList:
        m.search = static_cast<std::size_t>(n * kIndex + cells * kIndex);
        break;
    case SearchType::AllPairs:
        break;
    }
    m.search += static_cast<std::size_t>(n * kReal + 24.0 * static_cast<double>(e.wallPoints)); // radii, wall points
    // The integrator's copies of the integrated arrays (engine/simulation.cpp, integrand; integrators/integrator.cpp).
    const IntegratedFields integrated = integratedFields(s.passes);
    int arrays = integrated.positions ? dim : 0;
    for (const IntegratedField& f : integrated.others)
        arrays += componentCount(f.kind, dim);
    const int copies = s.integrator == IntegratorType::LeapFrog || s.integrator == IntegratorType::VelocityVerlet ? 1
                       : s.integrator == IntegratorType::PredictorCorrector                                       ? 3
                                                                                                                  : 5;
    m.integrator = static_cast<std::size_t>(copies * arrays * moving * kReal);
    // The passes' own arrays (scratchArrays) and the walks' (WalkMemory: the fast walk's pressure factors each
    // evaluation, its AVX-512 records kept).
    double scratch = 0, kept = 0;
    const PipelinePlan plan = PipelinePlan::make(s.passes, s.kernel, s.hsym, sorted, true);
    for (const PlanStep& step : plan.steps) {
        if (!step.fused()) {
            scratch = std::max(scratch, scratchArrays(s.passes[step.first], dim));
            continue;
        }
        visitWalk(step.walk, [&]<class W>(std::type_identity<W>) {
            const WalkParts<W> parts(s.passes, step.first, step.second, step.trailing);
            const WalkMemory w = W::memory(parts.first, parts.second, s.kernel, s.hsym);
            scratch = std::max(scratch, w.perEvaluation);
            kept = std::max(kept, w.kept);
        });
    }
    m.passes = static_cast<std::size_t>(n * (scratch + kept) * kReal);
    m.runtime = static_cast<std::size_t>(kRuntime);
    // Short-lived: a snapshot's interleaved array (a vector or tensor field, or the 3-D XDMF geometry), the rates a
    // leap-frog-like scheme saves to synchronise, a spatial re-sort of a store without walls.
    int widest = dim < 3 ? 3 : dim;
    for (const auto& f : live)
        widest = std::max(widest, componentCount(f.kind, dim));
    double transient = n * widest * kReal;
    if (s.integrator != IntegratorType::VelocityVerlet && s.integrator != IntegratorType::AdaptiveRK)
        transient = std::max(transient, arrays * moving * kReal);
    if (sorted && s.reorderEvery > 0 && e.fixed == 0) transient = std::max(transient, n * (kReal + 8 + 1 + kIndex));
    m.transient = static_cast<std::size_t>(transient);

    // ---- steps
    e.dtFixed = s.timestep.mode == TimeStepMode::Fixed;
    e.dt = e.dtFixed ? s.timestep.dt : initialDt(s, dim);
    e.steps = expectedSteps(scene, e.dt);

    // ---- output
    const OutputSettings& o = scene.output;
    std::vector<std::string> written = o.fields.empty() ? e.fields : o.fields;
    if (std::ranges::find(written, field::position) == written.end()) written.insert(written.begin(), "position");
    double perParticle = sizeof(std::int64_t) + (dim < 3 ? 3 * kReal : 0); // id, the XDMF geometry
    double datasets = 1 + (dim < 3 ? 1 : 0);
    for (const auto& name : written)
        for (const auto& f : live)
            if (f.name == name) perParticle += componentCount(f.kind, dim) * kReal, datasets += 1;
    const double np = static_cast<double>(e.particles);
    double snapshot = kHdf5File + datasets * kHdf5Dataset + np * perParticle;
    if (scene.verification.riemann) snapshot += 5 * (2000 * kReal + kHdf5Dataset);
    e.snapshotBytes = static_cast<std::size_t>(snapshot);
    if (e.steps >= 0) {
        // The time reached: the end, or where max_steps stops the run first (at about steps x dt).
        double reached = scene.endTime;
        if (scene.maxSteps > 0 && e.steps >= scene.maxSteps) {
            Scene unbounded = scene;
            unbounded.maxSteps = 0;
            if (!std::isfinite(scene.endTime) || expectedSteps(unbounded, e.dt) > scene.maxSteps)
                reached = static_cast<double>(scene.maxSteps) * e.dt;
        }
        std::int64_t count = 2; // the first and the last state
        if (o.every > 0) {
            count = 1 + e.steps / o.every + (e.steps % o.every ? 1 : 0);
        } else if (o.interval > 0 && std::isfinite(reached)) {
            const double outputs = std::floor(reached / o.interval + 1e-9); // output times passed
            const bool onOne = std::abs(reached - outputs * o.interval) <= 1e-9 * std::max(reached, o.interval);
            count = 1 + static_cast<std::int64_t>(outputs) + (onOne ? 0 : 1);
        }
        e.snapshots = std::min(count, e.steps + 1);
    }
    if (o.checkpointEvery > 0)
        e.checkpointBytes = static_cast<std::size_t>(kHdf5File + (e.fields.size() + 1) * kHdf5Dataset +
                                                     np * (e.components * kReal + sizeof(std::int64_t)));
    // The snapshots, the connectivity (one int64 per particle), the run file (a link each) and the XDMF (a grid each),
    // and the checkpoint with the temporary that replaces it.
    const double perSnapshot = snapshot + 100 + 300 + 150 * static_cast<double>(written.size());
    e.outputBytes = static_cast<std::size_t>(static_cast<double>(std::max<std::int64_t>(e.snapshots, 1)) * perSnapshot +
                                             kHdf5File + np * sizeof(std::int64_t) + 2.0 * e.checkpointBytes);
    return e;
}

} // namespace

} // namespace sph
