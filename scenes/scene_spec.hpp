#pragma once
/// @file
/// @brief The parsed scene before any particle exists (Spec: its tables, passes and particle blocks, with every
/// block's particle count), the stages that fill it, and the generation of a block's particles. Internal to scenes/ and
/// the passes' scene bindings (physics/scene_binding.hpp): the stages live in scene_tables.cpp, pass_parsing.cpp (the
/// passes through their bindings) and particle_blocks.cpp, the generation in particle_generation.cpp.
#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <toml++/toml.h>

#include "engine/simulation.hpp"
#include "scenes/scene.hpp"

namespace sph::scene_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();
inline constexpr const char* kDimWhat = "one per axis: the scene's dimension";

struct Perturbation {
    double amplitude = 0;
    std::vector<double> mode;
};

// velocity_field = { type = "taylor_green", ... }: the 2-D Taylor-Green vortex of the block's square.
struct VelocityField {
    double amplitude = 0;  // U
    double wavenumber = 1; // n: n x n vortex pairs across the block
    // Also set the vortex's pressure through the density: rho = density + p / c0^2 (c0 of the first
    // equation_of_state pass, tait or isothermal), 0 = none.
    double pressureC0 = 0;
};

// energy_deposit = { energy, radius, centre }: E spread over the block's particles with a cubic-spline weight of
// support `radius` about `centre`.
struct EnergyDeposit {
    double energy = 0;
    double radius = 0;
    std::vector<double> centre;
};

// A lattice block cut to the points at a distance r from `centre` with inner <= r < outer: a ring (2-D), a spherical
// shell (3-D), a disc or ball with inner = 0.
struct Annulus {
    std::vector<double> centre;
    double inner = 0, outer = 0;
};

enum class BoundaryKind { None, Dynamic, Dummy, Repulsive, Mirror };

// generator = "container": wall particles around the box [lo, hi] (its inner faces), `layers` deep, on the faces
// listed (walled[2 d] = lo side of axis d, walled[2 d + 1] = hi side).
struct Container {
    std::vector<double> lo, hi;
    std::vector<bool> walled;
    std::int64_t layers = 0;
    // face_velocity = { y_hi = [1, 0] }: the velocity of the wall particles beyond that face (a lid), per face
    // (empty: the block's velocity). A corner beyond several such faces takes their mean.
    std::vector<std::vector<double>> faceVelocity;
};

// The fluid's equation of state as the particle blocks use it: that of the first equation_of_state pass, set by its
// scene binding (physics/common/equation_of_state_scene.cpp), c0 = "auto" resolved with the passes.
struct FluidLaw {
    std::optional<double>
        c0; // the sound speed of a tait or isothermal law (NaN until "auto" is resolved); none: ideal gas
    // The density of the fluid at rest where the head g . (x - x_top) below its top is the argument (p = rho0 g h
    // inverted): a tait law only, else empty.
    std::function<double(double)> densityAtHead;
};

struct Block {
    std::string path;                 // "particles[k]"
    const toml::node* node = nullptr; // its table (in the Scene's table), for file:line in later messages
    bool random = false;
    bool boundary = false; // fixed boundary particles in the store (SimulationSetup::boundaryCount)
    BoundaryKind wall = BoundaryKind::None;
    WallSlip mirrorSlip =
        WallSlip::NoSlip; // boundary = "mirror": the ghosts' velocity (physics/walls/mirror_walls.hpp)
    std::optional<Container> container;
    std::vector<std::pair<std::vector<double>, std::vector<double>>> boxes; // lattice: a union of boxes (lo, hi)
    std::optional<Annulus> annulus;                                         // lattice: only the points inside it
    bool hydrostatic = false;  // lattice: the density of a fluid at rest under the momentum pass's gravity
    bool stressPoints = false; // the stress points of physics/solids/stress_points.hpp (field stress_point = 1)
    bool relax = false;        // packed by the [relaxation] before the fields are set (engine/particle_relaxation.hpp)
    std::vector<double> lo, hi;
    double spacing = 0;
    double offset = 0.5;
    double jitter = 0;
    std::int64_t count = 0; // random
    std::uint64_t seed = 1;
    double density = 0;
    std::optional<double> mass;
    std::vector<double> velocity;
    std::optional<Perturbation> perturbation;
    std::optional<VelocityField> velocityField;
    std::optional<EnergyDeposit> energyDeposit;
    std::optional<double> internalEnergy; // already converted from pressure when pressure was given
    std::optional<double> h, hFactor;
    std::vector<std::int64_t> cells; // lattice: count per axis (of the bounding box, from lo)
    std::int64_t total = 0;
};

struct Spec {
    Scene header;
    KernelType kernel = KernelType::CubicSpline;
    HSymmetrisation hsym = HSymmetrisation::ArithmeticMean;
    SearchType search = SearchType::SortedCells;
    double verletSkin = 0;
    int reorderEvery = 10;
    bool hasDomain = false;
    std::vector<double> lo, hi;
    std::vector<bool> periodic;
    IntegratorType integrator = IntegratorType::LeapFrog;
    AdaptiveSettings adaptive;
    TimeStepPolicy timestep;
    HealthChecks health;
    RelaxationSettings relaxation;
    std::vector<Pass> passes;
    std::optional<double> idealGamma;       // gamma of the first ideal-gas equation_of_state pass
    std::optional<FluidLaw> fluid;          // none: no equation_of_state pass
    std::array<double, 3> gravity{0, 0, 0}; // body_force of the first momentum pass
    bool failOnWallCrossing = false;
    bool gravitySet = false;
    bool anyEnergy = false; // a block sets internal_energy or pressure
    std::vector<Block> blocks;
};

// ---- the stages of parseSpec, in its order -----------------------------------------------------------------------

void parseSceneTable(const toml::table& root, std::string_view defaultName, Spec& s); // scene_tables.cpp
void parseKernel(const toml::table& root, Spec& s);
void parseSearch(const toml::table& root, Spec& s);
void parseDomain(const toml::table& root, Spec& s);
void parseIntegrator(const toml::table& root, Spec& s);
void parseTimeStep(const toml::table& root, Spec& s);
void parseHealth(const toml::table& root, Spec& s);
void parseRelaxation(const toml::table& root, Spec& s);
void parseOutput(const toml::table& root, Spec& s);
void parseDistributed(const toml::table& root, Spec& s);
void parsePasses(const toml::table& root, Spec& s); // pass_parsing.cpp
void parseBlocks(const toml::table& root, Spec& s); // particle_blocks.cpp
void completePasses(Spec& s);                       // pass_parsing.cpp
void parseVerification(const toml::table& root, Spec& s);
/// Every stage in order: the whole scene checked, no particle created.
Spec parseSpec(const toml::table& root, std::string_view defaultName);

// ---- a block's lattice and its particles -------------------------------------------------------------------------

// Whether the lattice point x belongs to the block: outside the container's inside (a wall), or inside one of the
// boxes (half-open [lo, hi), so boxes sharing a face share no point), and inside the annulus when there is one.
inline bool keepPoint(const Block& b, const double* x, int dim) {
    if (b.annulus) {
        double r2 = 0;
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            r2 += (x[d] - b.annulus->centre[d]) * (x[d] - b.annulus->centre[d]);
        if (r2 < b.annulus->inner * b.annulus->inner || r2 >= b.annulus->outer * b.annulus->outer) return false;
    }
    if (b.container) {
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            if (x[d] < b.container->lo[d] || x[d] > b.container->hi[d]) return true;
        return false;
    }
    if (b.boxes.empty()) return true;
    for (const auto& [lo, hi] : b.boxes) {
        bool inside = true;
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim) && inside; ++d)
            inside = x[d] >= lo[d] && x[d] < hi[d];
        if (inside) return true;
    }
    return false;
}

// Calls f(x) for every lattice point of the block that keepPoint keeps, axis 0 fastest (jitter not applied).
template <class F>
void forLattice(const Block& b, int dim, F&& f) {
    std::array<std::int64_t, 3> k{0, 0, 0};
    std::int64_t cells = 1;
    for (std::int64_t c : b.cells)
        cells *= c;
    double x[3] = {0, 0, 0};
    for (std::int64_t q = 0; q < cells; ++q) {
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d)
            x[d] = b.lo[d] + (static_cast<double>(k[d]) + b.offset) * b.spacing;
        if (keepPoint(b, x, dim)) f(x);
        for (std::size_t d = 0; d < static_cast<std::size_t>(dim); ++d) {
            if (++k[d] < b.cells[d]) break;
            k[d] = 0;
        }
    }
}

/// The particles of block `b` (number `blockIndex`, which seeds its random numbers) into p[first, first + b.total):
/// positions (with `place` = false they are already there, after a relaxation, and only the fields are set), mass,
/// density (hydrostatic under `gravity` with the fluid's law when the block asks), velocity, h and, with `energy`,
/// the internal energy.
template <int Dim>
void generate(const Block& b, std::size_t blockIndex, Particles<Dim>& p, std::size_t first, bool energy,
              const std::array<double, 3>& gravity, const std::optional<FluidLaw>& fluid, bool place = true);

} // namespace sph::scene_detail
