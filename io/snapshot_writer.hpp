#pragma once
/// @file
/// @brief HDF5 snapshot output of a particle store, with an XDMF sidecar so ParaView opens the time series, and
/// the matching reader (tests, restart, post-processing).
///
/// File layout (one HDF5 file per run, e.g. `out/run.h5`, plus `out/run.xmf` beside it)
/// ----------------------------------------------------------------------------------
///
///     /                               root attributes:
///                                       scene        string (variable-length UTF-8)
///                                       kernel       string
///                                       dimension    int32   (1, 2 or 3)
///                                       sph_version  string  (SPH_VERSION at library build time, else "unknown")
///                                       <extra>      string or float64, one per RunInfo::extra / extraNumbers
///     /snapshots/                     one group per snapshot, named by a 6-digit zero-padded counter
///     /snapshots/000000/              attributes: time (float64), step (int64)
///         position                    N x Dim           (always written)
///         <scalar field>              N                 e.g. density, mass, pressure
///         <vector field>              N x Dim           e.g. velocity
///         <tensor field>              N x Dim x Dim     e.g. strain_rate, [i][a][b] = component a*Dim+b
///         id                          N, int64          (always written)
///         xdmf_xyz                    N x 3, only when Dim < 3: position zero-padded to 3-D for the XDMF geometry
///         <profile group>/            optional sub-groups written by writeProfile(), e.g. `exact`:
///             <column>                M, float64: one 1-D dataset per column, all of one length M
///                                     (not particle data: neither readSnapshot nor the XDMF refers to them)
///     /snapshots/000001/ ...
///     /xdmf/polyvertex_<N>            N, int64 = 0..N-1: the XDMF vertex connectivity, one per distinct N (shared)
///
/// - Arrays are row-major and particle-major: value d of particle i of a vector field is at [i][d], exactly what
///   h5py/numpy shows as `f["/snapshots/000000/velocity"][i, d]`.
/// - Field datasets are float32 when Real = float and float64 when Real = double (little-endian IEEE).
/// - A snapshot holds only the fields the caller asked for (default: every live field); `position` and `id` are
///   always there. Dataset names are the field names; `id` and names starting with `xdmf_` are reserved.
/// - Snapshot groups track link creation order, so the reader restores the fields in the order they were written.
/// - Creating a writer over an existing file truncates it (the old snapshots are gone), and replaces the `.xmf`.
/// - Atomic (the default): every change is written to a temporary copy `<file>.tmp.<pid>` that is flushed to disk and
///   renamed over the file, so a crash or kill at any moment leaves the last complete version; the file is closed
///   between changes, so other processes can read it while the run goes on.
/// - In place (atomic = false): the file stays open and is flushed (H5Fflush) after every snapshot, so a crash loses
///   at most the snapshot in progress (plain HDF5, not SWMR: a crash in the middle of a write can in rare cases damage
///   metadata written earlier). While the writer holds the file, HDF5's file locking (1.10.7+) keeps other processes
///   from opening it; set HDF5_USE_FILE_LOCKING=FALSE in the reader's environment to look at a running simulation.
///
/// XDMF sidecar (`run.xmf`: the HDF5 file name with the extension replaced by `.xmf`)
/// - XDMF 3 syntax, read by ParaView's "XDMF Reader" (Xdmf2) and "Xdmf3 Reader": a Temporal collection holding one
///   Uniform grid per snapshot with `<Time Value=.../>`, a Polyvertex topology of N one-node cells (explicit
///   connectivity `/xdmf/polyvertex_<N>`: the Xdmf3 reader makes no cells without it), an XYZ geometry pointing
///   at `position` (Dim = 3) or `xdmf_xyz` (Dim < 3), and one node-centred Attribute per written field except
///   `position` (the geometry already holds it), plus `id`.
/// - Attribute types: Scalar for scalars, Vector (N 3) / Tensor (N 3 3) for vector / tensor fields when Dim = 3,
///   Matrix for vector (N Dim) and tensor fields when Dim < 3; a Dim < 3 tensor is declared flat, Dimensions
///   "N Dim*Dim" over its N x Dim x Dim dataset, so both readers see Dim*Dim components (2-D: 4, row-major).
/// - Every DataItem is `Format="HDF"` and names the data as `run.h5:/snapshots/NNNNNN/<field>`, the HDF5 file
///   name relative to the .xmf, so the pair can be moved or copied together.
/// - The .xmf is rewritten (temp file + rename) after every snapshot and once at creation (no grid yet), so it is
///   valid at any moment.
///
/// Errors: every HDF5 or file-system failure throws sph::Error naming the file and what failed (with HDF5's own
/// innermost error description); HDF5's automatic error printing is switched off, the library never prints.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "core/particles.hpp"

namespace sph {

/// @brief Run metadata stored as root attributes of the snapshot file.
struct RunInfo {
    std::string scene;                                        ///< scene name, e.g. "dam_break"
    std::string kernel;                                       ///< kernel name, e.g. "wendland_c2"
    std::vector<std::pair<std::string, std::string>> extra;   ///< extra string attributes (name, value)
    std::vector<std::pair<std::string, double>> extraNumbers; ///< extra float64 attributes (name, value)
};

/// @brief Writes snapshots of a Particles<Dim, Real> store into one HDF5 file per run, plus its XDMF sidecar.
///
/// Not thread-safe: one writer per file, called from one thread. Movable, not copyable (a moved-from writer may
/// only be destroyed or assigned to); the file is closed by the destructor.
template <int Dim, class Real>
class SnapshotWriter {
public:
    /// @brief Creates the parent directories and the file (truncating an existing one), writes the root
    /// attributes and an empty .xmf.
    /// @param h5file path of the HDF5 file; the .xmf goes beside it (see xdmfPath()).
    /// @param info scene, kernel and extra attributes.
    /// @throws InvalidArgument if an extra attribute name is empty, duplicated or one of the reserved names
    /// (scene, kernel, dimension, sph_version), or h5file ends in ".xmf".
    /// @throws Error if a directory or the file cannot be created.
    /// @param atomic every change (creation, each snapshot, profile, attribute) is made on a temporary copy of the file
    /// that is flushed to disk and renamed over it (io/atomic_file.hpp), so a run killed mid-write leaves the previous
    /// version whole, and the file is closed between changes (readers may open it). Each change copies the whole file:
    /// for very large runs pass false to append in place (flushed after each change).
    SnapshotWriter(std::filesystem::path h5file, RunInfo info, bool atomic = true);
    ~SnapshotWriter();
    SnapshotWriter(SnapshotWriter&&) noexcept;
    SnapshotWriter& operator=(SnapshotWriter&&) noexcept;
    SnapshotWriter(const SnapshotWriter&) = delete;
    SnapshotWriter& operator=(const SnapshotWriter&) = delete;

    /// @brief Appends snapshot number snapshotCount() and rewrites the .xmf, then flushes the file.
    /// @param p the particle store.
    /// @param time simulation time, stored as the group attribute `time` and the XDMF grid time.
    /// @param step step number, stored as the group attribute `step`.
    /// @param fields names of the fields to write; empty = every live field. `position` and `id` are always
    /// written; duplicates are written once.
    /// @throws InvalidArgument if a requested field is not live in p, or a field name cannot be a dataset name
    /// (contains '/', is ".", or is reserved); nothing is written then.
    /// @throws Error if HDF5 fails; the partial snapshot group is removed and the count is unchanged.
    void write(const Particles<Dim, Real>& p, double time, std::int64_t step, std::span<const std::string> fields = {});

    /// @brief Writes a profile (e.g. an exact solution sampled on a line) into the last written snapshot as the
    /// group `/snapshots/NNNNNN/<group>` holding one 1-D float64 dataset per column. The XDMF does not refer to it.
    /// @param group name of the sub-group (a valid dataset name: no '/', not ".", not a field of that snapshot,
    /// not `id`, no `xdmf_` prefix).
    /// @param columns (name, values) pairs; the names distinct and valid dataset names, the columns of equal length.
    /// @throws InvalidArgument if no snapshot was written yet, the group exists in it already, or a name or length
    /// is invalid; nothing is written then.
    /// @throws Error if HDF5 fails (the partial group is removed).
    void writeProfile(std::string_view group, const std::vector<std::pair<std::string, std::vector<double>>>& columns);

    /// @brief Adds (or overwrites) an int64 attribute of the last written snapshot group, e.g. `failed = 1` on the
    /// state a failed run ended in.
    /// @throws InvalidArgument if no snapshot was written yet or the name is empty, `time` or `step`.
    /// @throws Error if HDF5 fails.
    void writeSnapshotAttribute(std::string_view name, std::int64_t value);

    /// @brief Number of snapshots written so far.
    std::size_t snapshotCount() const;
    /// @brief The HDF5 file.
    const std::filesystem::path& path() const;
    /// @brief The XDMF sidecar: path() with its extension replaced by ".xmf".
    std::filesystem::path xdmfPath() const;

private:
    struct State;
    std::unique_ptr<State> state_;
};

/// @brief Reads snapshot `index` (0-based) of a file written by SnapshotWriter into a new store.
///
/// Every dataset of the snapshot group except `id` and `xdmf_*` becomes a field, its kind given by its rank
/// (N: scalar, N x Dim: vector, N x Dim x Dim: tensor), in the order written; ids are restored. Values stored with
/// another precision than Real are converted by HDF5.
/// @param time, step if not null, receive the snapshot's `time` and `step` attributes.
/// @throws InvalidArgument if the file's `dimension` is not Dim, or index >= snapshotCountInFile(h5file).
/// @throws Error if the file cannot be read or a dataset has an unexpected shape.
template <int Dim, class Real>
Particles<Dim, Real> readSnapshot(const std::filesystem::path& h5file, std::size_t index, double* time = nullptr,
                                  std::int64_t* step = nullptr);

/// @brief Reads the profile group `group` of snapshot `index` (see SnapshotWriter::writeProfile): its columns in the
/// order written.
/// @throws InvalidArgument if index >= snapshotCountInFile(h5file) or the snapshot has no such group.
/// @throws Error if the file cannot be read or a column is not 1-D.
std::vector<std::pair<std::string, std::vector<double>>> readProfile(const std::filesystem::path& h5file,
                                                                     std::size_t index, std::string_view group);

/// @brief Number of snapshot groups in a file written by SnapshotWriter.
/// @throws Error if the file cannot be opened or has no `/snapshots` group.
std::size_t snapshotCountInFile(const std::filesystem::path& h5file);

/// @brief The root attributes of a snapshot file: scene, kernel, and every other string / numeric attribute
/// except `dimension` and `sph_version` (returned through the pointers when not null).
/// @throws Error if the file cannot be read.
RunInfo readRunInfo(const std::filesystem::path& h5file, int* dimension = nullptr, std::string* sphVersion = nullptr);

/// @brief Name of snapshot group `index` inside the file: "/snapshots/" + 6-digit zero-padded index.
std::string snapshotGroupName(std::size_t index);

} // namespace sph
