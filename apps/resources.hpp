#pragma once
/// @file
/// @brief What the machine has for a run, as the operating system reports it: the memory available (MemAvailable of
/// /proc/meminfo, or the cgroup's room when that is less), the free space of a file system (statvfs), and what this
/// process holds (VmRSS, VmHWM). For tests the environment variables SPH_MEMORY_AVAILABLE and SPH_DISK_AVAILABLE
/// (bytes) stand in for the machine's figures.
#include <cstdint>
#include <filesystem>
#include <string>

namespace sph::app {

/// @brief A figure and where it came from ("MemAvailable", "cgroup memory.max - memory.current",
/// "SPH_MEMORY_AVAILABLE", "statvfs of /path"). bytes < 0: unknown.
struct Available {
    double bytes = -1;
    std::string source;
};

/// @brief The memory a new allocation can take without swapping: the smaller of MemAvailable and the cgroup's
/// memory.max - memory.current (cgroup v2), or SPH_MEMORY_AVAILABLE when set.
Available memoryAvailable();
/// @brief Free bytes for an unprivileged user on the file system that holds `dir` (its nearest existing ancestor),
/// or SPH_DISK_AVAILABLE when set.
Available diskAvailable(const std::filesystem::path& dir);
/// @brief This process's resident memory now (VmRSS) and at its peak (VmHWM), in bytes (0 when unknown).
double residentBytes();
double peakResidentBytes();
/// @brief Bytes of the regular files under `dir` (0 when it does not exist).
double directoryBytes(const std::filesystem::path& dir);
/// @brief "812 MiB", "12.3 GiB", "640 kiB".
std::string formatBytes(double bytes);

} // namespace sph::app
