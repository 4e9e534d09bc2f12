/// @file
/// @brief Reading sph's run files (io/snapshot_writer.hpp: readSnapshot, readProfile, readRunInfo,
/// snapshotCountInFile).
#include <hdf5.h>

#include <algorithm>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "io/snapshot_format.hpp"
#include "io/snapshot_writer.hpp"

namespace sph {

using namespace io_detail;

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
            checkOk(H5Dread(set.get(), nativeType<Real>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, buffer.data()), h5file,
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
