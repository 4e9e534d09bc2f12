#pragma once
/// @file
/// @brief The XDMF sidecar of a run file (internal to io/): one temporal collection of the snapshots, each grid's
/// geometry, fields and ids pointing straight at the datasets of its snapshot file, so ParaView opens the run.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "core/fields.hpp"

namespace sph::io_detail {

struct FieldRecord {
    std::string name;
    FieldKind kind;
};

struct SnapshotRecord {
    std::string group; // "/snapshots/NNNNNN"
    std::string file;  // "NNNNNN.h5", in the snapshot directory
    double time;
    std::int64_t step;
    std::size_t n;
    std::vector<FieldRecord> fields;   // position first
    std::vector<std::string> profiles; // groups written by writeProfile
};

/// The whole XDMF file; `dir` is the snapshot directory's name, relative to the .xmf (which lies beside the run file).
std::string xdmfText(const std::string& dir, int dim, int realBytes, const std::vector<SnapshotRecord>& snaps);
/// Writes the whole file to a temporary beside it and renames it over the old one, so readers never see half a file.
/// @throws Error naming the file
void replaceFile(const std::filesystem::path& target, const std::string& text);

} // namespace sph::io_detail
