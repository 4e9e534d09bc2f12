// libFuzzer target: the HDF5 readers (io/snapshot_writer.hpp readers, io/checkpoint.hpp readCheckpoint) on arbitrary
// files. Contract: a file that is not a valid sph snapshot file or checkpoint is refused with sph::Error; nothing else
// may escape, crash or trip the sanitizers. (A crash inside libhdf5 itself is HDF5's, reported, not ours to fix.)
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/error.hpp"
#include "io/checkpoint.hpp"
#include "io/snapshot_writer.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    static const std::filesystem::path file =
        std::filesystem::temp_directory_path() / ("sph_fuzz_" + std::to_string(::getpid()) + ".h5");
    if (std::FILE* f = std::fopen(file.c_str(), "wb")) {
        std::fwrite(data, 1, size, f);
        std::fclose(f);
    } else {
        return 0;
    }
    try {
        (void)sph::readRunInfo(file);
    } catch (const sph::Error&) {
    }
    try {
        const std::size_t count = sph::snapshotCountInFile(file);
        for (std::size_t k = 0; k < count && k < 4; ++k) {
            (void)sph::readSnapshot<1, double>(file, k);
            (void)sph::readSnapshot<3, float>(file, k);
        }
    } catch (const sph::Error&) {
    }
    for (int dim = 1; dim <= 3; ++dim) {
        try {
            if (dim == 1) (void)sph::readCheckpoint<1>(file);
            if (dim == 2) (void)sph::readCheckpoint<2>(file);
            if (dim == 3) (void)sph::readCheckpoint<3>(file);
        } catch (const sph::Error&) {
        }
    }
    return 0;
}
