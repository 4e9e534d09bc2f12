// The run files as their readers see them: the layout h5py and ParaView open (one HDF5 file per snapshot linked from
// run.h5, the XDMF beside it), the fields and attributes written, what a failed write leaves (the run as it was), and
// the reader's checks. (One file of ~800 lines on purpose: the cases share the fixtures above the first test that
// build a store, write a run and read its XDMF and datasets back.)
#include <gtest/gtest.h>
#include <hdf5.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.hpp"
#include "core/particles.hpp"
#include "io/snapshot_writer.hpp"

namespace fs = std::filesystem;
using sph::FieldKind;
using sph::Particles;

namespace {

// A unique scratch directory under /tmp, removed with everything in it at the end of the test.
class TempDir {
public:
    TempDir() {
        std::string pattern = "/tmp/sph_snapshot_test_XXXXXX";
        if (mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
        path_ = pattern;
    }
    ~TempDir() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    TempDir(const TempDir&) = delete;
    TempDir& operator=(const TempDir&) = delete;
    const fs::path& path() const { return path_; }

private:
    fs::path path_;
};

std::string readText(const fs::path& file) {
    std::ifstream in(file, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::size_t countOf(const std::string& text, const std::string& what) {
    std::size_t count = 0;
    for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size()))
        ++count;
    return count;
}

// A store with a scalar, a vector and a tensor field filled with random values (all mantissa bits in use, so a
// round trip through float/decimal text would show), permuted so that ids are not 0..n-1.
template <int Dim, class Real>
Particles<Dim, Real> makeStore(std::size_t n, unsigned seed) {
    Particles<Dim, Real> p(n);
    p.addField("density", FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    p.addField("strain_rate", FieldKind::Tensor);
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-10.0, 10.0);
    for (const std::string& name : p.fieldNames())
        for (int c = 0; c < sph::componentCount(p.kind(name), Dim); ++c)
            for (Real& v : p.component(name, c))
                v = static_cast<Real>(u(rng));
    std::vector<std::size_t> perm(n);
    std::iota(perm.begin(), perm.end(), std::size_t{0});
    std::shuffle(perm.begin(), perm.end(), rng);
    p.reorder(perm);
    return p;
}

template <int Dim, class Real>
void expectSameStore(const Particles<Dim, Real>& expected, const Particles<Dim, Real>& actual) {
    ASSERT_EQ(expected.size(), actual.size());
    ASSERT_EQ(expected.fieldNames(), actual.fieldNames());
    const std::vector<std::int64_t> idsA(expected.ids().begin(), expected.ids().end());
    const std::vector<std::int64_t> idsB(actual.ids().begin(), actual.ids().end());
    EXPECT_EQ(idsA, idsB);
    for (const std::string& name : expected.fieldNames()) {
        ASSERT_EQ(expected.kind(name), actual.kind(name)) << name;
        for (int c = 0; c < sph::componentCount(expected.kind(name), Dim); ++c) {
            const auto a = expected.component(name, c);
            const auto b = actual.component(name, c);
            EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(Real)), 0)
                << name << " component " << c << " differs";
        }
    }
}

// Raw HDF5 access for checks that must not go through the reader under test.
struct H5File {
    explicit H5File(const fs::path& p) : id(H5Fopen(p.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT)) {}
    ~H5File() {
        if (id >= 0) H5Fclose(id);
    }
    H5File(const H5File&) = delete;
    H5File& operator=(const H5File&) = delete;
    hid_t id;
};

bool linkExists(hid_t file, const std::string& path) {
    // H5Lexists needs every intermediate group to exist: walk the path one component at a time.
    std::size_t at = 0;
    while ((at = path.find('/', at + 1)) != std::string::npos)
        if (H5Lexists(file, path.substr(0, at).c_str(), H5P_DEFAULT) <= 0) return false;
    return H5Lexists(file, path.c_str(), H5P_DEFAULT) > 0;
}

std::vector<hsize_t> datasetDims(hid_t file, const std::string& path) {
    const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    if (set < 0) return {};
    const hid_t space = H5Dget_space(set);
    std::vector<hsize_t> dims(static_cast<std::size_t>(H5Sget_simple_extent_ndims(space)));
    H5Sget_simple_extent_dims(space, dims.data(), nullptr);
    H5Sclose(space);
    H5Dclose(set);
    return dims;
}

bool datasetTypeIs(hid_t file, const std::string& path, hid_t type) {
    const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    const hid_t t = H5Dget_type(set);
    const bool same = H5Tequal(t, type) > 0;
    H5Tclose(t);
    H5Dclose(set);
    return same;
}

template <class T>
std::vector<T> readRaw(hid_t file, const std::string& path, hid_t memType, std::size_t count) {
    std::vector<T> out(count);
    const hid_t set = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
    EXPECT_GE(H5Dread(set, memType, H5S_ALL, H5S_ALL, H5P_DEFAULT, out.data()), 0) << path;
    H5Dclose(set);
    return out;
}

template <class Real>
hid_t nativeReal() {
    return std::is_same_v<Real, float> ? H5T_NATIVE_FLOAT : H5T_NATIVE_DOUBLE;
}

// ---- a crude XDMF reader: enough to check nesting and every heavy-data reference ----------------------------------

std::string xmlAttribute(const std::string& tag, const std::string& name) {
    const std::string key = " " + name + "=\"";
    const std::size_t at = tag.find(key);
    if (at == std::string::npos) return {};
    const std::size_t begin = at + key.size();
    return tag.substr(begin, tag.find('"', begin) - begin);
}

// True if every element is closed in order (declarations and self-closing tags allowed).
bool tagsBalanced(const std::string& xml) {
    std::vector<std::string> open;
    for (std::size_t at = xml.find('<'); at != std::string::npos; at = xml.find('<', at + 1)) {
        const std::size_t end = xml.find('>', at);
        if (end == std::string::npos) return false;
        const std::string tag = xml.substr(at + 1, end - at - 1);
        if (tag.empty() || tag[0] == '?' || tag[0] == '!') continue;
        if (tag[0] == '/') {
            if (open.empty() || open.back() != tag.substr(1)) return false;
            open.pop_back();
        } else if (tag.back() != '/') {
            open.push_back(tag.substr(0, tag.find_first_of(" \t\n")));
        }
    }
    return open.empty();
}

struct DataItem {
    std::string dimensions, format, numberType, precision, text;
};

std::vector<DataItem> dataItems(const std::string& xml) {
    std::vector<DataItem> items;
    for (std::size_t at = xml.find("<DataItem"); at != std::string::npos; at = xml.find("<DataItem", at + 1)) {
        const std::size_t tagEnd = xml.find('>', at);
        const std::string tag = xml.substr(at, tagEnd - at);
        const std::size_t close = xml.find("</DataItem>", tagEnd);
        items.push_back({xmlAttribute(tag, "Dimensions"), xmlAttribute(tag, "Format"), xmlAttribute(tag, "NumberType"),
                         xmlAttribute(tag, "Precision"), xml.substr(tagEnd + 1, close - tagEnd - 1)});
    }
    return items;
}

std::string joinDims(const std::vector<hsize_t>& dims) {
    std::string s;
    for (hsize_t d : dims)
        s += (s.empty() ? "" : " ") + std::to_string(d);
    return s;
}

// Every DataItem must be HDF, name a file of the snapshot directory relative to the .xmf, and point at an existing
// dataset whose shape (flattened to N x Dim*Dim for a tensor when Dim < 3) and type match the Dimensions and
// NumberType/Precision the XDMF declares; the run file shows the same dataset through its links.
void expectXdmfMatchesFile(const fs::path& xmf, const fs::path& h5, std::size_t snapshots) {
    const std::string xml = readText(xmf);
    EXPECT_TRUE(tagsBalanced(xml)) << xml;
    EXPECT_NE(xml.find("CollectionType=\"Temporal\""), std::string::npos);
    EXPECT_EQ(countOf(xml, "GridType=\"Uniform\""), snapshots);
    EXPECT_EQ(countOf(xml, "<Time "), snapshots);
    EXPECT_EQ(countOf(xml, "TopologyType=\"Polyvertex\""), snapshots);
    EXPECT_FALSE(fs::exists(fs::path(xmf.string() + ".tmp")));

    H5File run(h5);
    ASSERT_GE(run.id, 0);
    const std::string dir = h5.stem().string() + ".snapshots/";
    const std::vector<DataItem> items = dataItems(xml);
    for (const DataItem& item : items) {
        EXPECT_EQ(item.format, "HDF");
        const std::size_t colon = item.text.find(':');
        ASSERT_NE(colon, std::string::npos) << item.text;
        const std::string name = item.text.substr(0, colon);
        ASSERT_EQ(name.substr(0, dir.size()), dir) << "a file of the snapshot directory, named relative to the .xmf";
        const std::string dataset = item.text.substr(colon + 1);
        // The same data as the run file shows it: NNNNNN.h5:/x is /snapshots/NNNNNN/x, polyvertex_N.h5:/polyvertex_N
        // is /xdmf/polyvertex_N.
        const std::string stem = fs::path(name).stem().string();
        const std::string inRun = stem.starts_with("polyvertex_") ? "/xdmf" + dataset : "/snapshots/" + stem + dataset;
        EXPECT_TRUE(linkExists(run.id, inRun)) << inRun;
        H5File file(xmf.parent_path() / name);
        ASSERT_GE(file.id, 0) << name;
        ASSERT_TRUE(linkExists(file.id, dataset)) << item.text;
        std::vector<hsize_t> dims = datasetDims(file.id, dataset);
        if (dims.size() == 3 && dims[1] < 3) dims = {dims[0], dims[1] * dims[2]}; // Dim < 3 tensors: declared flat
        EXPECT_EQ(joinDims(dims), item.dimensions) << dataset;
        const hid_t set = H5Dopen2(file.id, dataset.c_str(), H5P_DEFAULT);
        const hid_t type = H5Dget_type(set);
        EXPECT_EQ(std::to_string(H5Tget_size(type)), item.precision) << dataset;
        EXPECT_EQ(H5Tget_class(type) == H5T_FLOAT ? "Float" : "Int", item.numberType) << dataset;
        H5Tclose(type);
        H5Dclose(set);
    }
}

template <int D, class R>
struct Config {
    static constexpr int dim = D;
    using Real = R;
};

template <class C>
class SnapshotIo : public ::testing::Test {};
using Configs =
    ::testing::Types<Config<1, double>, Config<2, float>, Config<2, double>, Config<3, float>, Config<3, double>>;
TYPED_TEST_SUITE(SnapshotIo, Configs);

} // namespace

TYPED_TEST(SnapshotIo, RoundTripIsBitIdentical) {
    constexpr int Dim = TypeParam::dim;
    using Real = typename TypeParam::Real;
    TempDir tmp;
    const fs::path h5 = tmp.path() / "out" / "run.h5"; // "out" does not exist yet: the writer creates it
    const Particles<Dim, Real> first = makeStore<Dim, Real>(57, 1);
    Particles<Dim, Real> second = makeStore<Dim, Real>(57, 2);
    second.resize(61); // particle count may change between snapshots
    const double t1 = 1.0 / 3.0;
    {
        sph::SnapshotWriter<Dim, Real> writer(h5, {"lattice", "cubic_spline", {}, {}});
        EXPECT_EQ(writer.path(), h5);
        EXPECT_EQ(writer.xdmfPath(), tmp.path() / "out" / "run.xmf");
        writer.write(first, 0.0, 0);
        EXPECT_EQ(writer.snapshotCount(), 1u);
        writer.write(second, t1, 40);
        EXPECT_EQ(writer.snapshotCount(), 2u);
    }
    ASSERT_EQ(sph::snapshotCountInFile(h5), 2u);

    double time = -1;
    std::int64_t step = -1;
    expectSameStore(first, sph::readSnapshot<Dim, Real>(h5, 0, &time, &step));
    EXPECT_EQ(time, 0.0);
    EXPECT_EQ(step, 0);
    expectSameStore(second, sph::readSnapshot<Dim, Real>(h5, 1, &time, &step));
    EXPECT_EQ(time, t1);
    EXPECT_EQ(step, 40);

    // The documented layout, read without the reader: types, shapes and particle-major order.
    H5File file(h5);
    ASSERT_GE(file.id, 0);
    const std::string g = "/snapshots/000001";
    const std::size_t n = second.size();
    const hsize_t hn = n;
    const hsize_t hd = Dim;
    const hid_t realType = std::is_same_v<Real, float> ? H5T_IEEE_F32LE : H5T_IEEE_F64LE;
    EXPECT_TRUE(datasetTypeIs(file.id, g + "/density", realType));
    EXPECT_TRUE(datasetTypeIs(file.id, g + "/position", realType));
    EXPECT_TRUE(datasetTypeIs(file.id, g + "/id", H5T_STD_I64LE));
    EXPECT_EQ(datasetDims(file.id, g + "/density"), (std::vector<hsize_t>{hn}));
    EXPECT_EQ(datasetDims(file.id, g + "/position"), (std::vector<hsize_t>{hn, hd}));
    EXPECT_EQ(datasetDims(file.id, g + "/velocity"), (std::vector<hsize_t>{hn, hd}));
    EXPECT_EQ(datasetDims(file.id, g + "/strain_rate"), (std::vector<hsize_t>{hn, hd, hd}));
    EXPECT_EQ(datasetDims(file.id, g + "/id"), (std::vector<hsize_t>{hn}));
    EXPECT_EQ(linkExists(file.id, g + "/xdmf_xyz"), Dim < 3);

    const auto velocity = readRaw<Real>(file.id, g + "/velocity", nativeReal<Real>(), n * Dim);
    const auto strain = readRaw<Real>(file.id, g + "/strain_rate", nativeReal<Real>(), n * Dim * Dim);
    for (std::size_t i = 0; i < n; ++i)
        for (int a = 0; a < Dim; ++a) {
            const auto ua = static_cast<std::size_t>(a);
            ASSERT_EQ(velocity[i * Dim + ua], second.data("velocity", a)[i]);
            for (int b = 0; b < Dim; ++b)
                ASSERT_EQ(strain[(i * Dim + ua) * Dim + static_cast<std::size_t>(b)],
                          second.data("strain_rate", a * Dim + b)[i]);
        }
    if constexpr (Dim < 3) {
        const auto xyz = readRaw<Real>(file.id, g + "/xdmf_xyz", nativeReal<Real>(), n * 3);
        for (std::size_t i = 0; i < n; ++i)
            for (int d = 0; d < 3; ++d)
                ASSERT_EQ(xyz[i * 3 + static_cast<std::size_t>(d)], d < Dim ? second.data("position", d)[i] : Real(0));
    }
    double attrTime = 0;
    const hid_t group = H5Gopen2(file.id, g.c_str(), H5P_DEFAULT);
    const hid_t attr = H5Aopen(group, "time", H5P_DEFAULT);
    H5Aread(attr, H5T_NATIVE_DOUBLE, &attrTime);
    H5Aclose(attr);
    H5Gclose(group);
    EXPECT_EQ(attrTime, t1);
}

TYPED_TEST(SnapshotIo, XdmfIsValidAfterEverySnapshotAndReferencesExistingDatasets) {
    constexpr int Dim = TypeParam::dim;
    using Real = typename TypeParam::Real;
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const fs::path xmf = tmp.path() / "run.xmf";
    std::vector<Particles<Dim, Real>> stores;
    stores.push_back(makeStore<Dim, Real>(20, 3));
    stores.push_back(makeStore<Dim, Real>(20, 4));
    stores.push_back(makeStore<Dim, Real>(33, 5));
    {
        sph::SnapshotWriter<Dim, Real> writer(h5, {"lattice", "cubic_spline", {}, {}});
        ASSERT_TRUE(fs::exists(xmf)) << "the .xmf exists (with no grid) from the start";
        EXPECT_TRUE(tagsBalanced(readText(xmf)));
        EXPECT_EQ(countOf(readText(xmf), "GridType=\"Uniform\""), 0u);
        for (std::size_t s = 0; s < stores.size(); ++s) {
            writer.write(stores[s], 0.5 * static_cast<double>(s), static_cast<std::int64_t>(10 * s));
            const std::string xml = readText(xmf);
            EXPECT_TRUE(tagsBalanced(xml));
            EXPECT_EQ(countOf(xml, "GridType=\"Uniform\""), s + 1);
        }
    }
    expectXdmfMatchesFile(xmf, h5, stores.size());

    const std::string xml = readText(xmf);
    EXPECT_NE(xml.find("<Time Value=\"0.5\"/>"), std::string::npos);
    EXPECT_NE(xml.find(">run.snapshots/000002.h5:/strain_rate<"), std::string::npos);
    EXPECT_NE(xml.find(Dim == 3 ? "run.snapshots/000000.h5:/position</DataItem>\n        </Geometry>"
                                : "run.snapshots/000000.h5:/xdmf_xyz</DataItem>\n        </Geometry>"),
              std::string::npos);
    EXPECT_NE(xml.find(Dim == 3 ? "AttributeType=\"Tensor\"" : "AttributeType=\"Matrix\""), std::string::npos);
    // One connectivity array per distinct particle count, shared by the snapshots that have it.
    EXPECT_EQ(countOf(xml, ">run.snapshots/polyvertex_20.h5:/polyvertex_20<"), 2u);
    EXPECT_EQ(countOf(xml, ">run.snapshots/polyvertex_33.h5:/polyvertex_33<"), 1u);
    H5File file(h5);
    const auto vertices = readRaw<std::int64_t>(file.id, "/xdmf/polyvertex_33", H5T_NATIVE_INT64, 33);
    for (std::size_t i = 0; i < vertices.size(); ++i)
        ASSERT_EQ(vertices[i], static_cast<std::int64_t>(i));
}

TEST(SnapshotWriter, WritesOnlyRequestedFields) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<3, double> p = makeStore<3, double>(10, 7);
    const std::vector<std::string> only = {"density", "density", "id"}; // duplicates and "id" are harmless
    {
        sph::SnapshotWriter<3, double> writer(h5, {"s", "k", {}, {}});
        writer.write(p, 0.0, 0, only);
        writer.write(p, 1.0, 1); // empty list: every live field
    }
    H5File file(h5);
    ASSERT_GE(file.id, 0);
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000000/position"));
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000000/id"));
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000000/density"));
    EXPECT_FALSE(linkExists(file.id, "/snapshots/000000/velocity"));
    EXPECT_FALSE(linkExists(file.id, "/snapshots/000000/strain_rate"));
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000001/velocity"));
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000001/strain_rate"));

    const auto partial = sph::readSnapshot<3, double>(h5, 0);
    EXPECT_EQ(partial.fieldNames(), (std::vector<std::string>{"position", "density"}));
    const std::string xml = readText(tmp.path() / "run.xmf");
    EXPECT_EQ(xml.find("000000.h5:/velocity"), std::string::npos);
    EXPECT_NE(xml.find("000001.h5:/velocity"), std::string::npos);
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 2);
}

TEST(SnapshotWriter, UnknownRequestedFieldThrowsAndWritesNothing) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<2, double> p = makeStore<2, double>(5, 8);
    {
        sph::SnapshotWriter<2, double> writer(h5, {"s", "k", {}, {}});
        const std::vector<std::string> bad = {"density", "pressure"};
        try {
            writer.write(p, 0.0, 0, bad);
            FAIL() << "expected a throw";
        } catch (const sph::InvalidArgument& e) {
            EXPECT_NE(std::string(e.what()).find("pressure"), std::string::npos);
            EXPECT_NE(std::string(e.what()).find("velocity"), std::string::npos) << "lists the live fields";
        }
        EXPECT_EQ(writer.snapshotCount(), 0u);
        writer.write(p, 0.0, 0); // the counter did not move: this is snapshot 000000
    }
    EXPECT_EQ(sph::snapshotCountInFile(h5), 1u);
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 1);
}

TEST(SnapshotWriter, RootAttributes) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    sph::RunInfo info{"dam_break",
                      "wendland_c2",
                      {{"integrator", "leapfrog"}, {"note", "ünïcode & <xml>"}},
                      {{"cfl", 0.25}, {"gamma", 7.0}}};
    { sph::SnapshotWriter<2, float> writer(h5, info); }

    int dimension = 0;
    std::string version;
    const sph::RunInfo back = sph::readRunInfo(h5, &dimension, &version);
    EXPECT_EQ(back.scene, info.scene);
    EXPECT_EQ(back.kernel, info.kernel);
    EXPECT_EQ(back.extra, info.extra);
    EXPECT_EQ(back.extraNumbers, info.extraNumbers);
    EXPECT_EQ(dimension, 2);
#ifdef SPH_VERSION
    EXPECT_EQ(version, SPH_VERSION);
#else
    EXPECT_EQ(version, "unknown");
#endif
    EXPECT_EQ(sph::snapshotCountInFile(h5), 0u);

    // Types as documented: strings are strings, dimension is a 32-bit integer, extras are float64.
    H5File file(h5);
    auto attrType = [&](const char* name, H5T_class_t cls, std::size_t size) {
        const hid_t attr = H5Aopen(file.id, name, H5P_DEFAULT);
        ASSERT_GE(attr, 0) << name;
        const hid_t type = H5Aget_type(attr);
        EXPECT_EQ(H5Tget_class(type), cls) << name;
        if (size != 0) {
            EXPECT_EQ(H5Tget_size(type), size) << name;
        }
        H5Tclose(type);
        H5Aclose(attr);
    };
    attrType("scene", H5T_STRING, 0);
    attrType("kernel", H5T_STRING, 0);
    attrType("sph_version", H5T_STRING, 0);
    attrType("dimension", H5T_INTEGER, 4);
    attrType("cfl", H5T_FLOAT, 8);
    attrType("integrator", H5T_STRING, 0);
}

TEST(SnapshotWriter, RejectsReservedOrDuplicatedExtraAttributes) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    EXPECT_THROW((sph::SnapshotWriter<3, double>(h5, {"s", "k", {{"scene", "x"}}, {}})), sph::InvalidArgument);
    EXPECT_THROW((sph::SnapshotWriter<3, double>(h5, {"s", "k", {{"a", "x"}}, {{"a", 1.0}}})), sph::InvalidArgument);
    EXPECT_THROW((sph::SnapshotWriter<3, double>(h5, {"s", "k", {}, {{"", 1.0}}})), sph::InvalidArgument);
    EXPECT_THROW((sph::SnapshotWriter<3, double>(tmp.path() / "run.xmf", {"s", "k", {}, {}})), sph::InvalidArgument);
}

TEST(SnapshotWriter, CreatingOverAnExistingFileTruncatesIt) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<3, double> p = makeStore<3, double>(8, 9);
    {
        sph::SnapshotWriter<3, double> writer(h5, {"old", "k", {}, {}});
        writer.write(p, 0.0, 0);
        writer.write(p, 1.0, 1);
    }
    ASSERT_EQ(sph::snapshotCountInFile(h5), 2u);
    {
        sph::SnapshotWriter<3, double> writer(h5, {"new", "k", {}, {}});
        writer.write(p, 5.0, 50);
    }
    EXPECT_EQ(sph::snapshotCountInFile(h5), 1u);
    EXPECT_EQ(sph::readRunInfo(h5).scene, "new");
    double time = 0;
    sph::readSnapshot<3, double>(h5, 0, &time);
    EXPECT_EQ(time, 5.0);
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 1);
}

TEST(SnapshotWriter, EmptyStoreRoundTrips) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    Particles<2, double> p(0);
    p.addField("density", FieldKind::Scalar);
    { sph::SnapshotWriter<2, double>(h5, {"s", "k", {}, {}}).write(p, 0.0, 0); }
    const auto back = sph::readSnapshot<2, double>(h5, 0);
    EXPECT_EQ(back.size(), 0u);
    EXPECT_EQ(back.fieldNames(), p.fieldNames());
}

TEST(SnapshotWriter, UncreatableDirectoryThrowsErrorNamingThePath) {
    const fs::path h5 = "/proc/sph_snapshot_test_cannot_exist/out/run.h5";
    try {
        sph::SnapshotWriter<3, double> writer(h5, {"s", "k", {}, {}});
        FAIL() << "expected a throw";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find(h5.string()), std::string::npos) << e.what();
    }
}

TEST(SnapshotWriter, Hdf5FailureThrowsErrorNamingThePathAndPrintsNothing) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "is_a_directory.h5";
    fs::create_directory(h5); // H5Fcreate cannot truncate a directory
    testing::internal::CaptureStderr();
    try {
        sph::SnapshotWriter<3, double> writer(h5, {"s", "k", {}, {}});
        ADD_FAILURE() << "expected a throw";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find(h5.string()), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("cannot create"), std::string::npos) << e.what();
    }
    EXPECT_THROW(sph::snapshotCountInFile(tmp.path() / "missing.h5"), sph::Error);
    std::ofstream(tmp.path() / "not_hdf5.h5") << "plain text\n";
    EXPECT_THROW((sph::readSnapshot<3, double>(tmp.path() / "not_hdf5.h5", 0)), sph::Error);
    EXPECT_EQ(testing::internal::GetCapturedStderr(), "") << "HDF5 must not print";
}

TEST(SnapshotWriter, ReaderChecksDimensionAndIndex) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    { sph::SnapshotWriter<2, double>(h5, {"s", "k", {}, {}}).write(makeStore<2, double>(4, 10), 0.0, 0); }
    EXPECT_THROW((sph::readSnapshot<3, double>(h5, 0)), sph::InvalidArgument);
    EXPECT_THROW((sph::readSnapshot<2, double>(h5, 1)), sph::InvalidArgument);
    // Another precision is converted on read.
    const auto asFloat = sph::readSnapshot<2, float>(h5, 0);
    const auto asDouble = sph::readSnapshot<2, double>(h5, 0);
    ASSERT_EQ(asFloat.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i)
        EXPECT_EQ(asFloat.scalar("density")[i], static_cast<float>(asDouble.scalar("density")[i]));
}

TEST(SnapshotWriter, GroupNames) {
    EXPECT_EQ(sph::snapshotGroupName(0), "/snapshots/000000");
    EXPECT_EQ(sph::snapshotGroupName(42), "/snapshots/000042");
    EXPECT_EQ(sph::snapshotGroupName(1234567), "/snapshots/1234567");
}

TEST(SnapshotWriter, ProfilesGoIntoTheLastSnapshotAndStayOutOfTheParticlesAndTheXdmf) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<1, double> p = makeStore<1, double>(6, 11);
    const std::vector<std::pair<std::string, std::vector<double>>> exact = {
        {"x", {0.0, 0.5, 1.0}}, {"density", {1.0, 0.5, 0.25}}, {"pressure", {1.0, 0.3, 0.1}}};
    {
        sph::SnapshotWriter<1, double> writer(h5, {"s", "k", {}, {}});
        EXPECT_THROW(writer.writeProfile("exact", exact), sph::InvalidArgument) << "no snapshot yet";
        writer.write(p, 0.0, 0);
        writer.write(p, 0.1, 10);
        writer.writeProfile("exact", exact);
        EXPECT_THROW(writer.writeProfile("exact", exact), sph::InvalidArgument) << "exists already";
        EXPECT_THROW(writer.writeProfile("density", exact), sph::InvalidArgument) << "a field of the snapshot";
        EXPECT_THROW(writer.writeProfile("a/b", exact), sph::InvalidArgument);
        EXPECT_THROW(writer.writeProfile("ragged", {{"x", {1.0, 2.0}}, {"y", {1.0}}}), sph::InvalidArgument);
        EXPECT_THROW(writer.writeProfile("twice", {{"x", {1.0}}, {"x", {1.0}}}), sph::InvalidArgument);
        writer.writeSnapshotAttribute("failed", 1);
        EXPECT_THROW(writer.writeSnapshotAttribute("time", 1), sph::InvalidArgument);
    }
    H5File file(h5);
    EXPECT_TRUE(linkExists(file.id, "/snapshots/000001/exact/density"));
    EXPECT_FALSE(linkExists(file.id, "/snapshots/000000/exact"));
    EXPECT_FALSE(linkExists(file.id, "/snapshots/000001/ragged")) << "a rejected profile leaves nothing";
    const auto back = sph::readProfile(h5, 1, "exact");
    EXPECT_EQ(back, exact) << "columns in the order written, values bit for bit";
    EXPECT_THROW(sph::readProfile(h5, 0, "exact"), sph::InvalidArgument);
    EXPECT_THROW(sph::readProfile(h5, 2, "exact"), sph::InvalidArgument);
    // The particle reader and the XDMF ignore the profile group.
    const auto particles = sph::readSnapshot<1, double>(h5, 1);
    EXPECT_EQ(particles.fieldNames(), p.fieldNames());
    EXPECT_EQ(readText(tmp.path() / "run.xmf").find("exact"), std::string::npos);
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 2);
    // The flag is an int64 attribute of the last snapshot group.
    const hid_t group = H5Gopen2(file.id, "/snapshots/000001", H5P_DEFAULT);
    ASSERT_GE(group, 0);
    std::int64_t failed = 0;
    const hid_t attr = H5Aopen(group, "failed", H5P_DEFAULT);
    ASSERT_GE(attr, 0);
    H5Aread(attr, H5T_NATIVE_INT64, &failed);
    H5Aclose(attr);
    H5Gclose(group);
    EXPECT_EQ(failed, 1);
}

// ---- one file per snapshot, linked from the run file ----------------------------------------------------------------

namespace {

// The names in a directory, sorted.
std::vector<std::string> namesIn(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& entry : fs::directory_iterator(dir))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// The (file, object) an external link of `file` names, or ("", "") if `link` is not an external link.
std::pair<std::string, std::string> externalTarget(hid_t file, const std::string& link) {
    H5L_info_t info{};
    if (H5Lget_info(file, link.c_str(), &info, H5P_DEFAULT) < 0 || info.type != H5L_TYPE_EXTERNAL) return {};
    std::vector<char> value(info.u.val_size);
    const char* target = nullptr;
    const char* object = nullptr;
    unsigned flags = 0;
    if (H5Lget_val(file, link.c_str(), value.data(), value.size(), H5P_DEFAULT) < 0 ||
        H5Lunpack_elink_val(value.data(), value.size(), &flags, &target, &object) < 0)
        return {};
    return {target, object};
}

// Changes the working directory for a scope.
class WorkingDirectory {
public:
    explicit WorkingDirectory(const fs::path& dir) : old_(fs::current_path()) { fs::current_path(dir); }
    ~WorkingDirectory() { fs::current_path(old_); }
    WorkingDirectory(const WorkingDirectory&) = delete;
    WorkingDirectory& operator=(const WorkingDirectory&) = delete;

private:
    fs::path old_;
};

} // namespace

TEST(SnapshotFiles, EachSnapshotIsItsOwnFileLinkedFromTheRunFile) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<3, double> p = makeStore<3, double>(20000, 12);
    {
        sph::SnapshotWriter<3, double> writer(h5, {"s", "k", {}, {}});
        EXPECT_EQ(writer.snapshotDirectory(), tmp.path() / "run.snapshots");
        EXPECT_TRUE(namesIn(writer.snapshotDirectory()).empty());
        for (int k = 0; k < 3; ++k)
            writer.write(p, k, k);
    }
    EXPECT_EQ(namesIn(tmp.path() / "run.snapshots"),
              (std::vector<std::string>{"000000.h5", "000001.h5", "000002.h5", "polyvertex_20000.h5"}));
    H5File run(h5);
    ASSERT_GE(run.id, 0);
    for (int k = 0; k < 3; ++k)
        EXPECT_EQ(externalTarget(run.id, sph::snapshotGroupName(k)),
                  std::make_pair("run.snapshots/00000" + std::to_string(k) + ".h5", std::string("/")))
            << "an external link, the file named relative to the run file";
    EXPECT_EQ(externalTarget(run.id, "/xdmf/polyvertex_20000"),
              std::make_pair(std::string("run.snapshots/polyvertex_20000.h5"), std::string("/polyvertex_20000")));
    // The run file holds no particle data: its size does not depend on the snapshots' (2 MB each here).
    EXPECT_LT(fs::file_size(h5), 16u * 1024u);
    EXPECT_GT(fs::file_size(tmp.path() / "run.snapshots" / "000001.h5"), 20000u * 8u * 16u);
    // A snapshot file on its own is the snapshot group.
    H5File one(tmp.path() / "run.snapshots" / "000001.h5");
    ASSERT_GE(one.id, 0);
    EXPECT_EQ(datasetDims(one.id, "/velocity"), (std::vector<hsize_t>{20000, 3}));
    double time = 0;
    const hid_t attr = H5Aopen(one.id, "time", H5P_DEFAULT);
    H5Aread(attr, H5T_NATIVE_DOUBLE, &time);
    H5Aclose(attr);
    EXPECT_EQ(time, 1.0);
}

TEST(SnapshotFiles, LinksResolveBesideTheRunFileFromAnyWorkingDirectory) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "a" / "run.h5";
    const Particles<3, double> p = makeStore<3, double>(30, 13);
    { sph::SnapshotWriter<3, double>(h5, {"s", "k", {}, {}}).write(p, 0.5, 5); }
    // A decoy in the other working directory, under the very names the links hold: HDF5 must not take it.
    {
        sph::SnapshotWriter<3, double>(tmp.path() / "b" / "run.h5", {"s", "k", {}, {}})
            .write(makeStore<3, double>(4, 14), -1.0, -1);
    }
    for (const fs::path& cwd : {tmp.path() / "b", fs::path("/")}) {
        WorkingDirectory in(cwd);
        for (const fs::path& path : {h5, fs::relative(h5, cwd)}) {
            double time = 0;
            std::int64_t step = 0;
            expectSameStore(p, sph::readSnapshot<3, double>(path, 0, &time, &step));
            EXPECT_EQ(time, 0.5) << path << " from " << cwd;
            EXPECT_EQ(step, 5);
            EXPECT_EQ(sph::snapshotCountInFile(path), 1u);
        }
    }
}

TEST(SnapshotFiles, ANewWriterRemovesTheOldRunsSnapshotFiles) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    {
        sph::SnapshotWriter<2, double> writer(h5, {"old", "k", {}, {}});
        for (int k = 0; k < 3; ++k)
            writer.write(makeStore<2, double>(10, 15), k, k);
    }
    std::ofstream(tmp.path() / "run.snapshots" / "000003.h5.tmp.99999") << "a killed write"; // its temporary
    {
        sph::SnapshotWriter<2, double> writer(h5, {"new", "k", {}, {}});
        EXPECT_TRUE(namesIn(tmp.path() / "run.snapshots").empty());
        writer.write(makeStore<2, double>(7, 16), 9.0, 9);
    }
    EXPECT_EQ(namesIn(tmp.path() / "run.snapshots"), (std::vector<std::string>{"000000.h5", "polyvertex_7.h5"}));
    EXPECT_EQ(sph::snapshotCountInFile(h5), 1u);
    EXPECT_EQ((sph::readSnapshot<2, double>(h5, 0).size()), 7u);
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 1);
    // A plain file where the directory goes is not removed: the writer refuses before it writes anything.
    std::ofstream(tmp.path() / "other.snapshots") << "not mine";
    EXPECT_THROW((sph::SnapshotWriter<2, double>(tmp.path() / "other.h5", {"s", "k", {}, {}})), sph::Error);
    EXPECT_FALSE(fs::exists(tmp.path() / "other.h5"));
    EXPECT_EQ(readText(tmp.path() / "other.snapshots"), "not mine");
    EXPECT_THROW((sph::SnapshotWriter<2, double>(tmp.path() / "run.snapshots", {"s", "k", {}, {}})),
                 sph::InvalidArgument);
}

TEST(SnapshotFiles, AFailedWriteLeavesTheRunAsItWas) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<3, float> p = makeStore<3, float>(25, 17);
    sph::SnapshotWriter<3, float> writer(h5, {"s", "k", {}, {}});
    writer.write(p, 0.0, 0);
    const fs::path blocked = writer.snapshotDirectory() / "000001.h5";
    fs::create_directory(blocked); // the rename into place fails
    try {
        writer.write(p, 1.0, 1);
        ADD_FAILURE() << "expected a throw";
    } catch (const sph::Error& e) {
        EXPECT_NE(std::string(e.what()).find(blocked.string()), std::string::npos) << e.what();
    }
    EXPECT_EQ(writer.snapshotCount(), 1u);
    EXPECT_EQ(sph::snapshotCountInFile(h5), 1u);
    expectSameStore(p, sph::readSnapshot<3, float>(h5, 0));
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 1);
    for (const std::string& name : namesIn(writer.snapshotDirectory()))
        EXPECT_EQ(name.find(".tmp."), std::string::npos) << "a temporary left behind: " << name;
    fs::remove(blocked);
    // The run file cannot be replaced (its temporary's name is taken): the snapshot's file is removed again.
    const fs::path runTemporary = h5.string() + ".tmp." + std::to_string(::getpid());
    fs::create_directory(runTemporary);
    EXPECT_THROW(writer.write(p, 1.0, 1), sph::Error);
    fs::remove(runTemporary);
    EXPECT_EQ(writer.snapshotCount(), 1u);
    EXPECT_EQ(sph::snapshotCountInFile(h5), 1u);
    EXPECT_EQ(namesIn(writer.snapshotDirectory()), (std::vector<std::string>{"000000.h5", "polyvertex_25.h5"}));
    writer.write(p, 1.0, 1); // the same snapshot number again
    EXPECT_EQ(sph::snapshotCountInFile(h5), 2u);
    expectSameStore(p, sph::readSnapshot<3, float>(h5, 1));
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 2);
}

TEST(SnapshotFiles, AMissingSnapshotFileIsNamedByTheReader) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    {
        sph::SnapshotWriter<1, double> writer(h5, {"s", "k", {}, {}});
        writer.write(makeStore<1, double>(5, 18), 0.0, 0);
        writer.write(makeStore<1, double>(5, 19), 1.0, 1);
        writer.writeProfile("exact", {{"x", {0.0, 1.0}}});
    }
    fs::remove(tmp.path() / "run.snapshots" / "000001.h5");
    EXPECT_EQ(sph::snapshotCountInFile(h5), 2u) << "the run file still lists it";
    EXPECT_EQ((sph::readSnapshot<1, double>(h5, 0).size()), 5u) << "the others stay readable";
    for (auto read : {+[](const fs::path& f) { sph::readSnapshot<1, double>(f, 1); },
                      +[](const fs::path& f) { sph::readProfile(f, 1, "exact"); }}) {
        try {
            read(h5);
            ADD_FAILURE() << "expected a throw";
        } catch (const sph::Error& e) {
            EXPECT_NE(std::string(e.what()).find((tmp.path() / "run.snapshots" / "000001.h5").string()),
                      std::string::npos)
                << e.what();
        }
    }
}

TEST(SnapshotFiles, ProfilesAndAttributesLeaveTheEarlierSnapshotFilesAlone) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    sph::SnapshotWriter<1, double> writer(h5, {"s", "k", {}, {}});
    writer.write(makeStore<1, double>(5, 20), 0.0, 0);
    writer.write(makeStore<1, double>(5, 21), 1.0, 1);
    const fs::path first = writer.snapshotDirectory() / "000000.h5";
    const auto before = fs::last_write_time(first);
    const std::string bytes = readText(first);
    writer.writeProfile("exact", {{"x", {0.0, 1.0}}});
    writer.writeSnapshotAttribute("failed", 1);
    EXPECT_EQ(fs::last_write_time(first), before);
    EXPECT_EQ(readText(first), bytes);
    EXPECT_EQ(sph::readProfile(h5, 1, "exact").size(), 1u);
    for (const std::string& name : namesIn(writer.snapshotDirectory()))
        EXPECT_EQ(name.find(".tmp."), std::string::npos) << "a temporary left behind: " << name;
}

TEST(SnapshotFiles, NotAtomicWritesTheSameFiles) {
    TempDir tmp;
    const fs::path h5 = tmp.path() / "run.h5";
    const Particles<2, double> p = makeStore<2, double>(12, 22);
    {
        sph::SnapshotWriter<2, double> writer(h5, {"s", "k", {}, {}}, /*atomic=*/false);
        writer.write(p, 0.0, 0);
        writer.write(p, 1.0, 1);
        writer.writeSnapshotAttribute("failed", 1);
    }
    EXPECT_EQ(namesIn(tmp.path() / "run.snapshots"),
              (std::vector<std::string>{"000000.h5", "000001.h5", "polyvertex_12.h5"}));
    expectSameStore(p, sph::readSnapshot<2, double>(h5, 1));
    expectXdmfMatchesFile(tmp.path() / "run.xmf", h5, 2);
}
