#pragma once
/// @file
/// @brief The layout of sph's HDF5 run files and what their writer and reader share (internal to io/): the group and
/// dataset names, errors that name the file, attributes, datasets, the snapshot groups (external links to one file per
/// snapshot) and their file names.
#include <hdf5.h>

#include <array>
#include <cstddef>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/hdf5_detail.hpp"

namespace sph::io_detail {

#ifdef SPH_VERSION
inline constexpr const char* kSphVersion = SPH_VERSION;
#else
inline constexpr const char* kSphVersion = "unknown";
#endif

inline constexpr const char* kSnapshotsGroup = "/snapshots";
inline constexpr const char* kXdmfGroup = "/xdmf";
inline constexpr const char* kXyzDataset = "xdmf_xyz";
inline constexpr const char* kIdDataset = "id";
inline constexpr std::array<std::string_view, 4> kReservedRootAttributes = {"scene", "kernel", "dimension",
                                                                            "sph_version"};

/// @throws Error "snapshot file 'FILE': WHAT (HDF5: ...)"
[[noreturn]] void fail(const std::filesystem::path& file, const std::string& what);
/// id, or fail(file, what) when it is negative.
hid_t checkId(hid_t id, const std::filesystem::path& file, const std::string& what);
/// fail(file, what) when status is negative.
void checkOk(herr_t status, const std::filesystem::path& file, const std::string& what);

TypeHandle utf8StringType(const std::filesystem::path& file);
void writeStringAttribute(hid_t obj, const std::string& name, const std::string& value,
                          const std::filesystem::path& file);
std::string readStringAttribute(hid_t attr, const std::string& name, const std::filesystem::path& file);
void writeDataset(hid_t group, const std::string& groupName, const std::string& name, hid_t fileType, hid_t memType,
                  std::span<const hsize_t> dims, const void* data, const std::filesystem::path& file);

/// Which rows of a dataset of particle rows this process writes: [first, first + count) of `total`, with the transfer
/// property list `transfer`. One process writes them all (whole(n)); the ranks of a distributed run write one file
/// together, each its block of the rows, with a collective transfer (distributed/distributed_output.cpp).
struct RowBlock {
    hsize_t first = 0;
    hsize_t count = 0;
    hsize_t total = 0;
    hid_t transfer = H5P_DEFAULT;
    static RowBlock whole(std::size_t n) { return {0, n, n, H5P_DEFAULT}; }
};

/// Creates the dataset `name` of block.total rows, each of shape rowShape (empty: a scalar per row), and writes this
/// process's block of them from `data` (block.count rows, row-major). In a collective write every process calls it,
/// with a block of no rows too.
void writeRows(hid_t group, const std::string& groupName, const std::string& name, hid_t fileType, hid_t memType,
               std::span<const hsize_t> rowShape, const void* data, const RowBlock& block,
               const std::filesystem::path& file);

/// Opens snapshot group `groupName` of the run file: an external link to the root of its snapshot file, which HDF5
/// looks for beside the run file. A failure names that file (missing, unreadable, or a write that was cut off).
GroupHandle openSnapshotGroup(hid_t fileId, const std::string& groupName, const std::filesystem::path& file);
FileHandle openForReading(const std::filesystem::path& file);
std::size_t countSnapshots(hid_t fileId, const std::filesystem::path& file);
/// Link names of a group, in creation order where tracked, else in name order.
std::vector<std::string> linkNames(hid_t group, const std::string& groupName, const std::filesystem::path& file);

/// Usable as an HDF5 link name and not shadowing the datasets the writer adds.
bool isPlainDatasetName(const std::string& name);
/// The connectivity of n particles: its dataset name, in its own file and (as a link) under /xdmf of the run file.
std::string polyvertexName(std::size_t n);
/// The file of snapshot `index` inside the snapshot directory: 6-digit zero-padded like its group name.
std::string snapshotFileName(std::size_t index);

template <class T>
void writeNumberAttribute(hid_t obj, const std::string& name, hid_t fileType, hid_t memType, T value,
                          const std::filesystem::path& file) {
    const std::string what = "cannot write attribute '" + name + "'";
    SpaceHandle space(checkId(H5Screate(H5S_SCALAR), file, what));
    AttrHandle attr(
        checkId(H5Acreate2(obj, name.c_str(), fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT), file, what));
    checkOk(H5Awrite(attr.get(), memType, &value), file, what);
}

template <class T>
T readNumberAttribute(hid_t obj, const std::string& name, hid_t memType, const std::filesystem::path& file) {
    const std::string what = "cannot read attribute '" + name + "'";
    AttrHandle attr(checkId(H5Aopen(obj, name.c_str(), H5P_DEFAULT), file, what));
    T value{};
    checkOk(H5Aread(attr.get(), memType, &value), file, what);
    return value;
}

} // namespace sph::io_detail
