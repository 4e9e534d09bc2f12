#pragma once
/// @file
/// @brief Scene files: a TOML description of a run (particles, passes, kernel, search, integrator, time step,
/// output, verification), parsed and validated into a SimulationSetup<Dim>. The complete format is documented in
/// scenes/README.md. Every key is checked: unknown keys, wrong types, out-of-range values and missing required keys
/// throw sph::InvalidArgument naming the key path (e.g. `passes[2].artificial_viscosity.alpha`), the value and what
/// is allowed. The library never prints and never exits.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "engine/simulation.hpp"
#include "verification/exact_riemann.hpp"

namespace sph {

/// @brief The [output] table: when to write snapshots, which fields, and where.
struct OutputSettings {
    std::int64_t every = 0;           ///< steps between snapshots (0 = use interval)
    double interval = 0;              ///< simulated time between snapshots (0 with every = 0: first and last only)
    std::vector<std::string> fields;  ///< fields to write; empty = every live field
    std::string file = "run.h5";      ///< HDF5 file, relative to the output directory
    std::int64_t checkpointEvery = 0; ///< steps between checkpoints (`checkpoint.h5`, sph run --restart; 0 = none)
    bool atomic = true; ///< fsync every output file before renaming it into place (false: not, see SnapshotWriter)
};

/// @brief The [distributed] table: how a run on several MPI ranks (`mpirun -np P sph run`, SPH_MPI=ON) cuts and
/// refreshes its domains. It changes no result (a distributed run gives the same bits for any setting), only when
/// the ranks move particles; one process ignores it.
struct DistributedRunSettings {
    double rebalanceImbalance = 1.2; ///< cut again when the largest domain's work exceeds the mean by this factor (> 1)
    double haloMargin = 0.5;         ///< the halo's reach beyond the search radius, as a share of it (>= 0)
};

/// @brief An exact Riemann solution to write beside each snapshot ([verification].riemann): left state for
/// x < x0, right state for x > x0, ideal gas of index gamma.
struct RiemannVerification {
    GasState left{1, 0, 1};
    GasState right{0.125, 0, 0.1};
    double x0 = 0;
    double gamma = 1.4;
};

/// @brief The [verification] table.
struct VerificationSettings {
    std::optional<RiemannVerification> riemann;
};

/// @brief A parsed, validated scene. `table` is the merged TOML (file plus --set overrides): buildSetup() reads it,
/// and writing it out (sceneToml()) reproduces the run.
struct Scene {
    std::string name;          ///< [scene].name, default: the file stem
    std::string description;   ///< [scene].description, default empty
    int dimension = 1;         ///< 1, 2 or 3
    double endTime = 0;        ///< [scene].end_time; +inf when only max_steps is given
    std::int64_t maxSteps = 0; ///< 0 = unlimited
    OutputSettings output;
    DistributedRunSettings distributed;
    VerificationSettings verification;
    toml::table table;
};

/// @brief Reads, merges the overrides into and validates a scene file.
/// @param path the .toml file
/// @param overrides `--set` strings "a.b.c=value": a dotted path into the table (array elements by index,
/// `passes.2.artificial_viscosity.alpha=0.5`), the value parsed as a TOML value (number, bool, "string", [array],
/// {inline table}) or else taken as a bare-word string. A missing key may be set when it is an allowed key of its
/// table (missing tables along the path are created when they are allowed keys too).
/// @throws InvalidArgument for an unreadable file, a TOML syntax error (with line and column), a bad override, or
/// any invalid key or value.
Scene loadScene(const std::filesystem::path& path, std::span<const std::string> overrides = {});

/// @brief As loadScene, from TOML text; `defaultName` stands in for the file stem.
Scene parseScene(std::string_view tomlText, std::string_view defaultName, std::span<const std::string> overrides = {});

/// @brief Reports a phase of the construction: its name, and the share of it done (0 as it begins).
using PhaseCallback = std::function<void(std::string_view phase, double fraction)>;

/// @brief Builds the simulation setup: generates the particles of every [[particles]] block and the passes.
/// `onPhase`, when given, is called with fraction 0 as each phase begins ("particles", then "relaxation" when a block
/// is relaxed), then with the share of it done as it goes (after each particle block, after each relaxation iteration),
/// so that a caller can time and report them (the library prints nothing).
/// @throws InvalidArgument if Dim is not scene.dimension, or for a value that is only checkable here (a particle
/// outside the [domain]).
template <int Dim>
SimulationSetup<Dim> buildSetup(const Scene& scene, const PhaseCallback& onPhase = {});

/// @brief The setup of buildSetup without its particles (no particle is created: it costs what parsing costs): the
/// passes, kernel, search, box, integrator, time step, health checks and walls, for describing a scene of any size.
/// @throws InvalidArgument if Dim is not scene.dimension
template <int Dim>
SimulationSetup<Dim> describeSetup(const Scene& scene);

/// @brief "file:LINE: " of the scene's passes[k] block ("" when it did not come from a file), to place the
/// simulation's pipeline errors ("pass k ('momentum') reads 'pressure', ...") in the file.
std::string passLocation(const Scene& scene, std::size_t k);

/// @brief The merged scene as TOML text (re-parsable; comments are not kept).
std::string sceneToml(const Scene& scene);

/// @brief Applies one "a.b.c=value" override to a table (the checks of loadScene's overrides).
/// @throws InvalidArgument naming the path when it is malformed or leads nowhere allowed.
void applyOverride(toml::table& table, std::string_view assignment);

} // namespace sph
