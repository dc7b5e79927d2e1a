#include "memory_estimate.h"

#include "film.h"

#include <sys/resource.h>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

namespace caustic {

namespace {

std::optional<std::uint64_t> readNumberFile(const char* path)
{
    std::ifstream in(path);
    std::string text;
    if (!(in >> text) || text == "max") return std::nullopt;
    try {
        return std::stoull(text);
    } catch (const std::exception&) {
        return std::nullopt;
    }
}

// /proc/meminfo's MemAvailable (what can be allocated without swapping), in bytes.
std::optional<std::uint64_t> kernelAvailable()
{
    std::ifstream in("/proc/meminfo");
    std::string key;
    std::uint64_t kilobytes = 0;
    std::string unit;
    while (in >> key >> kilobytes >> unit)
        if (key == "MemAvailable:") return kilobytes * 1024;
    return std::nullopt;
}

// The address space this process already uses (VmSize), to subtract from ulimit -v.
std::uint64_t addressSpaceInUse()
{
    std::ifstream in("/proc/self/status");
    std::string line;
    while (std::getline(in, line)) {
        if (line.rfind("VmSize:", 0) == 0) {
            std::istringstream fields(line.substr(7));
            std::uint64_t kilobytes = 0;
            fields >> kilobytes;
            return kilobytes * 1024;
        }
    }
    return 0;
}

}  // namespace

std::optional<std::uint64_t> availableMemoryBytes()
{
    std::optional<std::uint64_t> available = kernelAvailable();
    auto least = [&](std::uint64_t bytes) { available = available ? std::min(*available, bytes) : bytes; };
    // cgroup v2 (containers, systemd units): the limit minus what the group uses now.
    if (const auto limit = readNumberFile("/sys/fs/cgroup/memory.max")) {
        const auto used = readNumberFile("/sys/fs/cgroup/memory.current").value_or(0);
        least(*limit > used ? *limit - used : 0);
    }
    rlimit limit{};
    if (getrlimit(RLIMIT_AS, &limit) == 0 && limit.rlim_cur != RLIM_INFINITY) {
        const std::uint64_t used = addressSpaceInUse();
        least(limit.rlim_cur > used ? limit.rlim_cur - used : 0);
    }
    return available;
}

std::uint64_t filmMemoryBytes(long long width, long long height)
{
    // The film's statistics, and the PNG preview's 3 bytes a pixel (the EXR is written in
    // bands of 64 rows: 7 floats a pixel of one band).
    const auto pixels = static_cast<std::uint64_t>(width) * static_cast<std::uint64_t>(height);
    return pixels * (sizeof(PixelStatistics) + 3) + static_cast<std::uint64_t>(width) * 64 * 7 * sizeof(float);
}

std::string formatBytes(double bytes)
{
    char buffer[32];
    if (bytes >= 1e15)
        std::snprintf(buffer, sizeof buffer, "%.0f TB", bytes / 1e12);
    else if (bytes >= 1e12)
        std::snprintf(buffer, sizeof buffer, "%.3g TB", bytes / 1e12);
    else if (bytes >= 1e9)
        std::snprintf(buffer, sizeof buffer, "%.3g GB", bytes / 1e9);
    else
        std::snprintf(buffer, sizeof buffer, "%.3g MB", bytes / 1e6);
    return buffer;
}

}  // namespace caustic
