// The render loop: passes, tiles, threads, random streams, the film.
#pragma once

#include "camera.h"
#include "film.h"
#include "integrator.h"
#include "render_counters.h"

#include <cstdint>

namespace caustic {

struct RenderSettings {
    int passes = 1;  // independent passes (integrator.beginPass before each)
    int estimatesPerPass = 1;  // independent estimates per pixel in one pass
    int samplesPerEstimate = 1;  // camera samples averaged into one estimate
    std::uint64_t seed = 0;
    int threads = 0;  // 0: all cores
    bool showProgress = false;  // progress bar with ETA on stderr
};

struct RenderReport {
    double seconds = 0.0;
    std::uint64_t cameraSamples = 0;
    std::uint64_t badSamples = 0;  // NaN, infinite or negative radiance: counted, left out
    RenderCounters counters;
};

// Renders into `film`. Each camera sample draws from its own stream, keyed by (seed,
// pixel, global sample index), and each pixel's estimates are added in a fixed order, so
// the film is bit-identical for any thread count.
RenderReport render(const Camera& camera, Integrator& integrator, const RenderSettings& settings, Film& film);

// The number of worker threads `threads` asks for (0 means all cores).
int resolveThreadCount(int threads);

}  // namespace caustic
