#pragma once
/// @file
/// @brief What a checkpoint file holds, written by one process or by the ranks of a distributed run together
/// (internal to io/ and distributed/): each writes its block of the particle rows (RowBlock) of the same datasets.
#include <hdf5.h>

#include <filesystem>

#include "io/checkpoint.hpp"
#include "io/snapshot_format.hpp"

namespace sph::io_detail {

/// A new checkpoint file (its root tracks link creation order); fileAccess: MPI-IO for ranks that write it together.
FileHandle createCheckpointFile(const std::filesystem::path& path, const std::filesystem::path& shownAs,
                                hid_t fileAccess = H5P_DEFAULT);

/// The content of a checkpoint at its root (io/checkpoint.hpp): the attributes of info and state, and /particles, of
/// which `rows` is this process's block (block.count rows); /search_order as state holds it (the same on every rank).
template <int Dim, class Real>
void writeCheckpointContent(hid_t root, const Particles<Dim, Real>& rows, const CarriedState& state,
                            const CheckpointInfo& info, const RowBlock& block, const std::filesystem::path& file);

} // namespace sph::io_detail
