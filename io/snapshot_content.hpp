#pragma once
/// @file
/// @brief What a snapshot's files hold, written by one process or by the ranks of a distributed run together
/// (internal to io/ and distributed/): each writes its block of the rows (RowBlock) of the same datasets.
#include <hdf5.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include "core/particles.hpp"
#include "io/snapshot_format.hpp"
#include "io/xdmf.hpp"

namespace sph::io_detail {

/// A new file whose root group tracks the creation order of its links (the reader restores the fields in the order
/// written) and of its attributes (readRunInfo lists the root attributes in that order). fileAccess: the file access
/// property list (MPI-IO for ranks that write it together).
FileHandle createRunFile(const std::filesystem::path& path, const std::filesystem::path& shownAs,
                         hid_t fileAccess = H5P_DEFAULT);

/// The record of snapshot `index` (`count` particles) of a store with p's fields: position first, then `fields` (empty:
/// every live field) once each.
/// @throws InvalidArgument if a field is not live in p or cannot be a dataset name
template <int Dim, class Real>
SnapshotRecord snapshotRecord(const Particles<Dim, Real>& p, std::size_t index, std::size_t count, double time,
                              std::int64_t step, std::span<const std::string> fields);

/// The content of snapshot rec's file at its root: the attributes time and step, every field of rec, `id` and (Dim <
/// 3) `xdmf_xyz`. `rows` holds this process's block of the rows, block.count of them.
template <int Dim, class Real>
void writeSnapshotContent(hid_t root, const Particles<Dim, Real>& rows, const SnapshotRecord& rec,
                          const RowBlock& block, const std::filesystem::path& file);

/// The polyvertex connectivity of block.total particles (0 .. total-1) at the root of its file: this block of it.
void writeConnectivityContent(hid_t root, const RowBlock& block, const std::filesystem::path& file);

} // namespace sph::io_detail
