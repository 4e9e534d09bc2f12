/// @file
/// @brief HDF5 + XDMF snapshot output; the layout is documented in io/snapshot_writer.hpp.
#include "io/snapshot_writer.hpp"

#include <hdf5.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <system_error>
#include <type_traits>

#include "core/text.hpp"
#include "io/atomic_file.hpp"
#include "io/hdf5_detail.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

#ifdef SPH_VERSION
constexpr const char* kSphVersion = SPH_VERSION;
#else
constexpr const char* kSphVersion = "unknown";
#endif

constexpr const char* kSnapshotsGroup = "/snapshots";
constexpr const char* kXdmfGroup = "/xdmf";
constexpr const char* kXyzDataset = "xdmf_xyz";
constexpr const char* kIdDataset = "id";
constexpr std::array<std::string_view, 4> kReservedRootAttributes = {"scene", "kernel", "dimension", "sph_version"};

// The library never prints: switch HDF5's automatic error printing off. The setting is per thread in a thread-safe
// HDF5 build (Debian's is), so every entry point calls this.
void silenceHdf5() {
    H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
}

// The most specific description on HDF5's error stack (e.g. "unable to open file: name = ..., errno = 2, ...").
using io_detail::hdf5Detail;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
    std::string msg = "snapshot file '" + file.string() + "': " + what;
    if (const std::string detail = hdf5Detail(); !detail.empty()) msg += " (HDF5: " + detail + ")";
    throw Error(msg);
}

hid_t checkId(hid_t id, const fs::path& file, const std::string& what) {
    if (id < 0) fail(file, what);
    return id;
}

void checkOk(herr_t status, const fs::path& file, const std::string& what) {
    if (status < 0) fail(file, what);
}

/// Owns one HDF5 identifier and closes it with Close.
template <herr_t (*Close)(hid_t)>
class Handle {
public:
    Handle() = default;
    explicit Handle(hid_t id) : id_(id) {}
    Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, H5I_INVALID_HID)) {}
    Handle& operator=(Handle&& o) noexcept {
        if (this != &o) {
            reset();
            id_ = std::exchange(o.id_, H5I_INVALID_HID);
        }
        return *this;
    }
    Handle(const Handle&) = delete;
    Handle& operator=(const Handle&) = delete;
    ~Handle() { reset(); }

    hid_t get() const { return id_; }
    hid_t release() { return std::exchange(id_, H5I_INVALID_HID); }
    void reset() {
        if (id_ >= 0) Close(id_);
        id_ = H5I_INVALID_HID;
    }

private:
    hid_t id_ = H5I_INVALID_HID;
};

using FileHandle = Handle<H5Fclose>;
using GroupHandle = Handle<H5Gclose>;
using DatasetHandle = Handle<H5Dclose>;
using SpaceHandle = Handle<H5Sclose>;
using TypeHandle = Handle<H5Tclose>;
using AttrHandle = Handle<H5Aclose>;
using PlistHandle = Handle<H5Pclose>;
using ObjectHandle = Handle<H5Oclose>;

template <class Real>
hid_t memoryRealType() {
    static_assert(std::is_same_v<Real, float> || std::is_same_v<Real, double>, "Real must be float or double");
    if constexpr (std::is_same_v<Real, float>)
        return H5T_NATIVE_FLOAT;
    else
        return H5T_NATIVE_DOUBLE;
}

template <class Real>
hid_t fileRealType() {
    if constexpr (std::is_same_v<Real, float>)
        return H5T_IEEE_F32LE;
    else
        return H5T_IEEE_F64LE;
}

// ---- attributes ------------------------------------------------------------------------------------------------

TypeHandle utf8StringType(const fs::path& file) {
    TypeHandle t(checkId(H5Tcopy(H5T_C_S1), file, "cannot create a string type"));
    checkOk(H5Tset_size(t.get(), H5T_VARIABLE), file, "cannot create a string type");
    checkOk(H5Tset_cset(t.get(), H5T_CSET_UTF8), file, "cannot create a string type");
    return t;
}

void writeStringAttribute(hid_t obj, const std::string& name, const std::string& value, const fs::path& file) {
    const std::string what = "cannot write string attribute '" + name + "'";
    TypeHandle type = utf8StringType(file);
    SpaceHandle space(checkId(H5Screate(H5S_SCALAR), file, what));
    AttrHandle attr(
        checkId(H5Acreate2(obj, name.c_str(), type.get(), space.get(), H5P_DEFAULT, H5P_DEFAULT), file, what));
    const char* text = value.c_str();
    checkOk(H5Awrite(attr.get(), type.get(), &text), file, what);
}

template <class T>
void writeNumberAttribute(hid_t obj, const std::string& name, hid_t fileType, hid_t memType, T value,
                          const fs::path& file) {
    const std::string what = "cannot write attribute '" + name + "'";
    SpaceHandle space(checkId(H5Screate(H5S_SCALAR), file, what));
    AttrHandle attr(
        checkId(H5Acreate2(obj, name.c_str(), fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT), file, what));
    checkOk(H5Awrite(attr.get(), memType, &value), file, what);
}

std::string readStringAttribute(hid_t attr, const std::string& name, const fs::path& file) {
    const std::string what = "cannot read string attribute '" + name + "'";
    TypeHandle fileType(checkId(H5Aget_type(attr), file, what));
    if (H5Tget_class(fileType.get()) != H5T_STRING) fail(file, "attribute '" + name + "' is not a string");
    const htri_t variable = H5Tis_variable_str(fileType.get());
    checkOk(static_cast<herr_t>(variable), file, what);
    TypeHandle memType(checkId(H5Tcopy(H5T_C_S1), file, what));
    checkOk(H5Tset_cset(memType.get(), H5Tget_cset(fileType.get())), file, what);
    if (variable > 0) {
        checkOk(H5Tset_size(memType.get(), H5T_VARIABLE), file, what);
        char* text = nullptr;
        checkOk(H5Aread(attr, memType.get(), &text), file, what);
        std::string value = text != nullptr ? text : "";
        H5free_memory(text);
        return value;
    }
    const std::size_t size = H5Tget_size(fileType.get());
    checkOk(H5Tset_size(memType.get(), size + 1), file, what); // room for the terminator the conversion adds
    std::string value(size + 1, '\0');
    checkOk(H5Aread(attr, memType.get(), value.data()), file, what);
    value.resize(value.find('\0'));
    if (H5Tget_strpad(fileType.get()) == H5T_STR_SPACEPAD) {
        const std::size_t last = value.find_last_not_of(' ');
        value.resize(last == std::string::npos ? 0 : last + 1);
    }
    return value;
}

template <class T>
T readNumberAttribute(hid_t obj, const std::string& name, hid_t memType, const fs::path& file) {
    const std::string what = "cannot read attribute '" + name + "'";
    AttrHandle attr(checkId(H5Aopen(obj, name.c_str(), H5P_DEFAULT), file, what));
    T value{};
    checkOk(H5Aread(attr.get(), memType, &value), file, what);
    return value;
}

// ---- datasets ----------------------------------------------------------------------------------------------------

void writeDataset(hid_t group, const std::string& groupName, const std::string& name, hid_t fileType, hid_t memType,
                  std::span<const hsize_t> dims, const void* data, const fs::path& file) {
    const std::string what = "cannot write dataset '" + groupName + "/" + name + "'";
    SpaceHandle space(checkId(H5Screate_simple(static_cast<int>(dims.size()), dims.data(), nullptr), file, what));
    DatasetHandle set(checkId(
        H5Dcreate2(group, name.c_str(), fileType, space.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file, what));
    hsize_t count = 1;
    for (hsize_t d : dims)
        count *= d;
    if (count > 0) checkOk(H5Dwrite(set.get(), memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, data), file, what);
}

// Opens snapshot group `groupName` of the run file: an external link to the root of its snapshot file, which HDF5
// looks for beside the run file. A failure names that file (missing, unreadable, or a write that was cut off).
GroupHandle openSnapshotGroup(hid_t fileId, const std::string& groupName, const fs::path& file) {
    const hid_t group = H5Gopen2(fileId, groupName.c_str(), H5P_DEFAULT);
    if (group >= 0) return GroupHandle(group);
    std::string msg = "snapshot file '" + file.string() + "': cannot open '" + groupName + "'";
    const std::string detail = hdf5Detail(); // before the calls below clear the error stack
    H5L_info_t info{};
    if (H5Lget_info(fileId, groupName.c_str(), &info, H5P_DEFAULT) >= 0 && info.type == H5L_TYPE_EXTERNAL) {
        std::vector<char> value(info.u.val_size);
        const char* target = nullptr;
        const char* object = nullptr;
        unsigned flags = 0;
        if (H5Lget_val(fileId, groupName.c_str(), value.data(), value.size(), H5P_DEFAULT) >= 0 &&
            H5Lunpack_elink_val(value.data(), value.size(), &flags, &target, &object) >= 0)
            msg += ", a link to '" + (file.parent_path() / target).string() + "': is that file there and readable?";
    }
    if (!detail.empty()) msg += " (HDF5: " + detail + ")";
    throw Error(msg);
}

FileHandle openForReading(const fs::path& file) {
    silenceHdf5();
    return FileHandle(checkId(H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), file, "cannot open for reading"));
}

std::size_t countSnapshots(hid_t fileId, const fs::path& file) {
    GroupHandle group(checkId(H5Gopen2(fileId, kSnapshotsGroup, H5P_DEFAULT), file,
                              std::string("has no '") + kSnapshotsGroup + "' group (not a snapshot file?)"));
    H5G_info_t info{};
    checkOk(H5Gget_info(group.get(), &info), file, std::string("cannot list '") + kSnapshotsGroup + "'");
    return static_cast<std::size_t>(info.nlinks);
}

// Link names of a group, in creation order where tracked, else in name order.
std::vector<std::string> linkNames(hid_t group, const std::string& groupName, const fs::path& file) {
    H5G_info_t info{};
    checkOk(H5Gget_info(group, &info), file, "cannot list '" + groupName + "'");
    const H5_index_t index =
        H5Lget_name_by_idx(group, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, 0, nullptr, 0, H5P_DEFAULT) >= 0 ||
                info.nlinks == 0
            ? H5_INDEX_CRT_ORDER
            : H5_INDEX_NAME;
    std::vector<std::string> names;
    for (hsize_t i = 0; i < info.nlinks; ++i) {
        const std::string what = "cannot list '" + groupName + "'";
        const ssize_t length = H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, nullptr, 0, H5P_DEFAULT);
        checkOk(length < 0 ? -1 : 0, file, what);
        std::string name(static_cast<std::size_t>(length) + 1, '\0');
        checkOk(H5Lget_name_by_idx(group, ".", index, H5_ITER_INC, i, name.data(), name.size(), H5P_DEFAULT) < 0 ? -1
                                                                                                                 : 0,
                file, what);
        name.resize(static_cast<std::size_t>(length));
        names.push_back(std::move(name));
    }
    return names;
}

// ---- XDMF ----------------------------------------------------------------------------------------------------------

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

std::string xmlEscape(std::string_view text) {
    std::string out;
    out.reserve(text.size());
    for (char c : text) {
        switch (c) {
        case '&':
            out += "&amp;";
            break;
        case '<':
            out += "&lt;";
            break;
        case '>':
            out += "&gt;";
            break;
        case '"':
            out += "&quot;";
            break;
        case '\'':
            out += "&apos;";
            break;
        default:
            out += c;
        }
    }
    return out;
}

// The connectivity of n particles: its dataset name, in its own file and (as a link) under /xdmf of the run file.
std::string polyvertexName(std::size_t n) {
    return "polyvertex_" + std::to_string(n);
}

// The file of snapshot `index` inside the snapshot directory: 6-digit zero-padded like its group name.
std::string snapshotFileName(std::size_t index) {
    std::array<char, 32> digits{};
    std::snprintf(digits.data(), digits.size(), "%06zu.h5", index);
    return digits.data();
}

// `dir` is the snapshot directory's name, relative to the .xmf (which lies beside the run file).
std::string xdmfText(const std::string& dir, int dim, int realBytes, const std::vector<SnapshotRecord>& snaps) {
    const std::string realType = "NumberType=\"Float\" Precision=\"" + std::to_string(realBytes) + "\"";
    const std::string intType = "NumberType=\"Int\" Precision=\"8\"";
    auto dataItem = [&](const std::string& indent, const std::string& dims, const std::string& type,
                        const std::string& file, const std::string& dataset) {
        return indent + "<DataItem Dimensions=\"" + dims + "\" " + type + " Format=\"HDF\">" +
               xmlEscape(dir + "/" + file) + ":/" + xmlEscape(dataset) + "</DataItem>\n";
    };

    std::string x;
    x += "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n";
    x += "<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n";
    x += "<Xdmf Version=\"3.0\" xmlns:xi=\"http://www.w3.org/2001/XInclude\">\n";
    x += "  <Domain>\n";
    x += "    <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n";
    for (const SnapshotRecord& s : snaps) {
        const std::string n = std::to_string(s.n);
        const std::string name = s.group.substr(s.group.rfind('/') + 1);
        x += "      <Grid Name=\"" + name + "\" GridType=\"Uniform\">\n";
        x += "        <Time Value=\"" + formatExact(s.time) + "\"/>\n";
        x += "        <Information Name=\"step\" Value=\"" + std::to_string(s.step) + "\"/>\n";
        x += "        <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"" + n + "\" NodesPerElement=\"1\">\n";
        x += dataItem("          ", n, intType, polyvertexName(s.n) + ".h5", polyvertexName(s.n));
        x += "        </Topology>\n";
        x += "        <Geometry GeometryType=\"XYZ\">\n";
        x += dataItem("          ", n + " 3", realType, s.file,
                      dim == 3 ? std::string(field::position) : std::string(kXyzDataset));
        x += "        </Geometry>\n";
        for (const FieldRecord& f : s.fields) {
            if (f.name == field::position) continue; // that is the geometry
            std::string dims = n;
            std::string type = "Scalar";
            if (f.kind == FieldKind::Vector) {
                dims += " " + std::to_string(dim);
                type = dim == 3 ? "Vector" : "Matrix";
            } else if (f.kind == FieldKind::Tensor && dim == 3) {
                dims += " 3 3";
                type = "Tensor";
            } else if (f.kind == FieldKind::Tensor) {
                // Declared flat (N x Dim*Dim) over the N x Dim x Dim dataset: both ParaView readers then see
                // Dim*Dim components per particle (the Xdmf2 reader takes "N Dim Dim" as N*Dim tuples of Dim).
                dims += " " + std::to_string(dim * dim);
                type = "Matrix";
            }
            x += "        <Attribute Name=\"" + xmlEscape(f.name) + "\" AttributeType=\"" + type +
                 "\" Center=\"Node\">\n";
            x += dataItem("          ", dims, realType, s.file, f.name);
            x += "        </Attribute>\n";
        }
        x += "        <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">\n";
        x += dataItem("          ", n, intType, s.file, kIdDataset);
        x += "        </Attribute>\n";
        x += "      </Grid>\n";
    }
    x += "    </Grid>\n";
    x += "  </Domain>\n";
    x += "</Xdmf>\n";
    return x;
}

// Writes the whole file to a temporary beside it and renames it over the old one, so readers never see half a file.
void replaceFile(const fs::path& target, const std::string& text) {
    fs::path tmp = target;
    tmp += ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        out << text;
        out.close();
        if (!out) throw Error("XDMF file '" + target.string() + "': cannot write the temporary '" + tmp.string() + "'");
    }
    std::error_code ec;
    fs::rename(tmp, target, ec);
    if (ec) {
        fs::remove(tmp, ec);
        throw Error("XDMF file '" + target.string() + "': cannot rename '" + tmp.string() +
                    "' over it: " + ec.message());
    }
}

// Usable as an HDF5 link name and not shadowing the datasets the writer adds.
bool isPlainDatasetName(const std::string& name) {
    return !(name.empty() || name == "." || name.find('/') != std::string::npos || name == kIdDataset ||
             name.starts_with("xdmf_"));
}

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

// A new HDF5 file whose root group tracks the creation order of its links (the reader restores the fields in the
// order written) and of its attributes (readRunInfo lists the root attributes in that order).
FileHandle createFile(const fs::path& path, const fs::path& shownAs) {
    const std::string what = "cannot create the file";
    PlistHandle fcpl(checkId(H5Pcreate(H5P_FILE_CREATE), shownAs, what));
    checkOk(H5Pset_link_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), shownAs, what);
    checkOk(H5Pset_attr_creation_order(fcpl.get(), H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED), shownAs, what);
    return FileHandle(checkId(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, fcpl.get(), H5P_DEFAULT), shownAs, what));
}

void closeFile(FileHandle& file, const fs::path& shownAs) {
    if (H5Fclose(file.release()) < 0) fail(shownAs, "cannot close the file after writing it (disk full?)");
}

// Creates `target` whole through a temporary renamed over it (io/atomic_file.hpp): fill(root) writes the content.
template <class Fill>
void createAtomically(const fs::path& target, bool durable, Fill&& fill) {
    writeAtomically(
        target,
        [&](const fs::path& tmp) {
            FileHandle file = createFile(tmp, target);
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

template <int Dim, class Real>
struct SnapshotWriter<Dim, Real>::State {
    fs::path h5;
    fs::path xmf;
    fs::path dir;        // <h5 without extension>.snapshots: one file per snapshot
    std::string dirName; // dir's name: how the run file's links and the .xmf name it (relative)
    std::vector<SnapshotRecord> snapshots;
    std::vector<std::size_t> connectivity; // particle counts whose polyvertex file exists
    std::vector<Real> buffer;              // particle-major copy of a vector/tensor field, reused between fields
    bool durable = true;                   // fsync every file before renaming it into place (atomic = true)

    void writeXdmf() const { replaceFile(xmf, xdmfText(dirName, Dim, sizeof(Real), snapshots)); }

    // The content of one snapshot file: the group attributes and datasets at its root.
    void fillSnapshot(hid_t root, const Particles<Dim, Real>& p, const SnapshotRecord& rec, const fs::path& f) {
        writeNumberAttribute(root, "time", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, rec.time, f);
        writeNumberAttribute(root, "step", H5T_STD_I64LE, H5T_NATIVE_INT64, rec.step, f);
        const std::size_t n = p.size();
        const hsize_t hn = static_cast<hsize_t>(n);
        for (const FieldRecord& field : rec.fields) {
            const int nc = componentCount(field.kind, Dim);
            std::vector<hsize_t> dims{hn};
            if (field.kind != FieldKind::Scalar) dims.push_back(Dim);
            if (field.kind == FieldKind::Tensor) dims.push_back(Dim);
            const Real* data = p.data(field.name, 0);
            if (nc > 1) {
                buffer.resize(n * static_cast<std::size_t>(nc));
                for (int c = 0; c < nc; ++c) {
                    const Real* src = p.data(field.name, c);
                    const std::size_t stride = static_cast<std::size_t>(nc);
                    const std::size_t offset = static_cast<std::size_t>(c);
                    for (std::size_t i = 0; i < n; ++i)
                        buffer[i * stride + offset] = src[i];
                }
                data = buffer.data();
            }
            writeDataset(root, "", field.name, fileRealType<Real>(), memoryRealType<Real>(), dims, data, f);
        }
        const std::array<hsize_t, 1> idDims{hn};
        writeDataset(root, "", kIdDataset, H5T_STD_I64LE, H5T_NATIVE_INT64, idDims, p.ids().data(), f);
        if constexpr (Dim < 3) {
            buffer.assign(n * 3, Real(0));
            const auto x = p.positions();
            for (int d = 0; d < Dim; ++d)
                for (std::size_t i = 0; i < n; ++i)
                    buffer[i * 3 + static_cast<std::size_t>(d)] = x[d][i];
            const std::array<hsize_t, 2> xyzDims{hn, 3};
            writeDataset(root, "", kXyzDataset, fileRealType<Real>(), memoryRealType<Real>(), xyzDims, buffer.data(),
                         f);
        }
        buffer = {}; // a run's snapshots are far apart: do not hold a field's worth of memory between them
    }

    // The polyvertex connectivity 0..n-1 in its own file, written once per distinct particle count.
    void writeConnectivity(std::size_t n) {
        const fs::path f = dir / (polyvertexName(n) + ".h5");
        createAtomically(f, durable, [&](hid_t root) {
            std::vector<std::int64_t> vertices(n);
            for (std::size_t i = 0; i < n; ++i)
                vertices[i] = static_cast<std::int64_t>(i);
            const std::array<hsize_t, 1> dims{static_cast<hsize_t>(n)};
            writeDataset(root, "", polyvertexName(n), H5T_STD_I64LE, H5T_NATIVE_INT64, dims, vertices.data(), f);
        });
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
    const std::size_t index = s.snapshots.size();
    SnapshotRecord rec{snapshotGroupName(index), snapshotFileName(index), time, step, p.size(), {}, {}};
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

    silenceHdf5();
    // 1. The snapshot's own file (and its connectivity's, for a new particle count), each whole or not at all.
    const bool newCount = std::ranges::find(s.connectivity, p.size()) == s.connectivity.end();
    if (newCount) s.writeConnectivity(p.size());
    const fs::path file = s.dir / rec.file;
    createAtomically(file, s.durable, [&](hid_t root) { s.fillSnapshot(root, p, rec, file); });
    // 2. The run file lists it: a copy of that small file with the new links, renamed over it. A kill before the
    // rename leaves the file unlisted (a new writer removes it); a failure removes it.
    try {
        modifyAtomically(s.h5, s.durable, [&](hid_t root) {
            createExternalLink(root, rec.group, s.dirName + "/" + rec.file, "/", s.h5);
            if (newCount) {
                const std::string name = polyvertexName(p.size());
                createExternalLink(root, std::string(kXdmfGroup) + "/" + name, s.dirName + "/" + name + ".h5",
                                   "/" + name, s.h5);
            }
        });
    } catch (...) {
        std::error_code ec;
        fs::remove(file, ec);
        throw;
    }
    if (newCount) s.connectivity.push_back(p.size());
    s.snapshots.push_back(std::move(rec));
    // 3. The .xmf names it.
    s.writeXdmf();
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

// ---- reader --------------------------------------------------------------------------------------------------------

std::size_t snapshotCountInFile(const std::filesystem::path& h5file) {
    FileHandle file = openForReading(h5file);
    return countSnapshots(file.get(), h5file);
}

std::vector<std::pair<std::string, std::vector<double>>> readProfile(const std::filesystem::path& h5file,
                                                                     std::size_t index, std::string_view group) {
    FileHandle file = openForReading(h5file);
    const std::size_t count = countSnapshots(file.get(), h5file);
    if (index >= count)
        throw InvalidArgument("readProfile: '" + h5file.string() + "' holds " + std::to_string(count) +
                              " snapshot(s); index " + std::to_string(index) + " asked for");
    const std::string groupName = snapshotGroupName(index);
    const std::string path = groupName + "/" + std::string(group);
    GroupHandle snapshot = openSnapshotGroup(file.get(), groupName, h5file);
    const std::string name(group);
    if (name.empty() || name.find('/') != std::string::npos || name == "." ||
        H5Lexists(snapshot.get(), name.c_str(), H5P_DEFAULT) <= 0)
        throw InvalidArgument("readProfile: '" + h5file.string() + "' has no profile '" + path + "'");
    GroupHandle g(checkId(H5Gopen2(snapshot.get(), name.c_str(), H5P_DEFAULT), h5file, "cannot open '" + path + "'"));
    std::vector<std::pair<std::string, std::vector<double>>> columns;
    for (const std::string& name : linkNames(g.get(), path, h5file)) {
        const std::string what = "cannot read dataset '" + path + "/" + name + "'";
        DatasetHandle set(checkId(H5Dopen2(g.get(), name.c_str(), H5P_DEFAULT), h5file, what));
        SpaceHandle space(checkId(H5Dget_space(set.get()), h5file, what));
        if (H5Sget_simple_extent_ndims(space.get()) != 1)
            throw Error("snapshot file '" + h5file.string() + "': dataset '" + path + "/" + name + "' is not 1-D");
        hsize_t n = 0;
        checkOk(H5Sget_simple_extent_dims(space.get(), &n, nullptr) < 0 ? -1 : 0, h5file, what);
        std::vector<double> values(static_cast<std::size_t>(n));
        if (n > 0)
            checkOk(H5Dread(set.get(), H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), h5file, what);
        columns.emplace_back(name, std::move(values));
    }
    return columns;
}

RunInfo readRunInfo(const std::filesystem::path& h5file, int* dimension, std::string* sphVersion) {
    FileHandle file = openForReading(h5file);
    const hid_t root = file.get();
    std::vector<std::string> names;
    auto collect = [](hid_t, const char* name, const H5A_info_t*, void* data) -> herr_t {
        static_cast<std::vector<std::string>*>(data)->emplace_back(name);
        return 0;
    };
    if (H5Aiterate2(root, H5_INDEX_CRT_ORDER, H5_ITER_INC, nullptr, collect, &names) < 0) {
        names.clear();
        checkOk(H5Aiterate2(root, H5_INDEX_NAME, H5_ITER_INC, nullptr, collect, &names), h5file,
                "cannot list the root attributes");
    }
    RunInfo info;
    for (const std::string& name : names) {
        const std::string what = "cannot read attribute '" + name + "'";
        AttrHandle attr(checkId(H5Aopen(root, name.c_str(), H5P_DEFAULT), h5file, what));
        SpaceHandle space(checkId(H5Aget_space(attr.get()), h5file, what));
        if (H5Sget_simple_extent_npoints(space.get()) != 1) continue; // arrays are not RunInfo material
        TypeHandle type(checkId(H5Aget_type(attr.get()), h5file, what));
        const H5T_class_t cls = H5Tget_class(type.get());
        if (cls == H5T_STRING) {
            std::string value = readStringAttribute(attr.get(), name, h5file);
            if (name == "scene")
                info.scene = std::move(value);
            else if (name == "kernel")
                info.kernel = std::move(value);
            else if (name == "sph_version") {
                if (sphVersion) *sphVersion = std::move(value);
            } else
                info.extra.emplace_back(name, std::move(value));
        } else if (cls == H5T_INTEGER || cls == H5T_FLOAT) {
            double value = 0;
            checkOk(H5Aread(attr.get(), H5T_NATIVE_DOUBLE, &value), h5file, what);
            if (name == "dimension") {
                if (dimension) *dimension = static_cast<int>(value);
            } else
                info.extraNumbers.emplace_back(name, value);
        }
    }
    return info;
}

template <int Dim, class Real>
Particles<Dim, Real> readSnapshot(const std::filesystem::path& h5file, std::size_t index, double* time,
                                  std::int64_t* step) {
    FileHandle file = openForReading(h5file);
    const int dim = readNumberAttribute<int>(file.get(), "dimension", H5T_NATIVE_INT, h5file);
    if (dim != Dim)
        throw InvalidArgument("readSnapshot: '" + h5file.string() + "' holds " + std::to_string(dim) +
                              "-D particles, asked to read them as " + std::to_string(Dim) + "-D");
    const std::size_t count = countSnapshots(file.get(), h5file);
    if (index >= count)
        throw InvalidArgument("readSnapshot: '" + h5file.string() + "' holds " + std::to_string(count) +
                              " snapshot(s); index " + std::to_string(index) + " asked for");
    const std::string groupName = snapshotGroupName(index);
    GroupHandle group = openSnapshotGroup(file.get(), groupName, h5file);
    if (time) *time = readNumberAttribute<double>(group.get(), "time", H5T_NATIVE_DOUBLE, h5file);
    if (step) *step = readNumberAttribute<std::int64_t>(group.get(), "step", H5T_NATIVE_INT64, h5file);

    auto openDataset = [&](const std::string& name, std::vector<hsize_t>& dims) {
        const std::string what = "cannot read dataset '" + groupName + "/" + name + "'";
        DatasetHandle set(checkId(H5Dopen2(group.get(), name.c_str(), H5P_DEFAULT), h5file, what));
        SpaceHandle space(checkId(H5Dget_space(set.get()), h5file, what));
        const int rank = H5Sget_simple_extent_ndims(space.get());
        checkOk(rank < 0 ? -1 : 0, h5file, what);
        dims.assign(static_cast<std::size_t>(rank), 0);
        checkOk(H5Sget_simple_extent_dims(space.get(), dims.data(), nullptr) < 0 ? -1 : 0, h5file, what);
        return set;
    };

    std::vector<hsize_t> dims;
    DatasetHandle ids = openDataset(kIdDataset, dims);
    if (dims.size() != 1)
        throw Error("snapshot file '" + h5file.string() + "': dataset '" + groupName + "/id' is not 1-D");
    const std::size_t n = static_cast<std::size_t>(dims[0]);
    Particles<Dim, Real> p(n);
    if (n > 0)
        checkOk(H5Dread(ids.get(), H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.ids().data()), h5file,
                "cannot read dataset '" + groupName + "/id'");
    ids.reset();

    std::vector<Real> buffer;
    for (const std::string& name : linkNames(group.get(), groupName, h5file)) {
        if (name == kIdDataset || name.starts_with("xdmf_")) continue;
        {
            ObjectHandle obj(checkId(H5Oopen(group.get(), name.c_str(), H5P_DEFAULT), h5file,
                                     "cannot open '" + groupName + "/" + name + "'"));
            if (H5Iget_type(obj.get()) != H5I_DATASET) continue;
        }
        DatasetHandle set = openDataset(name, dims);
        const std::string where = "dataset '" + groupName + "/" + name + "'";
        constexpr hsize_t d = static_cast<hsize_t>(Dim);
        const bool rowsOk = !dims.empty() && dims[0] == static_cast<hsize_t>(n);
        FieldKind kind = FieldKind::Scalar;
        if (rowsOk && dims.size() == 1)
            kind = FieldKind::Scalar;
        else if (rowsOk && dims.size() == 2 && dims[1] == d)
            kind = FieldKind::Vector;
        else if (rowsOk && dims.size() == 3 && dims[1] == d && dims[2] == d)
            kind = FieldKind::Tensor;
        else
            throw Error("snapshot file '" + h5file.string() + "': " + where + " has a shape that is not N, N x " +
                        std::to_string(Dim) + " or N x " + std::to_string(Dim) + " x " + std::to_string(Dim) +
                        " with N = " + std::to_string(n));
        if (name != field::position)
            p.addField(name, kind);
        else if (kind != FieldKind::Vector)
            throw Error("snapshot file '" + h5file.string() + "': " + where + " is not N x " + std::to_string(Dim));
        const std::size_t nc = static_cast<std::size_t>(componentCount(kind, Dim));
        buffer.resize(n * nc);
        if (n > 0)
            checkOk(H5Dread(set.get(), memoryRealType<Real>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), h5file,
                    "cannot read " + where);
        for (std::size_t c = 0; c < nc; ++c) {
            Real* dst = p.data(name, static_cast<int>(c));
            for (std::size_t i = 0; i < n; ++i)
                dst[i] = buffer[i * nc + c];
        }
    }
    return p;
}

// Explicit instantiations: Dim 1, 2, 3 x float, double.
template class SnapshotWriter<1, float>;
template class SnapshotWriter<2, float>;
template class SnapshotWriter<3, float>;
template class SnapshotWriter<1, double>;
template class SnapshotWriter<2, double>;
template class SnapshotWriter<3, double>;
template Particles<1, float> readSnapshot<1, float>(const std::filesystem::path&, std::size_t, double*, std::int64_t*);
template Particles<2, float> readSnapshot<2, float>(const std::filesystem::path&, std::size_t, double*, std::int64_t*);
template Particles<3, float> readSnapshot<3, float>(const std::filesystem::path&, std::size_t, double*, std::int64_t*);
template Particles<1, double> readSnapshot<1, double>(const std::filesystem::path&, std::size_t, double*,
                                                      std::int64_t*);
template Particles<2, double> readSnapshot<2, double>(const std::filesystem::path&, std::size_t, double*,
                                                      std::int64_t*);
template Particles<3, double> readSnapshot<3, double>(const std::filesystem::path&, std::size_t, double*,
                                                      std::int64_t*);

} // namespace sph
