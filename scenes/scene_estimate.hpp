#pragma once
/// @file
/// @brief What a run of a scene will cost, from the parsed scene alone (no particle is created, so it answers in
/// milliseconds at any size): the particles by block, the live fields, the neighbours, the memory at its peak (the
/// store, the neighbour list and the search, the integrator's copies, the output buffers), the size of a snapshot and
/// of the whole run's output, and the expected number of steps.
///
/// What is approximated (each figure is compared with real runs in tests/scenes/scene_estimate_test.cpp and
/// bench/estimate_accuracy.sh, docs/running.md):
/// - neighbours: the pairs of the initial arrangement (lattice points exactly, random clouds and blocks of
///   different spacings as uniform densities); jitter, relaxation and the motion of the run change them (the list
///   keeps room to grow by an eighth in place; beyond that it moves, the old and the new list side by side);
/// - mirror walls: the ghosts as the mirror images of each box's particles within reach of the planes;
/// - memory: the arrays the engine allocates by size (MemoryEstimate), and a constant measured for what a run adds
///   whatever its size (the HDF5 library's first use, the OpenMP threads); not what the process held before the build;
/// - steps: exact for a fixed step; for an adaptive one, the end time over the step of the initial state
///   (CFL with the sound speed of the equation of state, the body force, the viscosity), so a run whose step falls
///   (a blast, a splash) takes more.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "scenes/scene.hpp"

namespace sph {

/// @brief One [[particles]] block.
struct BlockEstimate {
    std::string path; ///< "particles[k]"
    std::string role; ///< "fluid", "fixed boundary", "repulsive wall points", "mirror wall (no particles)"
    std::size_t particles = 0;
    double spacing = 0;    ///< lattice spacing (random: the mean spacing)
    double h = 0;          ///< smoothing length
    double neighbours = 0; ///< mean neighbours of its particles (0 when not in the store)
};

/// @brief Bytes by what holds them; peak() is what the process adds to its resident memory at most.
struct MemoryEstimate {
    std::size_t store = 0;      ///< the particle store: every live field and the ids (mirror ghosts included)
    std::size_t neighbours = 0; ///< the neighbour list (offsets and indices) and the per-thread row buffers
    std::size_t search = 0;     ///< the search's own arrays (sorted copies, cells, order; the Verlet candidates)
    std::size_t integrator = 0; ///< the integrator's copies of the integrated arrays
    std::size_t passes = 0;     ///< the passes' own arrays: the fast walk's packed records, per-evaluation scratch
    std::size_t transient = 0;  ///< the largest short-lived buffer: a snapshot's or a re-sort's
    std::size_t runtime = 0;    ///< what a run adds whatever its size (the HDF5 library, the threads), measured
    std::size_t peak() const { return store + neighbours + search + integrator + passes + transient + runtime; }
};

struct SceneEstimate {
    int dimension = 1;
    int threads = 1;
    std::vector<BlockEstimate> blocks;
    std::size_t particles = 0; ///< in the store (moving + fixed)
    std::size_t moving = 0;
    std::size_t fixed = 0;
    std::size_t wallPoints = 0;      ///< repulsive wall points (geometry of the repulsive_wall passes, not particles)
    std::size_t ghosts = 0;          ///< mirror-wall ghosts appended for each evaluation
    std::vector<std::string> fields; ///< the live fields, in the store's order (id not included)
    int components = 0;              ///< values per particle over the live fields
    double neighbours = 0;           ///< mean neighbours per particle of the store
    double pairs = 0;                ///< neighbour pairs of the moving particles' rows (Simulation::pairCount)
    bool listFree = false;           ///< the plan stores no neighbour list (engine/pipeline_plan.hpp)
    MemoryEstimate memory;
    std::size_t snapshotBytes = 0;   ///< one snapshot's file (the fields written, ids, XDMF geometry, HDF5 overhead)
    std::int64_t snapshots = 0;      ///< written by a whole run (the first and the last state included)
    std::size_t checkpointBytes = 0; ///< one checkpoint (0 when the scene writes none)
    std::size_t outputBytes = 0;     ///< the whole run's output on disk: snapshots, connectivity, run file, checkpoint
    double dt = 0;                   ///< the (first) time step
    bool dtFixed = true;             ///< false: dt is the initial state's adaptive estimate
    std::int64_t steps = -1;         ///< expected steps (-1: not computable, e.g. neither end_time nor max_steps)
    double finestSpacing = 0;        ///< the smallest spacing of the blocks in the store
};

/// @brief The estimate of a run of `scene` on `threads` threads (the per-thread row buffers), without building it.
/// @throws InvalidArgument for a scene that does not parse (as loadScene)
SceneEstimate estimateScene(const Scene& scene, int threads);

/// @brief Steps a run with a fixed dt takes, output times included (a step is cut short to land on each); max_steps
/// caps it; -1 when neither end_time nor max_steps bounds the run.
std::int64_t expectedSteps(const Scene& scene, double dt);

/// @brief The largest spacing (of the finest block; every block's spacing and smoothing length scaled alike, the
/// lattices keeping their extents) whose estimated peak memory (`output` false) or output (`output` true) fits
/// `budget` bytes, found by re-estimating (milliseconds). 0 when none does (what a run needs whatever its size).
/// A container asks for a whole number of cells across its inside: the spacing to give is the next such one below.
double largestSpacingThatFits(const Scene& scene, int threads, double budget, bool output);

} // namespace sph
