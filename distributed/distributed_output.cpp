/// @file
/// @brief The ranks of a distributed run writing its snapshots and checkpoints together
/// (distributed/distributed_output.hpp).
#include "distributed/distributed_output.hpp"

#include <hdf5.h>

#include <algorithm>
#include <functional>
#include <limits>
#include <memory>
#include <numeric>
#include <system_error>
#include <utility>
#include <vector>

#include "distributed/agreement.hpp"
#include "distributed/store_records.hpp"
#include "io/atomic_file.hpp"
#include "io/checkpoint_content.hpp"
#include "io/snapshot_content.hpp"

namespace fs = std::filesystem;

namespace sph {
namespace {

using namespace distributed_detail;
using namespace io_detail;

int rankIn(MPI_Comm comm) {
    int rank = 0;
    MPI_Comm_rank(comm, &rank);
    return rank;
}

std::string broadcast(MPI_Comm comm, std::string text) {
    int size = static_cast<int>(text.size());
    MPI_Bcast(&size, 1, MPI_INT, 0, comm);
    text.resize(static_cast<std::size_t>(size));
    MPI_Bcast(text.data(), size, MPI_CHAR, 0, comm);
    return text;
}

// The property lists of a file the ranks write together: MPI-IO access, collective transfers.
struct Together {
    PlistHandle access, transfer;
    Together(MPI_Comm comm, const fs::path& shownAs) {
        const std::string what = "cannot set up the parallel (MPI-IO) access";
        access = PlistHandle(checkId(H5Pcreate(H5P_FILE_ACCESS), shownAs, what));
        checkOk(H5Pset_fapl_mpio(access.get(), comm, MPI_INFO_NULL), shownAs, what);
        transfer = PlistHandle(checkId(H5Pcreate(H5P_DATASET_XFER), shownAs, what));
        checkOk(H5Pset_dxpl_mpio(transfer.get(), H5FD_MPIO_COLLECTIVE), shownAs, what);
    }
};

// writeAtomically (io/atomic_file.hpp) by the ranks of comm together: rank 0 chooses the temporary beside `target`
// (rank 0's target; the others' is not read), every rank calls write(temporary, target) to create and fill it
// together, then rank 0 flushes it, renames it over the target and flushes the directory. A failure anywhere throws on
// every rank; the temporary is removed and the target unchanged.
void writeTogether(const fs::path& target, MPI_Comm comm, bool durable,
                   const std::function<void(const fs::path& temporary, const fs::path& target)>& write) {
    const bool root = rankIn(comm) == 0;
    collectively(comm, [&] {
        if (!root) return;
        std::error_code ec;
        if (const fs::path dir = target.parent_path(); !dir.empty()) {
            fs::create_directories(dir, ec);
            if (ec)
                throw Error("'" + target.string() + "': cannot create directory '" + dir.string() +
                            "': " + ec.message());
        }
        if (fs::is_directory(target, ec))
            throw Error("'" + target.string() + "' is a directory: cannot create a file of that name");
    });
    const fs::path to = broadcast(comm, root ? target.string() : std::string());
    const fs::path tmp = broadcast(comm, root ? temporaryPath(target).string() : std::string());
    try {
        collectively(comm, [&] { write(tmp, to); });
        collectively(comm, [&] {
            if (!root) return;
            if (durable) syncPath(tmp);
            std::error_code ec;
            fs::rename(tmp, to, ec);
            if (ec)
                throw Error("'" + to.string() + "': cannot rename the temporary '" + tmp.string() +
                            "' over it: " + ec.message());
        });
    } catch (...) {
        std::error_code ec;
        if (root) fs::remove(tmp, ec);
        throw;
    }
    if (durable)
        collectively(comm, [&] {
            if (root) syncPath(to.parent_path().empty() ? fs::path(".") : to.parent_path()); // the rename itself
        });
}

// The attributes of a checkpoint are written collectively, with one value on every rank: rank 0's carried state.
CarriedState rootsState(MPI_Comm comm, CarriedState s) {
    double reals[6] = {s.time, s.suggestedDt, s.firstDt, s.initialNeighbours, s.lastDt, 0};
    std::int64_t counts[6] = {s.steps,        s.evaluations,       s.wallCrossings,
                              s.ratesCurrent, s.integratorStarted, s.rejectedSteps};
    MPI_Bcast(reals, 6, MPI_DOUBLE, 0, comm);
    MPI_Bcast(counts, 6, MPI_INT64_T, 0, comm);
    s.time = reals[0], s.suggestedDt = reals[1], s.firstDt = reals[2], s.initialNeighbours = reals[3];
    s.lastDt = reals[4];
    s.steps = counts[0], s.evaluations = counts[1], s.wallCrossings = counts[2], s.ratesCurrent = counts[3] != 0;
    s.integratorStarted = counts[4] != 0, s.rejectedSteps = counts[5];
    s.searchOrder.clear(); // a distributed run carries none (DistributedSimulation::carriedState)
    return s;
}

} // namespace

template <int Dim>
IdShare<Dim> shareById(const DistributedSimulation<Dim>& sim) {
    const MPI_Comm comm = sim.communicator();
    const std::size_t ranks = static_cast<std::size_t>(sim.ranks());
    const Particles<Dim>& p = sim.domain().particles();
    const auto halo = sim.domain().haloMarks();
    const auto id = p.ids();
    std::vector<std::size_t> owned; // store indices, by id (a domain's store is in id order already)
    owned.reserve(p.size());
    for (std::size_t i = 0; i < p.size(); ++i)
        if (halo.empty() || !halo[i]) owned.push_back(i);
    auto byId = [&](std::size_t a, std::size_t b) { return id[a] < id[b]; };
    if (!std::is_sorted(owned.begin(), owned.end(), byId)) std::sort(owned.begin(), owned.end(), byId);
    std::int64_t range[2] = {std::numeric_limits<std::int64_t>::max(), std::numeric_limits<std::int64_t>::max()};
    if (!owned.empty()) range[0] = id[owned.front()], range[1] = -id[owned.back()];
    MPI_Allreduce(MPI_IN_PLACE, range, 2, MPI_INT64_T, MPI_MIN, comm); // the smallest id and the largest
    range[1] = -range[1];
    IdShare<Dim> share;
    const std::uint64_t mine = owned.size();
    MPI_Allreduce(&mine, &share.total, 1, MPI_UINT64_T, MPI_SUM, comm);
    // Shares of width w cover lo .. hi: (hi - lo) / w < P. Unsigned: hi - lo may exceed the int64 range.
    const std::uint64_t lo = static_cast<std::uint64_t>(range[0]);
    const std::uint64_t width =
        share.total == 0 ? 1 : (static_cast<std::uint64_t>(range[1]) - lo) / static_cast<std::uint64_t>(ranks) + 1;

    // The owned records in id order, so each rank's are one run of them (MPI counts: int).
    Particles<Dim>& store = const_cast<Particles<Dim>&>(p); // Columns reads through non-const pointers
    const Columns<Dim> from(store);
    const std::size_t recordWidth = from.data.size();
    const int w = static_cast<int>(recordWidth);
    std::vector<int> sendCounts(ranks, 0), recvCounts(ranks, 0), sendAt(ranks, 0), recvAt(ranks, 0);
    std::vector<std::int64_t> sendIds(owned.size());
    std::unique_ptr<double[]> send(new double[owned.size() * recordWidth]); // uninitialised: every value is set
    for (std::size_t k = 0; k < owned.size(); ++k) {
        sendIds[k] = id[owned[k]];
        from.pack(owned[k], send.get() + k * recordWidth);
        ++sendCounts[(static_cast<std::uint64_t>(sendIds[k]) - lo) / width];
    }
    MPI_Alltoall(sendCounts.data(), 1, MPI_INT, recvCounts.data(), 1, MPI_INT, comm);
    std::size_t received = 0;
    for (std::size_t q = 0; q < ranks; ++q) {
        sendAt[q] = q ? sendAt[q - 1] + sendCounts[q - 1] : 0;
        recvAt[q] = static_cast<int>(received);
        received += static_cast<std::size_t>(recvCounts[q]);
    }
    std::vector<std::int64_t> gotIds(received);
    MPI_Alltoallv(sendIds.data(), sendCounts.data(), sendAt.data(), MPI_INT64_T, gotIds.data(), recvCounts.data(),
                  recvAt.data(), MPI_INT64_T, comm);
    for (std::size_t q = 0; q < ranks; ++q) // the same exchange, in records of w values
        sendCounts[q] *= w, sendAt[q] *= w, recvCounts[q] *= w, recvAt[q] *= w;
    std::unique_ptr<double[]> got(new double[received * recordWidth]);
    MPI_Alltoallv(send.get(), sendCounts.data(), sendAt.data(), MPI_DOUBLE, got.get(), recvCounts.data(), recvAt.data(),
                  MPI_DOUBLE, comm);
    send.reset();

    // Each sender's records arrive in id order; the senders' interleave: sorted by id.
    std::vector<std::size_t> order(received);
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gotIds[a] < gotIds[b]; });
    share.rows = sameFields(p, received);
    const Columns<Dim> to(share.rows);
    for (std::size_t k = 0; k < received; ++k) {
        to.unpack(k, got.get() + order[k] * recordWidth);
        share.rows.ids()[k] = gotIds[order[k]];
    }
    const std::uint64_t count = received;
    MPI_Exscan(&count, &share.first, 1, MPI_UINT64_T, MPI_SUM, comm);
    if (sim.rank() == 0) share.first = 0; // MPI_Exscan leaves rank 0's undefined
    return share;
}

namespace {

// f(rows, block's first, total): the rows this rank writes. One rank whose store is in id order writes the store
// itself; otherwise its share (shareById).
template <int Dim, class F>
void withShare(const DistributedSimulation<Dim>& sim, F&& f) {
    const Particles<Dim>& p = sim.domain().particles();
    const auto id = p.ids();
    if (sim.ranks() == 1 && sim.domain().haloMarks().empty() &&
        std::adjacent_find(id.begin(), id.end(), std::greater_equal<>()) == id.end())
        return f(p, std::uint64_t{0}, std::uint64_t{p.size()});
    const IdShare<Dim> share = shareById(sim);
    f(share.rows, share.first, share.total);
}

} // namespace

template <int Dim>
DistributedSnapshotWriter<Dim>::DistributedSnapshotWriter(fs::path h5file, RunInfo info, MPI_Comm comm, bool atomic)
    : comm_(comm), rank_(rankIn(comm)), durable_(atomic), h5_(std::move(h5file)) {
    collectively(comm_, [&] {
        if (rank_ == 0) writer_ = std::make_unique<SnapshotWriter<Dim, double>>(h5_, std::move(info), atomic);
    });
}

template <int Dim>
DistributedSnapshotWriter<Dim>::~DistributedSnapshotWriter() = default;

template <int Dim>
void DistributedSnapshotWriter<Dim>::write(const DistributedSimulation<Dim>& sim, std::span<const std::string> fields) {
    int same = MPI_UNEQUAL;
    MPI_Comm_compare(sim.communicator(), comm_, &same);
    if (same != MPI_IDENT && same != MPI_CONGRUENT)
        throw InvalidArgument(
            "DistributedSnapshotWriter::write: the simulation runs on another communicator than the "
            "writer's (create the writer with the simulation's, DistributedSimulation::communicator())");
    silenceHdf5();
    withShare(sim, [&](const Particles<Dim>& rows, std::uint64_t first, std::uint64_t total) {
        // Every rank has every field (a share of no rows too): the same record, or the same refusal, on every rank.
        const SnapshotRecord rec = collectively(
            comm_, [&] { return snapshotRecord(rows, count_, total, sim.time(), sim.stepCount(), fields); });
        const bool root = rank_ == 0;
        int newCount = root && !writer_->hasConnectivity(total) ? 1 : 0;
        MPI_Bcast(&newCount, 1, MPI_INT, 0, comm_);
        auto block = [&](hid_t transfer) { return RowBlock{first, rows.size(), total, transfer}; };
        if (newCount)
            writeTogether(root ? writer_->connectivityFile(total) : fs::path(), comm_, durable_,
                          [&](const fs::path& tmp, const fs::path& target) {
                              const Together lists(comm_, target);
                              FileHandle file = createRunFile(tmp, target, lists.access.get());
                              writeConnectivityContent(file.get(), block(lists.transfer.get()), target);
                              if (file.close() < 0) fail(target, "cannot close the file after writing it (disk full?)");
                          });
        writeTogether(root ? writer_->snapshotFile(count_) : fs::path(), comm_, durable_,
                      [&](const fs::path& tmp, const fs::path& target) {
                          const Together lists(comm_, target);
                          FileHandle file = createRunFile(tmp, target, lists.access.get());
                          writeSnapshotContent(file.get(), rows, rec, block(lists.transfer.get()), target);
                          if (file.close() < 0) fail(target, "cannot close the file after writing it (disk full?)");
                      });
        collectively(comm_, [&] {
            if (root) writer_->appendWritten(rec);
        });
    });
    ++count_;
}

template <int Dim>
void DistributedSnapshotWriter<Dim>::writeSnapshotAttribute(std::string_view name, std::int64_t value) {
    collectively(comm_, [&] {
        if (rank_ == 0) writer_->writeSnapshotAttribute(name, value);
    });
}

template <int Dim>
void writeCheckpoint(const fs::path& file, const DistributedSimulation<Dim>& sim, const CheckpointInfo& info) {
    const CarriedState state = rootsState(sim.communicator(), sim.carriedState());
    silenceHdf5();
    withShare(sim, [&](const Particles<Dim>& rows, std::uint64_t first, std::uint64_t total) {
        writeTogether(file, sim.communicator(), true, [&](const fs::path& tmp, const fs::path& target) {
            const Together lists(sim.communicator(), target);
            FileHandle f = createCheckpointFile(tmp, target, lists.access.get());
            writeCheckpointContent(f.get(), rows, state, info,
                                   RowBlock{first, rows.size(), total, lists.transfer.get()}, target);
            if (f.close() < 0) throw Error("checkpoint '" + target.string() + "': cannot close the file (disk full?)");
        });
    });
}

#define SPH_DISTRIBUTED_OUTPUT(D)                                                                                      \
    template IdShare<D> shareById<D>(const DistributedSimulation<D>&);                                                 \
    template class DistributedSnapshotWriter<D>;                                                                       \
    template void writeCheckpoint<D>(const fs::path&, const DistributedSimulation<D>&, const CheckpointInfo&);
SPH_DISTRIBUTED_OUTPUT(1)
SPH_DISTRIBUTED_OUTPUT(2)
SPH_DISTRIBUTED_OUTPUT(3)
#undef SPH_DISTRIBUTED_OUTPUT

} // namespace sph
