// How much memory a render will need, and how much there is: checked before the film and
// the photon maps are allocated, so that a size the machine cannot hold is refused with the
// figures instead of ending in a bare std::bad_alloc (or the kernel's OOM killer) mid-render.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace caustic {

// Bytes this process may still allocate: the least of the memory the kernel reports as
// available, the container's (cgroup) limit left over and the address-space limit
// (ulimit -v) left over. Nothing when none of them can be read.
std::optional<std::uint64_t> availableMemoryBytes();

// Bytes for the film of a width x height render and for writing its files.
std::uint64_t filmMemoryBytes(long long width, long long height);

// "1.2 GB", "340 MB": a size for a message.
std::string formatBytes(double bytes);

}  // namespace caustic
