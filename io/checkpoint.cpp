/// @file
/// @brief HDF5 checkpoints; the layout is documented in io/checkpoint.hpp.
#include "io/checkpoint.hpp"

#include <hdf5.h>

#include <array>
#include <cstdio>
#include <type_traits>
#include <utility>
#include <vector>

#include "io/atomic_file.hpp"
#include "io/checkpoint_content.hpp"
#include "io/hdf5_detail.hpp"
#include "io/snapshot_format.hpp"

#ifndef SPH_VERSION
#define SPH_VERSION "unknown"
#endif

namespace sph {
namespace {

namespace fs = std::filesystem;

constexpr const char* kFormat = "sph checkpoint";
constexpr std::int64_t kFormatVersion = 1;

using namespace io_detail;

[[noreturn]] void failCheckpoint(const fs::path& file, const std::string& what) {
    std::string msg = "checkpoint '" + file.string() + "': " + what;
    if (const std::string detail = hdf5Detail(); !detail.empty()) msg += " (HDF5: " + detail + ")";
    throw Error(msg);
}

hid_t check(hid_t id, const fs::path& file, const std::string& what) {
    if (id < 0) failCheckpoint(file, what);
    return id;
}

void check(herr_t status, const fs::path& file, const std::string& what, int) {
    if (status < 0) failCheckpoint(file, what);
}

template <class T>
void writeAttribute(hid_t obj, const char* name, T value, const fs::path& file) {
    const std::string what = std::string("cannot write attribute '") + name + "'";
    SpaceHandle space(check(H5Screate(H5S_SCALAR), file, what));
    AttrHandle attr(check(H5Acreate2(obj, name, fileType<T>(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file, what));
    check(H5Awrite(attr.get(), nativeType<T>(), &value), file, what, 0);
}

void writeString(hid_t obj, const char* name, const std::string& value, const fs::path& file) {
    const std::string what = std::string("cannot write attribute '") + name + "'";
    TypeHandle type(check(H5Tcopy(H5T_C_S1), file, what));
    check(H5Tset_size(type.get(), H5T_VARIABLE), file, what, 0);
    check(H5Tset_cset(type.get(), H5T_CSET_UTF8), file, what, 0);
    SpaceHandle space(check(H5Screate(H5S_SCALAR), file, what));
    AttrHandle attr(check(H5Acreate2(obj, name, type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file, what));
    const char* text = value.c_str();
    check(H5Awrite(attr.get(), type.get(), &text), file, what, 0);
}

bool hasAttribute(hid_t obj, const char* name) {
    return H5Aexists(obj, name) > 0;
}

template <class T>
T readAttribute(hid_t obj, const char* name, const fs::path& file) {
    const std::string what = std::string("has no readable attribute '") + name + "' (written by another sph version?)";
    AttrHandle attr(check(H5Aopen(obj, name, H5P_DEFAULT), file, what));
    T value{};
    check(H5Aread(attr.get(), nativeType<T>(), &value), file, what, 0);
    return value;
}

std::string readString(hid_t obj, const char* name, const fs::path& file) {
    const std::string what = std::string("has no readable string attribute '") + name + "'";
    AttrHandle attr(check(H5Aopen(obj, name, H5P_DEFAULT), file, what));
    TypeHandle stored(check(H5Aget_type(attr.get()), file, what));
    if (H5Tget_class(stored.get()) != H5T_STRING || H5Tis_variable_str(stored.get()) <= 0)
        failCheckpoint(file, std::string("attribute '") + name + "' is not a variable-length string");
    TypeHandle type(check(H5Tcopy(H5T_C_S1), file, what));
    check(H5Tset_size(type.get(), H5T_VARIABLE), file, what, 0);
    check(H5Tset_cset(type.get(), H5Tget_cset(stored.get())), file, what, 0);
    char* text = nullptr;
    check(H5Aread(attr.get(), type.get(), &text), file, what, 0);
    std::string value = text ? text : "";
    H5free_memory(text);
    return value;
}

// Dataset `name` of block.total rows of rowShape, this process's block of them (io_detail::writeRows), its failure
// named as the checkpoint's.
template <class T>
void writeCheckpointRows(hid_t group, const std::string& name, std::span<const hsize_t> rowShape, const T* data,
                         const RowBlock& block, const fs::path& file) {
    try {
        writeRows(group, "", name, fileType<T>(), nativeType<T>(), rowShape, data, block, file);
    } catch (const Error&) {
        failCheckpoint(file, "cannot write dataset '" + name + "'");
    }
}

/// Reads a dataset of any rank into a flat vector; dims receives its shape.
template <class T>
std::vector<T> readDataset(hid_t group, const std::string& name, std::vector<hsize_t>& dims, const fs::path& file) {
    const std::string what = "cannot read dataset '" + name + "'";
    DatasetHandle set(check(H5Dopen2(group, name.c_str(), H5P_DEFAULT), file, what));
    SpaceHandle space(check(H5Dget_space(set.get()), file, what));
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank < 0 || rank > 3) failCheckpoint(file, what + ": rank " + std::to_string(rank));
    dims.assign(static_cast<std::size_t>(rank), 0);
    check(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0 ? -1 : 0, file, what, 0);
    hsize_t count = 1;
    for (hsize_t d : dims)
        count *= d;
    if (count > (hsize_t{1} << 40)) failCheckpoint(file, what + ": implausible size");
    std::vector<T> values(static_cast<std::size_t>(count));
    if (count > 0)
        check(H5Dread(set.get(), nativeType<T>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), file, what, 0);
    return values;
}

std::vector<std::string> datasetNames(hid_t group, const fs::path& file) {
    H5G_info_t info{};
    check(H5Gget_info(group, &info), file, "cannot list '/particles'", 0);
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const ssize_t length =
            H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        if (length < 0) failCheckpoint(file, "cannot list '/particles' in creation order");
        std::string name(static_cast<std::size_t>(length) + 1, '\0');
        H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT);
        name.resize(static_cast<std::size_t>(length));
        names.push_back(std::move(name));
    }
    return names;
}

} // namespace

template <int Dim, class Real>
void writeCheckpoint(const fs::path& target, const Simulation<Dim, Real>& sim, const CheckpointInfo& info) {
    writeCheckpoint(target, sim.particles(), sim.carriedState(), info);
}

namespace io_detail {

FileHandle createCheckpointFile(const fs::path& path, const fs::path& shownAs, hid_t fileAccess) {
    PlistHandle fcpl(check(H5Pcreate(H5P_FILE_CREATE), shownAs, "cannot create the file"));
    check(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), shownAs,
          "cannot create the file", 0);
    return FileHandle(
        check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fileAccess), shownAs, "cannot create the file"));
}

template <int Dim, class Real>
void writeCheckpointContent(hid_t root, const Particles<Dim, Real>& rows, const CarriedState& s,
                            const CheckpointInfo& info, const RowBlock& block, const fs::path& file) {
    writeString(root, "format", kFormat, file);
    writeAttribute<std::int64_t>(root, "format_version", kFormatVersion, file);
    writeAttribute<std::int32_t>(root, "dimension", Dim, file);
    writeString(root, "sph_version", SPH_VERSION, file);
    writeString(root, "scene", info.scene, file);
    writeString(root, "scene_identity", info.sceneIdentity, file);
    writeString(root, "integrator", info.integrator, file);
    writeAttribute(root, "time", s.time, file);
    writeAttribute<std::int64_t>(root, "step", s.steps, file);
    writeAttribute<std::int64_t>(root, "evaluations", s.evaluations, file);
    writeAttribute<std::int64_t>(root, "wall_crossings", s.wallCrossings, file);
    writeAttribute<std::int64_t>(root, "rates_current", s.ratesCurrent, file);
    writeAttribute<std::int64_t>(root, "integrator_started", s.integratorStarted, file);
    writeAttribute(root, "suggested_dt", s.suggestedDt, file);
    writeAttribute<std::int64_t>(root, "rejected_steps", s.rejectedSteps, file);
    writeAttribute(root, "first_dt", s.firstDt, file);
    writeAttribute(root, "last_dt", s.lastDt, file);
    writeAttribute(root, "initial_neighbours", s.initialNeighbours, file);

    PlistHandle gcpl(check(H5Pcreate(H5P_GROUP_CREATE), file, "cannot create '/particles'"));
    check(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), file,
          "cannot create '/particles'", 0);
    GroupHandle group(
        check(H5Gcreate2(root, "particles", H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), file, "cannot create '/particles'"));
    const std::size_t n = rows.size();
    std::vector<Real> buffer;
    for (const auto& name : rows.fieldNames()) {
        const FieldKind kind = rows.kind(name);
        const int nc = componentCount(kind, Dim);
        std::vector<hsize_t> shape;
        if (kind != FieldKind::Scalar) shape.push_back(Dim);
        if (kind == FieldKind::Tensor) shape.push_back(Dim);
        buffer.resize(n * static_cast<std::size_t>(nc));
        for (int c = 0; c < nc; ++c) {
            const Real* src = rows.data(name, c);
            for (std::size_t i = 0; i < n; ++i)
                buffer[i * static_cast<std::size_t>(nc) + static_cast<std::size_t>(c)] = src[i];
        }
        writeCheckpointRows(group.get(), name, shape, buffer.data(), block, file);
    }
    writeCheckpointRows<std::int64_t>(group.get(), "id", {}, rows.ids().data(), block, file);
    writeCheckpointRows<std::uint32_t>(root, "search_order", {}, s.searchOrder.data(),
                                       RowBlock{0, s.searchOrder.size(), s.searchOrder.size(), block.transfer}, file);
}

} // namespace io_detail

template <int Dim, class Real>
void writeCheckpoint(const fs::path& target, const Particles<Dim, Real>& p, const CarriedState& s,
                     const CheckpointInfo& info) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); // the library never prints
    writeAtomically(target, [&](const fs::path& file) {
        FileHandle f = createCheckpointFile(file, file);
        writeCheckpointContent(f.get(), p, s, info, RowBlock::whole(p.size()), file);
        if (f.close() < 0) failCheckpoint(file, "cannot close the file (disk full?)");
    });
}

template <int Dim, class Real>
Checkpoint<Dim, Real> readCheckpoint(const fs::path& file) {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
    std::error_code ec;
    if (!fs::is_regular_file(file, ec)) throw InvalidArgument("checkpoint '" + file.string() + "': no such file");
    if (H5Fis_hdf5(file.c_str()) <= 0)
        throw InvalidArgument("checkpoint '" + file.string() +
                              "' is not an HDF5 file (an sph checkpoint is the checkpoint.h5 that `sph run` writes)");
    FileHandle f(check(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), file, "cannot open for reading"));
    const hid_t root = f.get();
    if (!hasAttribute(root, "format") || readString(root, "format", file) != kFormat)
        throw InvalidArgument("'" + file.string() + "' is an HDF5 file but not an sph checkpoint (no root attribute " +
                              "format = \"" + kFormat + "\"; a snapshot file run.h5 cannot be restarted from)");
    const auto version = readAttribute<std::int64_t>(root, "format_version", file);
    if (version != kFormatVersion)
        throw InvalidArgument("checkpoint '" + file.string() + "' has format version " + std::to_string(version) +
                              ", this sph reads version " + std::to_string(kFormatVersion));
    const auto dim = readAttribute<std::int32_t>(root, "dimension", file);
    if (dim != Dim)
        throw InvalidArgument("checkpoint '" + file.string() + "' holds a " + std::to_string(dim) +
                              "-D state, asked for " + std::to_string(Dim) + "-D");
    Checkpoint<Dim, Real> c;
    c.info.scene = readString(root, "scene", file);
    c.info.sceneIdentity = readString(root, "scene_identity", file);
    c.info.integrator = readString(root, "integrator", file);
    CarriedState& s = c.state;
    s.time = readAttribute<double>(root, "time", file);
    s.steps = readAttribute<std::int64_t>(root, "step", file);
    s.evaluations = readAttribute<std::int64_t>(root, "evaluations", file);
    s.wallCrossings = readAttribute<std::int64_t>(root, "wall_crossings", file);
    s.ratesCurrent = readAttribute<std::int64_t>(root, "rates_current", file) != 0;
    s.integratorStarted = readAttribute<std::int64_t>(root, "integrator_started", file) != 0;
    s.suggestedDt = readAttribute<double>(root, "suggested_dt", file);
    s.rejectedSteps = readAttribute<std::int64_t>(root, "rejected_steps", file);
    s.firstDt = readAttribute<double>(root, "first_dt", file);
    s.lastDt = readAttribute<double>(root, "last_dt", file);
    s.initialNeighbours = readAttribute<double>(root, "initial_neighbours", file);

    GroupHandle group(check(H5Gopen2(root, "particles", H5P_DEFAULT), file, "has no '/particles' group"));
    std::vector<hsize_t> dims;
    const auto ids = readDataset<std::int64_t>(group.get(), "id", dims, file);
    if (dims.size() != 1) failCheckpoint(file, "'/particles/id' is not 1-D");
    const std::size_t n = ids.size();
    c.particles = Particles<Dim, Real>(n);
    std::copy(ids.begin(), ids.end(), c.particles.ids().begin());
    for (const std::string& name : datasetNames(group.get(), file)) {
        if (name == "id") continue;
        const auto values = readDataset<Real>(group.get(), name, dims, file);
        const bool rows = !dims.empty() && dims[0] == n;
        FieldKind kind;
        if (rows && dims.size() == 1)
            kind = FieldKind::Scalar;
        else if (rows && dims.size() == 2 && dims[1] == Dim)
            kind = FieldKind::Vector;
        else if (rows && dims.size() == 3 && dims[1] == Dim && dims[2] == Dim)
            kind = FieldKind::Tensor;
        else
            failCheckpoint(file, "dataset '/particles/" + name + "' is not N, N x Dim or N x Dim x Dim (N = " +
                                     std::to_string(n) + ", Dim = " + std::to_string(Dim) + ")");
        if (name == field::position && kind != FieldKind::Vector)
            failCheckpoint(file, "'/particles/position' is not N x Dim");
        if (name != field::position) c.particles.addField(name, kind);
        const int nc = componentCount(kind, Dim);
        for (int k = 0; k < nc; ++k) {
            Real* dst = c.particles.data(name, k);
            for (std::size_t i = 0; i < n; ++i)
                dst[i] = values[i * static_cast<std::size_t>(nc) + static_cast<std::size_t>(k)];
        }
    }
    s.searchOrder = readDataset<std::uint32_t>(root, "search_order", dims, file);
    if (dims.size() != 1 || (!s.searchOrder.empty() && s.searchOrder.size() != n))
        failCheckpoint(file, "'/search_order' does not have 0 or N = " + std::to_string(n) + " entries");
    std::vector<char> seen(s.searchOrder.size(), 0);
    for (std::uint32_t k : s.searchOrder) {
        if (k >= seen.size() || seen[k]) failCheckpoint(file, "'/search_order' is not a permutation");
        seen[k] = 1;
    }
    return c;
}

template <int Dim, class Real>
CheckpointInfo restoreCheckpoint(const fs::path& file, Simulation<Dim, Real>& sim,
                                 const std::string& expectedIdentity) {
    Checkpoint<Dim, Real> c = readCheckpoint<Dim, Real>(file);
    if (!expectedIdentity.empty() && c.info.sceneIdentity != expectedIdentity)
        throw InvalidArgument("checkpoint '" + file.string() + "' was written by scene '" + c.info.scene +
                              "' with other physics than the scene given (they differ in more than [output], "
                              "end_time, max_steps and description): restart it with the scene and --set overrides "
                              "it was run with");
    try {
        sim.restore(std::move(c.particles), c.state);
    } catch (const InvalidArgument& e) {
        throw InvalidArgument("checkpoint '" + file.string() + "' (scene '" + c.info.scene + "'): " + e.what());
    }
    return c.info;
}

#define SPH_CHECKPOINT(D)                                                                                              \
    template void io_detail::writeCheckpointContent<D, double>(hid_t, const Particles<D, double>&,                     \
                                                               const CarriedState&, const CheckpointInfo&,             \
                                                               const RowBlock&, const fs::path&);                      \
    template void writeCheckpoint<D, double>(const fs::path&, const Simulation<D, double>&, const CheckpointInfo&);    \
    template void writeCheckpoint<D, double>(const fs::path&, const Particles<D, double>&, const CarriedState&,        \
                                             const CheckpointInfo&);                                                   \
    template Checkpoint<D, double> readCheckpoint<D, double>(const fs::path&);                                         \
    template CheckpointInfo restoreCheckpoint<D, double>(const fs::path&, Simulation<D, double>&, const std::string&);
SPH_CHECKPOINT(1)
SPH_CHECKPOINT(2)
SPH_CHECKPOINT(3)
#undef SPH_CHECKPOINT

} // namespace sph
