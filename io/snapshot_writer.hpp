#pragma once
/// @file
/// @brief HDF5 snapshot output of a particle store, with an XDMF sidecar so ParaView opens the time series, and
/// the matching reader (tests, restart, post-processing).
///
/// Files (for `out/run.h5`: `out/run.xmf` and the directory `out/run.snapshots/` beside it)
/// -------------------------------------------------------------------------------------------
///
///     out/run.h5                        the run file: what readers and tools open (layout below); small, it holds
///                                       the root attributes and one HDF5 external link per snapshot
///     out/run.snapshots/000000.h5       snapshot 0: its root group is the snapshot group (attributes, datasets)
///     out/run.snapshots/000001.h5 ...
///     out/run.snapshots/polyvertex_<N>.h5   dataset /polyvertex_<N> = 0..N-1, one file per distinct N (XDMF)
///     out/run.xmf                       the XDMF sidecar (ParaView)
///
/// The directory is the run file's name with its extension replaced by `.snapshots` (like the `.xmf`). Each snapshot
/// costs the writing of its own file and of the small run file (an external link is ~100 bytes), so the hundredth
/// snapshot costs what the first does; before, one file held all and each change copied it whole.
///
/// Run-file layout, as any HDF5 reader sees it (h5py, HDFView and the readers below follow the links unasked)
/// ---------------------------------------------------------------------------------------------------------
///
///     /                               root attributes:
///                                       scene        string (variable-length UTF-8)
///                                       kernel       string
///                                       dimension    int32   (1, 2 or 3)
///                                       sph_version  string  (SPH_VERSION at library build time, else "unknown")
///                                       <extra>      string or float64, one per RunInfo::extra / extraNumbers
///     /snapshots/                     one external link per snapshot, named by a 6-digit zero-padded counter:
///     /snapshots/000000/              -> run.snapshots/000000.h5:/  attributes: time (float64), step (int64)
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
///     /xdmf/polyvertex_<N>            -> run.snapshots/polyvertex_<N>.h5:/polyvertex_<N>, int64 = 0..N-1: the XDMF
///                                     vertex connectivity, one per distinct N (shared)
///
/// - The links name their files relative to the run file's directory (`run.snapshots/000000.h5`). HDF5 looks for
///   such a file first under the HDF5_EXT_PREFIX environment variable when that is set, then beside the file
///   holding the link, then in the working directory (H5Lcreate_external), so run.h5 reads the same from any
///   working directory, and the run file, the .xmf and the directory can be moved or copied together.
/// - Arrays are row-major and particle-major: value d of particle i of a vector field is at [i][d], exactly what
///   h5py/numpy shows as `f["/snapshots/000000/velocity"][i, d]`.
/// - Field datasets are float32 when Real = float and float64 when Real = double (little-endian IEEE).
/// - A snapshot holds only the fields the caller asked for (default: every live field); `position` and `id` are
///   always there. Dataset names are the field names; `id` and names starting with `xdmf_` are reserved.
/// - Snapshot groups track link creation order, so the reader restores the fields in the order they were written.
/// - Creating a writer over an existing file truncates it (the old snapshots are gone): it replaces the run file
///   and the `.xmf`, then empties the snapshot directory (files of the old run, temporaries of a killed one).
///
/// Atomicity and readers
/// - Every file is written under a temporary name `<file>.tmp.<pid>` and renamed into place (io/atomic_file.hpp),
///   in this order: the snapshot's file (and a new N's polyvertex file), then the run file (a copy of it with the
///   new link), then the .xmf. A run killed at any moment thus leaves every file whole: the snapshots the run file
///   lists are complete, the one being written is lost (at most a temporary or an unlisted snapshot file stays
///   behind, removed by the next writer), and the .xmf names only listed snapshots. writeProfile and
///   writeSnapshotAttribute replace the last snapshot's file by a modified copy of it, the same way.
/// - No file is held open between calls: other processes can read the run while it goes on (a reader that has a
///   file open keeps the version it opened; HDF5's file locking never gets in the way).
/// - atomic = true (the default): each file is also flushed to disk (fsync) before its rename, and the directory
///   after it, so the above holds across an OS crash or power cut too. atomic = false skips the fsyncs: the same
///   files, as safe against a killed run, but a crash of the machine may lose the snapshots it had not yet written
///   out. Only where fsync is slow (some network file systems) is that worth it.
///
/// XDMF sidecar (`run.xmf`: the HDF5 file name with the extension replaced by `.xmf`)
/// - XDMF 3 syntax, read by ParaView's "XDMF Reader" (Xdmf2) and "Xdmf3 Reader": a Temporal collection holding one
///   Uniform grid per snapshot with `<Time Value=.../>`, a Polyvertex topology of N one-node cells (explicit
///   connectivity `polyvertex_<N>`: the Xdmf3 reader makes no cells without it), an XYZ geometry pointing
///   at `position` (Dim = 3) or `xdmf_xyz` (Dim < 3), and one node-centred Attribute per written field except
///   `position` (the geometry already holds it), plus `id`.
/// - Attribute types: Scalar for scalars, Vector (N 3) / Tensor (N 3 3) for vector / tensor fields when Dim = 3,
///   Matrix for vector (N Dim) and tensor fields when Dim < 3; a Dim < 3 tensor is declared flat, Dimensions
///   "N Dim*Dim" over its N x Dim x Dim dataset, so both readers see Dim*Dim components (2-D: 4, row-major).
/// - Every DataItem is `Format="HDF"` and names the snapshot's own file, relative to the .xmf:
///   `run.snapshots/000000.h5:/<field>` and `run.snapshots/polyvertex_<N>.h5:/polyvertex_<N>`, so ParaView reads
///   the data without following any link.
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

namespace io_detail {
struct SnapshotRecord;
}

/// @brief Run metadata stored as root attributes of the snapshot file.
struct RunInfo {
    std::string scene;                                        ///< scene name, e.g. "dam_break"
    std::string kernel;                                       ///< kernel name, e.g. "wendland_c2"
    std::vector<std::pair<std::string, std::string>> extra;   ///< extra string attributes (name, value)
    std::vector<std::pair<std::string, double>> extraNumbers; ///< extra float64 attributes (name, value)
};

/// @brief Writes snapshots of a Particles<Dim, Real> store: one HDF5 file per snapshot, the run file linking them
/// all, and the XDMF sidecar.
///
/// Not thread-safe: one writer per file, called from one thread. Movable, not copyable (a moved-from writer may
/// only be destroyed or assigned to); the file is closed by the destructor.
template <int Dim, class Real>
class SnapshotWriter {
public:
    /// @brief Creates the parent directories and the run file (truncating an existing one: its snapshot files are
    /// removed), writes the root attributes, an empty .xmf and the (empty) snapshot directory.
    /// @param h5file path of the run file; the .xmf and the snapshot directory go beside it (see xdmfPath(),
    /// snapshotDirectory()).
    /// @param info scene, kernel and extra attributes.
    /// @param atomic true: every file is flushed to disk (fsync) before it is renamed into place, so the output
    /// survives an OS crash as well as a killed run; false: not (faster where fsync is slow; a killed run still loses
    /// at most the snapshot being written). See "Atomicity and readers" in the file comment.
    /// @throws InvalidArgument if an extra attribute name is empty, duplicated or one of the reserved names
    /// (scene, kernel, dimension, sph_version), or h5file ends in ".xmf" or ".snapshots".
    /// @throws Error if a directory or a file cannot be created, or an old snapshot file cannot be removed.
    SnapshotWriter(std::filesystem::path h5file, RunInfo info, bool atomic = true);
    ~SnapshotWriter();
    SnapshotWriter(SnapshotWriter&&) noexcept;
    SnapshotWriter& operator=(SnapshotWriter&&) noexcept;
    SnapshotWriter(const SnapshotWriter&) = delete;
    SnapshotWriter& operator=(const SnapshotWriter&) = delete;

    /// @brief Appends snapshot number snapshotCount(): writes its file, links it from the run file, rewrites the .xmf.
    /// @param p the particle store.
    /// @param time simulation time, stored as the group attribute `time` and the XDMF grid time.
    /// @param step step number, stored as the group attribute `step`.
    /// @param fields names of the fields to write; empty = every live field. `position` and `id` are always
    /// written; duplicates are written once.
    /// @throws InvalidArgument if a requested field is not live in p, or a field name cannot be a dataset name
    /// (contains '/', is ".", or is reserved); nothing is written then.
    /// @throws Error if HDF5 or the file system fails; the run file is unchanged, no partial file is left behind
    /// and the count is unchanged.
    void write(const Particles<Dim, Real>& p, double time, std::int64_t step, std::span<const std::string> fields = {});

    /// @brief Writes a profile (e.g. an exact solution sampled on a line) into the last written snapshot as the
    /// group `/snapshots/NNNNNN/<group>` holding one 1-D float64 dataset per column. The XDMF does not refer to it.
    /// The snapshot's file is replaced by a modified copy (the cost of that one snapshot).
    /// @param group name of the sub-group (a valid dataset name: no '/', not ".", not a field of that snapshot,
    /// not `id`, no `xdmf_` prefix).
    /// @param columns (name, values) pairs; the names distinct and valid dataset names, the columns of equal length.
    /// @throws InvalidArgument if no snapshot was written yet, the group exists in it already, or a name or length
    /// is invalid; nothing is written then.
    /// @throws Error if HDF5 fails (the snapshot's file is unchanged).
    void writeProfile(std::string_view group, const std::vector<std::pair<std::string, std::vector<double>>>& columns);

    /// @brief Adds (or overwrites) an int64 attribute of the last written snapshot group, e.g. `failed = 1` on the
    /// state a failed run ended in. The snapshot's file is replaced by a modified copy, as in writeProfile.
    /// @throws InvalidArgument if no snapshot was written yet or the name is empty, `time` or `step`.
    /// @throws Error if HDF5 fails.
    void writeSnapshotAttribute(std::string_view name, std::int64_t value);

    /// @brief For a writer whose snapshot files others write (the ranks of a distributed run, together:
    /// distributed/distributed_output.hpp): appends snapshot snapshotCount(), described by rec
    /// (io/snapshot_content.hpp), as write() does once the files are written. The snapshot's file
    /// (snapshotFile(snapshotCount())) and, for a particle count not written before, its connectivity file
    /// (connectivityFile(count)) must exist, whole.
    /// @throws InvalidArgument if rec is not the next snapshot's; Error as write() does.
    void appendWritten(const io_detail::SnapshotRecord& rec);
    /// @brief The file of snapshot `index`, in snapshotDirectory().
    std::filesystem::path snapshotFile(std::size_t index) const;
    /// @brief The file of the XDMF connectivity of `count` particles, in snapshotDirectory().
    std::filesystem::path connectivityFile(std::size_t count) const;
    /// @brief Whether connectivityFile(count) was written already (by an earlier snapshot of that count).
    bool hasConnectivity(std::size_t count) const;

    /// @brief Number of snapshots written so far.
    std::size_t snapshotCount() const;
    /// @brief The run file.
    const std::filesystem::path& path() const;
    /// @brief The directory of the snapshot files: path() with its extension replaced by ".snapshots".
    std::filesystem::path snapshotDirectory() const;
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
