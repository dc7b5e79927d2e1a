// Per-thread event counters the render loop adds up and reports: rays traced, paths cut
// at the depth cap. Thread-local so that the hot path never touches shared memory.
#pragma once

#include <cstdint>

namespace caustic {

struct RenderCounters {
    std::uint64_t rays = 0;  // closest-hit and shadow rays
    std::uint64_t truncatedPaths = 0;  // paths that reached RayTracer::kMaxDepth

    RenderCounters& operator+=(const RenderCounters& other)
    {
        rays += other.rays;
        truncatedPaths += other.truncatedPaths;
        return *this;
    }
};

// This thread's counters (an inline thread_local: one TLS access, no call, on the hot path).
inline thread_local RenderCounters threadRenderCounters;
inline RenderCounters& threadCounters()
{
    return threadRenderCounters;
}

}  // namespace caustic
