#include "apps/resources.hpp"

#include <sys/statvfs.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;

namespace sph::app {
namespace {

// A byte count from the environment: a non-negative number (e.g. 1e9), else none.
bool fromEnvironment(const char* name, Available& out) {
    const char* v = std::getenv(name);
    if (!v || !*v) return false;
    char* end = nullptr;
    const double b = std::strtod(v, &end);
    if (end == v || *end != '\0' || !(b >= 0)) return false;
    out = {b, name};
    return true;
}

// "Key:   123 kB" of a /proc file, in bytes (-1: absent).
double procField(const char* file, const char* key) {
    std::ifstream in(file);
    std::string line;
    const std::string prefix = std::string(key) + ":";
    while (std::getline(in, line))
        if (line.rfind(prefix, 0) == 0) {
            std::istringstream s(line.substr(prefix.size()));
            double kb = -1;
            s >> kb;
            return kb * 1024;
        }
    return -1;
}

double readNumber(const fs::path& file) { // a cgroup file holding a number, or "max" (-1)
    std::ifstream in(file);
    std::string v;
    if (!(in >> v) || v == "max") return -1;
    char* end = nullptr;
    const double b = std::strtod(v.c_str(), &end);
    return end != v.c_str() ? b : -1;
}

// This process's cgroup v2 directory (the "0::/path" line of /proc/self/cgroup).
fs::path cgroupDir() {
    std::ifstream in("/proc/self/cgroup");
    std::string line;
    while (std::getline(in, line))
        if (line.rfind("0::", 0) == 0) return fs::path("/sys/fs/cgroup") / fs::path(line.substr(3)).relative_path();
    return "/sys/fs/cgroup";
}

} // namespace

Available memoryAvailable() {
    Available a;
    if (fromEnvironment("SPH_MEMORY_AVAILABLE", a)) return a;
    a = {procField("/proc/meminfo", "MemAvailable"), "MemAvailable of /proc/meminfo"};
    // The cgroup's room: every level up to the root may limit it.
    for (fs::path dir = cgroupDir();; dir = dir.parent_path()) {
        const double max = readNumber(dir / "memory.max"), current = readNumber(dir / "memory.current");
        if (max >= 0 && current >= 0 && (a.bytes < 0 || max - current < a.bytes))
            a = {std::max(0.0, max - current), "cgroup " + (dir / "memory.max").string() + " - memory.current"};
        if (dir == "/sys/fs/cgroup" || dir == dir.parent_path() || dir.empty()) break;
    }
    return a;
}

Available diskAvailable(const fs::path& dir) {
    Available a;
    if (fromEnvironment("SPH_DISK_AVAILABLE", a)) return a;
    std::error_code ec;
    fs::path p = fs::absolute(dir, ec);
    while (!p.empty() && !fs::exists(p, ec) && p != p.parent_path())
        p = p.parent_path();
    struct statvfs s {};
    if (::statvfs(p.c_str(), &s) != 0) return a;
    return {static_cast<double>(s.f_bavail) * static_cast<double>(s.f_frsize), "statvfs of " + p.string()};
}

double residentBytes() {
    return std::max(0.0, procField("/proc/self/status", "VmRSS"));
}

double peakResidentBytes() {
    return std::max(0.0, procField("/proc/self/status", "VmHWM"));
}

double directoryBytes(const fs::path& dir) {
    double bytes = 0;
    std::error_code ec;
    for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
        if (it->is_regular_file(ec)) bytes += static_cast<double>(it->file_size(ec));
    return bytes;
}

std::string formatBytes(double b) {
    char buf[32];
    const char* units[] = {"B", "kiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (b >= 1024 && u < 4)
        b /= 1024, ++u;
    std::snprintf(buf, sizeof buf, b < 10 && u > 0 ? "%.2f %s" : b < 100 && u > 0 ? "%.1f %s" : "%.0f %s", b, units[u]);
    return buf;
}

} // namespace sph::app
