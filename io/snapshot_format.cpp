/// @file
/// @brief The layout of the run files and the HDF5 helpers their writer and reader share (io/snapshot_format.hpp).
#include "io/snapshot_format.hpp"

#include <algorithm>
#include <cstdio>
#include <vector>

#include "core/error.hpp"

namespace sph::io_detail {

namespace fs = std::filesystem;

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

void writeRows(hid_t group, const std::string& groupName, const std::string& name, hid_t fileType, hid_t memType,
               std::span<const hsize_t> rowShape, const void* data, const RowBlock& block, const fs::path& file) {
    const std::string what = "cannot write dataset '" + groupName + "/" + name + "'";
    std::vector<hsize_t> dims{block.total}, start{block.first}, count{block.count};
    for (hsize_t d : rowShape)
        dims.push_back(d), start.push_back(0), count.push_back(d);
    const int rank = static_cast<int>(dims.size());
    SpaceHandle fileSpace(checkId(H5Screate_simple(rank, dims.data(), nullptr), file, what));
    DatasetHandle set(checkId(
        H5Dcreate2(group, name.c_str(), fileType, fileSpace.get(), H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), file, what));
    if (block.total == 0) return;
    // A block of no rows still takes part in a collective write: empty selections in both spaces.
    std::vector<hsize_t> memDims = count;
    memDims[0] = std::max<hsize_t>(block.count, 1);
    SpaceHandle memSpace(checkId(H5Screate_simple(rank, memDims.data(), nullptr), file, what));
    if (block.count == 0) {
        checkOk(H5Sselect_none(fileSpace.get()), file, what);
        checkOk(H5Sselect_none(memSpace.get()), file, what);
    } else {
        checkOk(H5Sselect_hyperslab(fileSpace.get(), H5S_SELECT_SET, start.data(), nullptr, count.data(), nullptr),
                file, what);
    }
    const double none = 0; // HDF5 wants a buffer even when it reads nothing from it
    checkOk(H5Dwrite(set.get(), memType, memSpace.get(), fileSpace.get(), block.transfer, data ? data : &none), file,
            what);
}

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

bool isPlainDatasetName(const std::string& name) {
    return !(name.empty() || name == "." || name.find('/') != std::string::npos || name == kIdDataset ||
             name.starts_with("xdmf_"));
}

std::string polyvertexName(std::size_t n) {
    return "polyvertex_" + std::to_string(n);
}

std::string snapshotFileName(std::size_t index) {
    std::array<char, 32> digits{};
    std::snprintf(digits.data(), digits.size(), "%06zu.h5", index);
    return digits.data();
}

} // namespace sph::io_detail
