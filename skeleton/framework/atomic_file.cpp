#include "atomic_file.h"

#include "interruption.h"

#include <fcntl.h>
#include <unistd.h>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <stdexcept>
#include <system_error>

namespace caustic {

namespace {

// Unique among processes (pid), threads and calls (counter) and containers sharing a
// directory (the clock): ".out.exr.tmp-1234-5678-0".
std::filesystem::path temporaryPathFor(const std::filesystem::path& path)
{
    static std::atomic<unsigned> counter{0};
    const auto ticks = std::chrono::steady_clock::now().time_since_epoch().count();
    std::string name(1, '.');  // not "." + temporary: GCC 12 -O3 warns falsely (bug 105329)
    name += path.filename().string();
    name +=
        ".tmp-" + std::to_string(getpid()) + "-" + std::to_string(ticks % 1000000007) + "-" + std::to_string(counter++);
    return path.parent_path() / name;
}

// The data must be on the disk before the rename makes it visible, or a crash right after
// could leave an empty file under the final name (ext4's delayed allocation).
void flushToDisk(const std::filesystem::path& path)
{
    const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw std::system_error(errno, std::generic_category(), "cannot reopen " + path.string());
    const int status = fsync(fd);
    const int error = errno;
    close(fd);
    // EINVAL/EROFS: a file system without fsync (a pipe, /proc); nothing more can be done.
    if (status != 0 && error != EINVAL && error != EROFS)
        throw std::system_error(error, std::generic_category(), "cannot flush " + path.string() + " to disk");
}

}  // namespace

void writeFileAtomically(const std::filesystem::path& requested,
                         const std::function<void(const std::filesystem::path& temporary)>& write)
{
    std::error_code ignored;
    const std::filesystem::path path =
        std::filesystem::is_symlink(requested, ignored) ? std::filesystem::weakly_canonical(requested) : requested;
    const std::filesystem::path temporary = temporaryPathFor(path);
    const TemporaryFileGuard guard(temporary);
    try {
        write(temporary);
        flushToDisk(temporary);
        std::error_code error;
        std::filesystem::rename(temporary, path, error);
        if (error) throw std::runtime_error("cannot replace " + path.string() + ": " + error.message());
    } catch (...) {
        std::filesystem::remove(temporary, ignored);
        throw;
    }
}

}  // namespace caustic
