#pragma once
/// @file
/// @brief A distributed run's output, written by all its ranks together (parallel HDF5, MPI-IO) into exactly the files
/// one process writes: the snapshots of io/snapshot_writer.hpp and the checkpoints of io/checkpoint.hpp, same layout,
/// particles in id order.
///
/// How: every rank sends its owned particles' rows to the rank whose share of the id range holds their ids (one
/// all-to-all; with ids lo .. hi, rank r's share is lo + [r w, (r + 1) w), w = floor((hi - lo) / P) + 1), sorts its
/// share by id, and every rank writes its share as one block of rows of every dataset, collectively. The file thus
/// lists the particles in id order, as the gathered store of one process does, and no rank holds more than its share
/// of a snapshot (with ids 0 .. N-1: N / P particles). Each file is written under a temporary name that rank 0 chooses
/// and renamed into place by rank 0 once every rank has written it (io/atomic_file.hpp), so a run killed while writing
/// loses at most the snapshot being written. The run file and the .xmf, small, rank 0 writes alone. A failure on any
/// rank ends the write on every rank with the lowest failing rank's error (distributed/agreement.hpp); a failure inside
/// HDF5's collective calls on some ranks only is HDF5's to report (it may wait for the others).
#include <mpi.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "distributed/distributed_simulation.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"

namespace sph {

/// @brief A rank's share of the particles by id: its rows in id order, and the place of the first of them in the
/// whole run's id order.
template <int Dim>
struct IdShare {
    Particles<Dim> rows;     ///< every field of the store, and the ids
    std::uint64_t first = 0; ///< the number of particles of the lower ranks' shares
    std::uint64_t total = 0; ///< the whole run's particle count
};

/// @brief Every rank's owned particles, sent to the ranks whose shares of the id range hold them (see the file
/// comment). Collective.
template <int Dim>
IdShare<Dim> shareById(const DistributedSimulation<Dim>& sim);

/// @brief SnapshotWriter for a distributed run: the same files, each snapshot written by every rank, its share.
template <int Dim>
class DistributedSnapshotWriter {
public:
    /// @brief Rank 0 creates the run file as SnapshotWriter's constructor does (every rank passes the same
    /// arguments). Collective.
    /// @throws what SnapshotWriter's constructor throws, on every rank
    DistributedSnapshotWriter(std::filesystem::path h5file, RunInfo info, MPI_Comm comm, bool atomic = true);
    ~DistributedSnapshotWriter();
    DistributedSnapshotWriter(const DistributedSnapshotWriter&) = delete;
    DistributedSnapshotWriter& operator=(const DistributedSnapshotWriter&) = delete;

    /// @brief Appends a snapshot of sim's state at its time and step, `fields` as SnapshotWriter::write takes them:
    /// every rank writes its share of the rows (shareById). Collective.
    /// @throws InvalidArgument (a field not live, on every rank) or Error as SnapshotWriter::write, on every rank
    void write(const DistributedSimulation<Dim>& sim, std::span<const std::string> fields = {});
    /// @brief SnapshotWriter::writeSnapshotAttribute, by rank 0. Collective.
    void writeSnapshotAttribute(std::string_view name, std::int64_t value);
    std::size_t snapshotCount() const { return count_; }
    const std::filesystem::path& path() const { return h5_; }

private:
    MPI_Comm comm_;
    int rank_ = 0;
    bool durable_ = true;
    std::filesystem::path h5_;
    std::unique_ptr<SnapshotWriter<Dim, double>> writer_; // rank 0's: the run file and the .xmf
    std::size_t count_ = 0;
};

/// @brief writeCheckpoint (io/checkpoint.hpp) of a distributed run, every rank writing its share of the rows: the
/// file one process writes from the gathered store and sim.carriedState() (rank 0's). Collective.
/// @throws Error naming the file and what failed, on every rank; the previous checkpoint is then unchanged
template <int Dim>
void writeCheckpoint(const std::filesystem::path& file, const DistributedSimulation<Dim>& sim,
                     const CheckpointInfo& info);

} // namespace sph
