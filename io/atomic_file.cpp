#include "io/atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "core/error.hpp"

namespace sph {

namespace fs = std::filesystem;

fs::path temporaryPath(const fs::path& target) {
    fs::path tmp = target;
    tmp += ".tmp." + std::to_string(::getpid());
    return tmp;
}

void syncPath(const fs::path& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error("cannot open '" + path.string() + "' to flush it to disk: " + std::strerror(errno));
    const int rc = ::fsync(fd);
    const int err = errno;
    ::close(fd);
    // Directories on some file systems refuse fsync (EINVAL): nothing to flush there.
    if (rc != 0 && err != EINVAL) throw Error("cannot flush '" + path.string() + "' to disk: " + std::strerror(err));
}

void writeAtomically(const fs::path& target, const std::function<void(const fs::path&)>& write, bool durable) {
    const fs::path dir = target.parent_path();
    std::error_code ec;
    if (!dir.empty()) {
        fs::create_directories(dir, ec);
        if (ec)
            throw Error("'" + target.string() + "': cannot create directory '" + dir.string() + "': " + ec.message());
    }
    if (fs::is_directory(target, ec))
        throw Error("'" + target.string() + "' is a directory: cannot create a file of that name");
    const fs::path tmp = temporaryPath(target);
    try {
        write(tmp);
        if (durable) syncPath(tmp);
        fs::rename(tmp, target, ec);
        if (ec)
            throw Error("'" + target.string() + "': cannot rename the temporary '" + tmp.string() +
                        "' over it: " + ec.message());
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
    if (durable) syncPath(dir.empty() ? fs::path(".") : dir); // the rename itself
}

} // namespace sph
