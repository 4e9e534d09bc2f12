// Atomic output (io/atomic_file.hpp): a process SIGKILLed while it writes snapshots or checkpoints leaves the previous
// version of the file readable and complete. A forked child writes in a loop as fast as it can; the parent kills it
// at staggered moments (0, 1, 2, ... ms after the file first held 3 snapshots, or the first checkpoint existed; at
// least 4 kills and until one hit a write under way, a temporary of it left behind, at most 20) and then reads
// everything back: every snapshot the run file lists (each its own file, io/snapshot_writer.hpp), with every field
// holding exactly the values written, and the XDMF naming only snapshots the run file lists. Snapshots are checked in
// both modes: atomic = false only skips the fsyncs, which a killed process does not need.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"
#include "scenes/scene.hpp"
#include "tests/support/scene_files.hpp"

using namespace sph;
namespace fs = std::filesystem;

namespace {

constexpr std::size_t kParticles = 20000; // 3-D, 4 fields: ~1.3 MB per snapshot, a few ms per write

// Snapshot k holds value k + i / N in every component of every field of particle i.
Particles<3> store(int k) {
    Particles<3> p(kParticles);
    for (const char* f : {"density", "pressure"})
        p.addField(f, FieldKind::Scalar);
    p.addField("velocity", FieldKind::Vector);
    for (const auto& name : p.fieldNames())
        for (int c = 0; c < componentCount(p.kind(name), 3); ++c)
            for (std::size_t i = 0; i < kParticles; ++i)
                p.data(name, c)[i] = k + double(i) / kParticles;
    return p;
}

fs::path tempDir(const std::string& tag) {
    const fs::path dir = fs::temp_directory_path() / ("sph_atomic_" + tag + "_" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

// Forks a child running write() forever; kills it delayMs after ready(file) first returned true (polled every 0.5 ms,
// once the file exists: a read that fails then is itself a torn file).
// Returns (in *midWrite) whether the child's temporary existed when it died: the kill hit a write under way.
template <class Ready, class Write>
void killWhileWriting(const fs::path& file, int delayMs, Ready ready, Write write, bool* midWrite) {
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        try {
            write();
        } catch (...) {
        }
        ::_exit(1);
    }
    bool isReady = false;
    const auto start = std::chrono::steady_clock::now();
    while (!isReady && std::chrono::steady_clock::now() - start < std::chrono::seconds(20)) {
        std::this_thread::sleep_for(std::chrono::microseconds(500));
        if (fs::exists(file)) isReady = ready(file);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    ::kill(child, SIGKILL);
    int status = 0;
    ::waitpid(child, &status, 0);
    // The child's temporaries: beside the file, or in the snapshot directory beside it.
    const std::string suffix = ".tmp." + std::to_string(child);
    std::vector<fs::path> temporaries;
    for (const auto& entry : fs::recursive_directory_iterator(file.parent_path()))
        if (entry.path().filename().string().ends_with(suffix)) temporaries.push_back(entry.path());
    *midWrite = !temporaries.empty();
    for (const fs::path& tmp : temporaries)
        fs::remove(tmp);
    ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the child ended before the kill";
    ASSERT_TRUE(isReady) << "the child did not write";
}

// The snapshot writer in a loop, killed: see the file comment.
void killSnapshotWriterMidWrite(bool atomic) {
    const fs::path dir = tempDir(atomic ? "snapshots" : "snapshots_not_atomic");
    int midWrites = 0;
    for (int delay = 0; delay < 20 && !(delay >= 4 && midWrites > 0); ++delay) {
        const fs::path file = dir / ("run" + std::to_string(delay) + ".h5");
        bool midWrite = false;
        killWhileWriting(
            file, delay, [](const fs::path& f) { return snapshotCountInFile(f) >= 3; },
            [&] {
                SnapshotWriter<3, double> writer(file, RunInfo{"atomic", "cubic_spline", {}, {}}, atomic);
                for (int k = 0;; ++k) {
                    writer.write(store(k), k, k);
                    writer.writeSnapshotAttribute("marker", k);
                }
            },
            &midWrite);
        midWrites += midWrite;
        const std::size_t count = snapshotCountInFile(file);
        ASSERT_GE(count, 3u) << "delay " << delay;
        for (std::size_t k = 0; k < count; ++k) {
            double time = -1;
            const auto p = readSnapshot<3, double>(file, k, &time);
            ASSERT_EQ(time, double(k));
            // The marker written after snapshot k, if the kill came after it, is k.
            {
                const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
                const hid_t g = H5Gopen2(f, snapshotGroupName(k).c_str(), H5P_DEFAULT);
                ASSERT_GE(g, 0);
                if (H5Aexists(g, "marker") > 0) {
                    std::int64_t marker = -1;
                    const hid_t a = H5Aopen(g, "marker", H5P_DEFAULT);
                    H5Aread(a, H5T_NATIVE_INT64, &marker);
                    H5Aclose(a);
                    EXPECT_EQ(marker, static_cast<std::int64_t>(k));
                } else {
                    EXPECT_EQ(k, count - 1) << "only the last snapshot may lack its marker";
                }
                H5Gclose(g);
                H5Fclose(f);
            }
            ASSERT_EQ(p.size(), kParticles);
            ASSERT_EQ(p.fieldNames().size(), 4u);
            const auto expected = store(static_cast<int>(k));
            for (const auto& name : expected.fieldNames())
                for (int c = 0; c < componentCount(expected.kind(name), 3); ++c) {
                    const auto x = p.component(name, c), y = expected.component(name, c);
                    ASSERT_TRUE(std::equal(x.begin(), x.end(), y.begin())) << name << " of snapshot " << k;
                }
        }
        // The sidecar is replaced atomically too: every dataset it names exists.
        std::ifstream xmf(fs::path(file).replace_extension(".xmf"));
        const std::string text((std::istreambuf_iterator<char>(xmf)), std::istreambuf_iterator<char>());
        const std::regex item(R"(run\d+\.snapshots/(\d{6})\.h5:/)");
        for (auto it = std::sregex_iterator(text.begin(), text.end(), item); it != std::sregex_iterator(); ++it)
            ASSERT_LT(std::stoul((*it)[1]), count) << "the XDMF names a snapshot the file does not hold";
        std::printf("%skilled %d ms after the 3rd snapshot%s: %zu complete snapshots\n",
                    atomic ? "" : "not atomic: ", delay, midWrite ? " in the middle of a write" : "", count);
    }
    EXPECT_GT(midWrites, 0) << "no kill hit a write under way: the test proved nothing";
    fs::remove_all(dir);
}

} // namespace

TEST(AtomicWrite, SnapshotFileKilledMidWriteKeepsEverySnapshotItListsComplete) {
    killSnapshotWriterMidWrite(true);
}

TEST(AtomicWrite, SnapshotFileNotAtomicKilledMidWriteKeepsEverySnapshotItListsComplete) {
    killSnapshotWriterMidWrite(false);
}

TEST(AtomicWrite, CheckpointKilledMidWriteLeavesTheLastWholeOne) {
    const fs::path dir = tempDir("checkpoint");
    const Scene scene = loadScene(sceneFile("gas_lattice_3d.toml"));
    // Built before the fork: a child must not start OpenMP work once the parent's thread pool exists (libgomp
    // does not survive fork), and writing a checkpoint uses none.
    const Simulation<3> sim(buildSetup<3>(scene)); // 8000 particles: each checkpoint takes a few ms
    int midWrites = 0;
    for (int delay = 0; delay < 20 && !(delay >= 4 && midWrites > 0); ++delay) {
        const fs::path file = dir / ("checkpoint" + std::to_string(delay) + ".h5");
        bool midWrite = false;
        killWhileWriting(
            file, delay, [](const fs::path&) { return true; },
            [&] {
                for (int k = 0;; ++k)
                    writeCheckpoint(file, sim, CheckpointInfo{"gas", "identity", std::to_string(k)});
            },
            &midWrite);
        midWrites += midWrite;
        const auto c = readCheckpoint<3>(file); // whole: every dataset and attribute read and checked
        EXPECT_EQ(c.particles.size(), 8000u);
        EXPECT_EQ(c.info.sceneIdentity, "identity");
    }
    EXPECT_GT(midWrites, 0) << "no kill hit a write under way: the test proved nothing";
    fs::remove_all(dir);
}
