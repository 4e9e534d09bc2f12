/// @file
/// @brief Writing sph's run files (io/snapshot_writer.hpp); their layout is io/snapshot_format.hpp, the XDMF sidecar
/// io/xdmf.hpp, the reader io/snapshot_reader.cpp.
#include "io/snapshot_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <system_error>
#include <type_traits>

#include "core/text.hpp"
#include "io/atomic_file.hpp"
#include "io/snapshot_content.hpp"
#include "io/snapshot_format.hpp"
#include "io/xdmf.hpp"

namespace sph {

using namespace io_detail;

namespace fs = std::filesystem;

namespace {

// A field name must be usable as an HDF5 link name and must not shadow the datasets the writer adds.
void checkFieldName(const std::string& name) {
    if (!isPlainDatasetName(name))
        throw InvalidArgument("SnapshotWriter::write: field name '" + name +
                              "' cannot be a dataset name (no '/', not '.', not 'id', no 'xdmf_' prefix)");
}

} // namespace

std::string snapshotGroupName(std::size_t index) {
    std::array<char, 32> digits{};
    std::snprintf(digits.data(), digits.size(), "%06zu", index);
    return std::string(kSnapshotsGroup) + "/" + digits.data();
}

// ---- writer --------------------------------------------------------------------------------------------------------

namespace {

void closeFile(FileHandle& file, const fs::path& shownAs) {
    if (H5Fclose(file.release()) < 0) fail(shownAs, "cannot close the file after writing it (disk full?)");
}

// Creates `target` whole through a temporary renamed over it (io/atomic_file.hpp): fill(root) writes the content.
template <class Fill>
void createAtomically(const fs::path& target, bool durable, Fill&& fill) {
    writeAtomically(
        target,
        [&](const fs::path& tmp) {
            FileHandle file = createRunFile(tmp, target);
            fill(file.get());
            closeFile(file, target);
        },
        durable);
}

// Changes `target` through a copy of it renamed over it: change(root) modifies the copy.
template <class Change>
void modifyAtomically(const fs::path& target, bool durable, Change&& change) {
    writeAtomically(
        target,
        [&](const fs::path& tmp) {
            std::error_code ec;
            fs::copy_file(target, tmp, fs::copy_options::overwrite_existing, ec);
            if (ec)
                throw Error("snapshot file '" + target.string() + "': cannot copy it to the temporary '" +
                            tmp.string() + "': " + ec.message());
            FileHandle file(checkId(H5Fopen(tmp.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), target,
                                    "cannot open the temporary copy '" + tmp.string() + "'"));
            change(file.get());
            closeFile(file, target);
        },
        durable);
}

void createExternalLink(hid_t file, const std::string& link, const std::string& targetFile,
                        const std::string& targetObject, const fs::path& shownAs) {
    checkOk(H5Lcreate_external(targetFile.c_str(), targetObject.c_str(), file, link.c_str(), H5P_DEFAULT, H5P_DEFAULT),
            shownAs, "cannot create the link '" + link + "' to '" + targetFile + ":" + targetObject + "'");
}

void checkUsableDirectory(const fs::path& dir, const fs::path& h5) {
    std::error_code ec;
    if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
        throw Error("snapshot file '" + h5.string() + "': '" + dir.string() +
                    "' (where its snapshots go) exists and is not a directory: remove or rename it");
}

// Removes everything in the snapshot directory `dir` (creating it if needed): the files of an earlier run, and any
// temporary a killed writer left there.
void emptyDirectory(const fs::path& dir, const fs::path& h5) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec)
        throw Error("snapshot file '" + h5.string() + "': cannot create the snapshot directory '" + dir.string() +
                    "': " + ec.message());
    std::vector<fs::path> old;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        old.push_back(it->path());
    if (ec)
        throw Error("snapshot file '" + h5.string() + "': cannot list the snapshot directory '" + dir.string() +
                    "': " + ec.message());
    for (const fs::path& path : old) {
        fs::remove_all(path, ec);
        if (ec)
            throw Error("snapshot file '" + h5.string() + "': cannot remove '" + path.string() +
                        "' of an earlier run: " + ec.message());
    }
}

} // namespace

// ---- what the files hold: one process's rows, or a rank's block of them (io/snapshot_content.hpp) -------------------

namespace io_detail {

FileHandle createRunFile(const fs::path& path, const fs::path& shownAs, hid_t fileAccess) {
    const std::string what = "cannot create the file";
    PlistHandle fcpl(checkId(H5Pcreate(H5P_FILE_CREATE), shownAs, what));
    checkOk(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), shownAs, what);
    checkOk(H5Pset_attr_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), shownAs, what);
    return FileHandle(checkId(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), fileAccess), shownAs, what));
}

template <int Dim, class Real>
SnapshotRecord snapshotRecord(const Particles<Dim, Real>& p, std::size_t index, std::size_t count, double time,
                              std::int64_t step, std::span<const std::string> fields) {
    SnapshotRecord rec{snapshotGroupName(index), snapshotFileName(index), time, step, count, {}, {}};
    rec.fields.push_back({std::string(field::position), FieldKind::Vector});
    auto add = [&](const std::string& name) {
        if (name == field::position || name == kIdDataset) return;
        if (!p.hasField(name)) {
            std::string live;
            for (const auto& l : p.fieldNames())
                live += (live.empty() ? "" : ", ") + l;
            throw InvalidArgument("SnapshotWriter::write: field '" + name + "' is not live (live fields: " + live +
                                  ")");
        }
        checkFieldName(name);
        if (std::ranges::none_of(rec.fields, [&](const FieldRecord& r) { return r.name == name; }))
            rec.fields.push_back({name, p.kind(name)});
    };
    if (fields.empty())
        for (const std::string& name : p.fieldNames())
            add(name);
    else
        for (const std::string& name : fields)
            add(name);
    return rec;
}

template <int Dim, class Real>
void writeSnapshotContent(hid_t root, const Particles<Dim, Real>& rows, const SnapshotRecord& rec,
                          const RowBlock& block, const fs::path& f) {
    writeNumberAttribute(root, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rec.time, f);
    writeNumberAttribute(root, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, rec.step, f);
    const std::size_t n = rows.size();
    std::vector<Real> buffer; // particle-major copy of a vector or tensor field
    for (const FieldRecord& field : rec.fields) {
        const int nc = componentCount(field.kind, Dim);
        std::vector<hsize_t> shape;
        if (field.kind != FieldKind::Scalar) shape.push_back(Dim);
        if (field.kind == FieldKind::Tensor) shape.push_back(Dim);
        const Real* data = rows.data(field.name, 0);
        if (nc > 1) {
            buffer.resize(n * static_cast<std::size_t>(nc));
            for (int c = 0; c < nc; ++c) {
                const Real* src = rows.data(field.name, c);
                const std::size_t stride = static_cast<std::size_t>(nc);
                const std::size_t offset = static_cast<std::size_t>(c);
                for (std::size_t i = 0; i < n; ++i)
                    buffer[i * stride + offset] = src[i];
            }
            data = buffer.data();
        }
        writeRows(root, "", field.name, fileType<Real>(), nativeType<Real>(), shape, data, block, f);
    }
    writeRows(root, "", kIdDataset, H5T_STD_I64LE, H5T_NATIVE_INT64, {}, rows.ids().data(), block, f);
    if constexpr (Dim < 3) {
        buffer.assign(n * 3, Real(0));
        const auto x = rows.positions();
        for (int d = 0; d < Dim; ++d)
            for (std::size_t i = 0; i < n; ++i)
                buffer[i * 3 + static_cast<std::size_t>(d)] = x[d][i];
        const std::array<hsize_t, 1> xyz{3};
        writeRows(root, "", kXyzDataset, fileType<Real>(), nativeType<Real>(), xyz, buffer.data(), block, f);
    }
}

void writeConnectivityContent(hid_t root, const RowBlock& block, const fs::path& f) {
    std::vector<std::int64_t> vertices(static_cast<std::size_t>(block.count));
    for (std::size_t i = 0; i < vertices.size(); ++i)
        vertices[i] = static_cast<std::int64_t>(block.first + i);
    writeRows(root, "", polyvertexName(static_cast<std::size_t>(block.total)), H5T_STD_I64LE, H5T_NATIVE_INT64, {},
              vertices.data(), block, f);
}

#define SPH_SNAPSHOT_CONTENT(D, R)                                                                                     \
    template SnapshotRecord snapshotRecord<D, R>(const Particles<D, R>&, std::size_t, std::size_t, double,             \
                                                 std::int64_t, std::span<const std::string>);                          \
    template void writeSnapshotContent<D, R>(hid_t, const Particles<D, R>&, const SnapshotRecord&, const RowBlock&,    \
                                             const fs::path&);
SPH_SNAPSHOT_CONTENT(1, float)
SPH_SNAPSHOT_CONTENT(2, float)
SPH_SNAPSHOT_CONTENT(3, float)
SPH_SNAPSHOT_CONTENT(1, double)
SPH_SNAPSHOT_CONTENT(2, double)
SPH_SNAPSHOT_CONTENT(3, double)
#undef SPH_SNAPSHOT_CONTENT

} // namespace io_detail

template <int Dim, class Real>
struct SnapshotWriter<Dim, Real>::State {
    fs::path h5;
    fs::path xmf;
    fs::path dir;        // <h5 without extension>.snapshots: one file per snapshot
    std::string dirName; // dir's name: how the run file's links and the .xmf name it (relative)
    std::vector<SnapshotRecord> snapshots;
    std::vector<std::size_t> connectivity; // particle counts whose polyvertex file exists
    bool durable = true;                   // fsync every file before renaming it into place (atomic = true)

    void writeXdmf() const { replaceFile(xmf, xdmfText(dirName, Dim, sizeof(Real), snapshots)); }

    // Links snapshot rec (its file, and for a new count the connectivity's, written whole) from the run file, then
    // names it in the .xmf.
    void list(SnapshotRecord rec) {
        const bool newCount = std::ranges::find(connectivity, rec.n) == connectivity.end();
        const fs::path file = dir / rec.file;
        // A copy of the small run file with the new links, renamed over it. A kill before the rename leaves the
        // snapshot's file unlisted (a new writer removes it); a failure removes it.
        try {
            modifyAtomically(h5, durable, [&](hid_t root) {
                createExternalLink(root, rec.group, dirName + "/" + rec.file, "/", h5);
                if (newCount) {
                    const std::string name = polyvertexName(rec.n);
                    createExternalLink(root, std::string(kXdmfGroup) + "/" + name, dirName + "/" + name + ".h5",
                                       "/" + name, h5);
                }
            });
        } catch (...) {
            std::error_code ec;
            fs::remove(file, ec);
            throw;
        }
        if (newCount) connectivity.push_back(rec.n);
        snapshots.push_back(std::move(rec));
        writeXdmf();
    }
};

template <int Dim, class Real>
SnapshotWriter<Dim, Real>::SnapshotWriter(std::filesystem::path h5file, RunInfo info, bool atomic)
    : state_(std::make_unique<State>()) {
    State& s = *state_;
    s.durable = atomic;
    if (h5file.filename().empty() || h5file.extension() == ".xmf" || h5file.extension() == ".snapshots")
        throw InvalidArgument("SnapshotWriter: '" + h5file.string() +
                              "' is not a usable HDF5 file name (needs a file name, not ending in .xmf or .snapshots)");
    std::vector<std::string> extraNames;
    for (const auto& [name, value] : info.extra)
        extraNames.push_back(name);
    for (const auto& [name, value] : info.extraNumbers)
        extraNames.push_back(name);
    for (std::size_t i = 0; i < extraNames.size(); ++i) {
        const std::string& name = extraNames[i];
        if (name.empty() || std::ranges::find(kReservedRootAttributes, name) != kReservedRootAttributes.end() ||
            std::find(extraNames.begin(), extraNames.begin() + static_cast<std::ptrdiff_t>(i), name) !=
                extraNames.begin() + static_cast<std::ptrdiff_t>(i))
            throw InvalidArgument("SnapshotWriter: extra attribute name '" + name +
                                  "' is empty, duplicated or reserved (scene, kernel, dimension, sph_version)");
    }

    s.h5 = std::move(h5file);
    s.xmf = s.h5;
    s.xmf.replace_extension(".xmf");
    s.dir = s.h5;
    s.dir.replace_extension(".snapshots");
    s.dirName = s.dir.filename().string();
    if (const fs::path dir = s.h5.parent_path(); !dir.empty()) {
        std::error_code ec;
        fs::create_directories(dir, ec);
        if (ec)
            throw Error("snapshot file '" + s.h5.string() + "': cannot create directory '" + dir.string() +
                        "': " + ec.message());
    }

    checkUsableDirectory(s.dir, s.h5);

    silenceHdf5();
    const fs::path& f = s.h5;
    // Created under a temporary name: an existing file of that name stays whole until the new one replaces it. Then
    // the .xmf, and only then are the old snapshot files removed, so a kill in between leaves no link dangling.
    createAtomically(f, s.durable, [&](hid_t root) {
        writeStringAttribute(root, "scene", info.scene, f);
        writeStringAttribute(root, "kernel", info.kernel, f);
        writeNumberAttribute(root, "dimension", H5T_STD_I32LE, H5T_NATIVE_INT, Dim, f);
        writeStringAttribute(root, "sph_version", kSphVersion, f);
        for (const auto& [name, value] : info.extra)
            writeStringAttribute(root, name, value, f);
        for (const auto& [name, value] : info.extraNumbers)
            writeNumberAttribute(root, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, value, f);
        for (const char* group : {kSnapshotsGroup, kXdmfGroup}) {
            GroupHandle created(checkId(H5Gcreate2(root, group, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), f,
                                        std::string("cannot create group '") + group + "'"));
        }
    });
    s.writeXdmf();
    emptyDirectory(s.dir, f);
    if (s.durable) syncPath(s.dir.parent_path().empty() ? fs::path(".") : s.dir.parent_path());
}

template <int Dim, class Real>
SnapshotWriter<Dim, Real>::~SnapshotWriter() = default;
template <int Dim, class Real>
SnapshotWriter<Dim, Real>::SnapshotWriter(SnapshotWriter&&) noexcept = default;
template <int Dim, class Real>
SnapshotWriter<Dim, Real>& SnapshotWriter<Dim, Real>::operator=(SnapshotWriter&&) noexcept = default;

template <int Dim, class Real>
void SnapshotWriter<Dim, Real>::write(const Particles<Dim, Real>& p, double time, std::int64_t step,
                                      std::span<const std::string> fields) {
    if (!state_) throw InvalidArgument("SnapshotWriter::write: the writer was moved from");
    State& s = *state_;

    // Choose and check the fields before touching the file, so a bad request writes nothing.
    SnapshotRecord rec = snapshotRecord(p, s.snapshots.size(), p.size(), time, step, fields);

    silenceHdf5();
    // 1. The snapshot's own file (and its connectivity's, for a new particle count), each whole or not at all.
    const RowBlock all = RowBlock::whole(p.size());
    if (!hasConnectivity(p.size()))
        createAtomically(connectivityFile(p.size()), s.durable,
                         [&](hid_t root) { writeConnectivityContent(root, all, connectivityFile(p.size())); });
    const fs::path file = s.dir / rec.file;
    createAtomically(file, s.durable, [&](hid_t root) { writeSnapshotContent(root, p, rec, all, file); });
    // 2. The run file lists it, 3. the .xmf names it.
    s.list(std::move(rec));
}

template <int Dim, class Real>
void SnapshotWriter<Dim, Real>::appendWritten(const io_detail::SnapshotRecord& rec) {
    if (!state_) throw InvalidArgument("SnapshotWriter::appendWritten: the writer was moved from");
    if (rec.file != snapshotFileName(state_->snapshots.size()))
        throw InvalidArgument("SnapshotWriter::appendWritten: '" + rec.file + "' is not the next snapshot's file");
    silenceHdf5();
    state_->list(rec);
}

template <int Dim, class Real>
std::filesystem::path SnapshotWriter<Dim, Real>::snapshotFile(std::size_t index) const {
    return state_->dir / snapshotFileName(index);
}

template <int Dim, class Real>
std::filesystem::path SnapshotWriter<Dim, Real>::connectivityFile(std::size_t count) const {
    return state_->dir / (polyvertexName(count) + ".h5");
}

template <int Dim, class Real>
bool SnapshotWriter<Dim, Real>::hasConnectivity(std::size_t count) const {
    return std::ranges::find(state_->connectivity, count) != state_->connectivity.end();
}

template <int Dim, class Real>
void SnapshotWriter<Dim, Real>::writeProfile(std::string_view group,
                                             const std::vector<std::pair<std::string, std::vector<double>>>& columns) {
    if (!state_) throw InvalidArgument("SnapshotWriter::writeProfile: the writer was moved from");
    State& s = *state_;
    if (s.snapshots.empty())
        throw InvalidArgument(
            "SnapshotWriter::writeProfile: no snapshot written yet (a profile goes into the last one)");
    SnapshotRecord& rec = s.snapshots.back();
    const std::string name(group);
    if (std::ranges::find(rec.profiles, name) != rec.profiles.end())
        throw InvalidArgument("SnapshotWriter::writeProfile: '" + rec.group + "/" + name + "' exists already");
    if (!isPlainDatasetName(name) || name == field::position ||
        std::ranges::any_of(rec.fields, [&](const FieldRecord& f) { return f.name == name; }))
        throw InvalidArgument("SnapshotWriter::writeProfile: group name '" + name +
                              "' is not usable (no '/', not '.', not 'id', no 'xdmf_' prefix, not a field of " +
                              rec.group + ")");
    for (std::size_t c = 0; c < columns.size(); ++c) {
        const std::string& col = columns[c].first;
        if (!isPlainDatasetName(col))
            throw InvalidArgument("SnapshotWriter::writeProfile: column name '" + col +
                                  "' cannot be a dataset name (no '/', not '.', not 'id', no 'xdmf_' prefix)");
        for (std::size_t o = 0; o < c; ++o)
            if (columns[o].first == col)
                throw InvalidArgument("SnapshotWriter::writeProfile: column '" + col + "' given twice");
        if (columns[c].second.size() != columns[0].second.size())
            throw InvalidArgument("SnapshotWriter::writeProfile: column '" + col + "' has " +
                                  std::to_string(columns[c].second.size()) + " values, column '" + columns[0].first +
                                  "' has " + std::to_string(columns[0].second.size()));
    }
    silenceHdf5();
    // The last snapshot's file is replaced by a modified copy of it (O(one snapshot), whatever the run's length).
    const fs::path f = s.dir / rec.file;
    const std::string path = "/" + name;
    modifyAtomically(f, s.durable, [&](hid_t root) {
        const htri_t exists = H5Lexists(root, name.c_str(), H5P_DEFAULT);
        checkOk(static_cast<herr_t>(exists), f, "cannot look up '" + path + "'");
        if (exists > 0)
            throw InvalidArgument("SnapshotWriter::writeProfile: '" + rec.group + "/" + name + "' exists already");
        const std::string what = "cannot create group '" + path + "'";
        PlistHandle gcpl(checkId(H5Pcreate(H5P_GROUP_CREATE), f, what));
        checkOk(H5Pset_link_creation_order(gcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), f, what);
        GroupHandle g(checkId(H5Gcreate2(root, name.c_str(), H5P_DEFAULT, gcpl.get(), H5P_DEFAULT), f, what));
        for (const auto& [col, values] : columns) {
            const std::array<hsize_t, 1> dims{static_cast<hsize_t>(values.size())};
            writeDataset(g.get(), path, col, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, dims, values.data(), f);
        }
    });
    rec.profiles.push_back(name);
}

template <int Dim, class Real>
void SnapshotWriter<Dim, Real>::writeSnapshotAttribute(std::string_view name, std::int64_t value) {
    if (!state_) throw InvalidArgument("SnapshotWriter::writeSnapshotAttribute: the writer was moved from");
    State& s = *state_;
    if (s.snapshots.empty()) throw InvalidArgument("SnapshotWriter::writeSnapshotAttribute: no snapshot written yet");
    const std::string attr(name);
    if (attr.empty() || attr == "time" || attr == "step")
        throw InvalidArgument("SnapshotWriter::writeSnapshotAttribute: attribute name '" + attr +
                              "' is empty or reserved (time, step)");
    silenceHdf5();
    const fs::path f = s.dir / s.snapshots.back().file;
    modifyAtomically(f, s.durable, [&](hid_t root) {
        const htri_t exists = H5Aexists(root, attr.c_str());
        checkOk(static_cast<herr_t>(exists), f, "cannot look up attribute '" + attr + "'");
        if (exists > 0) checkOk(H5Adelete(root, attr.c_str()), f, "cannot replace attribute '" + attr + "'");
        writeNumberAttribute(root, attr, H5T_STD_I64LE, H5T_NATIVE_INT64, value, f);
    });
}

template <int Dim, class Real>
std::size_t SnapshotWriter<Dim, Real>::snapshotCount() const {
    return state_ ? state_->snapshots.size() : 0;
}

template <int Dim, class Real>
const std::filesystem::path& SnapshotWriter<Dim, Real>::path() const {
    return state_->h5;
}

template <int Dim, class Real>
std::filesystem::path SnapshotWriter<Dim, Real>::xdmfPath() const {
    return state_->xmf;
}

template <int Dim, class Real>
std::filesystem::path SnapshotWriter<Dim, Real>::snapshotDirectory() const {
    return state_->dir;
}

// Explicit instantiations: Dim 1, 2, 3 x float, double.
template class SnapshotWriter<1, float>;
template class SnapshotWriter<2, float>;
template class SnapshotWriter<3, float>;
template class SnapshotWriter<1, double>;
template class SnapshotWriter<2, double>;
template class SnapshotWriter<3, double>;

} // namespace sph
