#pragma once
// The 3-D dam break of the performance benchmarks, built in code (independent of any scene file): a water column
// a x 2a x a (x, y up, z) at rest in the corner of a tank 4a x 3a x a, weakly compressible (continuity density, Tait
// EOS with gamma = 7, rho0 = 1000, c0 = 10 sqrt(2 g 2a)), momentum with Monaghan artificial viscosity and gravity,
// Wendland C2 (or any kernel) with h = 1.3 dx, the sorted-cell search, and 3 layers of fixed wall particles beyond
// the bottom and the four side walls (SimulationSetup::boundaryCount; the top is open). The step follows the CFL
// rule (adaptive mode, C_cfl = 0.3). The initial density is hydrostatic, so the column starts in equilibrium with
// the walls and collapses only sideways.
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <string>

#include "engine/simulation.hpp"

namespace sph::bench {

struct DamBreakGeometry {
    double a = 1.0; ///< column width
    double dx = 0;  ///< particle spacing
    std::size_t fluid = 0, wall = 0;
};

/// @brief About `fluidCount` fluid particles (a/dx = round(cbrt(fluidCount / 2))) plus the walls.
inline SimulationSetup<3> damBreak3d(std::size_t fluidCount, KernelType kernel = KernelType::WendlandC2,
                                     DamBreakGeometry* geometry = nullptr) {
    const double a = 1.0, g = 9.81, rho0 = 1000.0, gamma = 7.0;
    const int na = std::max(4, static_cast<int>(std::lround(std::cbrt(double(fluidCount) / 2.0))));
    const double dx = a / na;
    const double c0 = 10.0 * std::sqrt(2.0 * g * 2.0 * a), B = c0 * c0 * rho0 / gamma;
    const int layers = 3;
    const int nx = 4 * na, ny = 3 * na, nz = na; // tank interior in cells
    const double H = 2.0 * a;                    // water depth

    // Fluid first, then walls (boundary particles sit at the end of the store); x fastest, as the cells.
    std::vector<std::array<double, 3>> fluid, wall;
    for (int k = 0; k < nz; ++k)
        for (int j = 0; j < 2 * na; ++j)
            for (int i = 0; i < na; ++i)
                fluid.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
    for (int k = -layers; k < nz + layers; ++k)
        for (int j = -layers; j < ny; ++j)
            for (int i = -layers; i < nx + layers; ++i) {
                const bool inside = i >= 0 && i < nx && j >= 0 && k >= 0 && k < nz;
                if (!inside) wall.push_back({(i + 0.5) * dx, (j + 0.5) * dx, (k + 0.5) * dx});
            }
    SimulationSetup<3> s;
    s.scene = "dam_break_3d (bench)";
    const std::size_t n = fluid.size() + wall.size();
    s.particles = Particles<3>(n);
    auto& p = s.particles;
    for (const char* f : {"mass", "smoothing_length", "density"})
        p.addField(f, FieldKind::Scalar);
    p.addField(field::velocity, FieldKind::Vector);
    for (std::size_t q = 0; q < n; ++q) {
        const auto& x = q < fluid.size() ? fluid[q] : wall[q - fluid.size()];
        for (int d = 0; d < 3; ++d)
            p.data(field::position, d)[q] = x[static_cast<std::size_t>(d)];
        p.data(field::mass)[q] = rho0 * dx * dx * dx;
        p.data(field::smoothing_length)[q] = 1.3 * dx;
        p.data(field::density)[q] = rho0 * std::pow(1.0 + rho0 * g * std::max(H - x[1], 0.0) / B, 1.0 / gamma);
    }
    s.box = Box<3>::make({-layers * dx, -layers * dx, -layers * dx},
                         {nx * dx + layers * dx, ny * dx, nz * dx + layers * dx});
    s.boundaryCount = wall.size();
    s.kernel = kernel;
    s.search = SearchType::SortedCells;
    EquationOfState eos;
    eos.type = EosType::Tait;
    eos.gamma = gamma;
    eos.rho0 = rho0;
    eos.c0 = c0;
    Momentum momentum;
    momentum.artificialViscosity = ArtificialViscosity{0.1, 0.0, 0.1};
    momentum.bodyForce = {0.0, -g, 0.0};
    s.passes.push_back(ContinuityDensity{});
    s.passes.push_back(eos);
    s.passes.push_back(momentum);
    s.integrator = IntegratorType::LeapFrog;
    s.timestep.mode = TimeStepMode::Adaptive;
    s.timestep.cfl = 0.3;
    s.timestep.dt = 0.3 * 1.3 * dx / c0;
    if (geometry) *geometry = {a, dx, fluid.size(), wall.size()};
    return s;
}

/// @brief The dam break after two steps of its simulation, with a stored full neighbour list of it: the state on which
/// the pass benchmarks time their parts (pass_bench.cpp, step_bench.cpp).
struct DamBed {
    Particles<3> p{0};
    Box<3> box = Box<3>::unbounded();
    NeighbourList list;
    AlignedVector<double> radius;
    std::size_t fluid = 0;
    ContinuityDensity continuity;
    Momentum momentum;
    KernelType kernel = KernelType::WendlandC2;
};

/// @brief damBreak3d(n) stepped twice and its list built (sorted cells, Wendland C2's support 2h), once per size for
/// the whole process.
inline DamBed& steppedDamBed(std::size_t n) {
    static std::map<std::size_t, std::unique_ptr<DamBed>> beds;
    auto& b = beds[n];
    if (b) return *b;
    b = std::make_unique<DamBed>();
    auto setup = damBreak3d(n);
    b->box = setup.box;
    b->fluid = setup.particles.size() - setup.boundaryCount;
    b->continuity = std::get<ContinuityDensity>(setup.passes[0]);
    b->momentum = std::get<Momentum>(setup.passes[2]);
    b->kernel = setup.kernel;
    Simulation<3> sim(std::move(setup));
    for (int k = 0; k < 2; ++k)
        sim.step();
    b->p = sim.particles();
    b->radius.assign(b->p.size(), 0.0);
    for (std::size_t i = 0; i < b->p.size(); ++i)
        b->radius[i] = 2.0 * b->p.data(field::smoothing_length)[i]; // Wendland C2: support 2h
    NeighbourSearch<3> search(SearchType::SortedCells);
    search.build(PointSet<3, double>::of(b->p, b->radius), b->box);
    search.neighbours(b->list, ListKind::Full);
    return *b;
}

/// @brief The peak resident set of this process so far (VmHWM of /proc/self/status), in bytes; 0 if unreadable.
inline double peakRssBytes() {
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("VmHWM:", 0) == 0) {
            std::istringstream v(line.substr(6));
            double kb = 0;
            v >> kb;
            return kb * 1024.0;
        }
    return 0;
}

/// @brief Resets the peak resident set to the current one (Linux: writing 5 to /proc/self/clear_refs), so that
/// peakRssBytes() afterwards measures one benchmark, not the largest run of the process so far.
inline void resetPeakRss() {
    std::ofstream out("/proc/self/clear_refs");
    out << "5";
}

} // namespace sph::bench
