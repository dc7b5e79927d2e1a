// The render loop: passes, tiles, threads, random streams, the film.
#pragma once

#include "camera.h"
#include "film.h"
#include "integrator.h"
#include "render_counters.h"

#include <atomic>
#include <cstdint>
#include <string>

namespace caustic {

struct RenderSettings {
    int passes = 1;  // independent passes (integrator.beginPass before each)
    int estimatesPerPass = 1;  // independent estimates per pixel in one pass
    int samplesPerEstimate = 1;  // camera samples averaged into one estimate
    std::uint64_t seed = 0;
    int threads = 0;  // 0: all cores
    bool showProgress = false;  // progress bar with ETA on stderr
    // When set and it becomes true, no new tile is started: the tiles in flight are
    // finished and render() returns with `interrupted` (interruption.h sets it on Ctrl-C).
    const std::atomic<bool>* stop = nullptr;
    // What integrator.beginPass does, for the progress bar ("tracing photons"); "" when it
    // does nothing worth showing.
    std::string preparationStage;
};

// A sample the film could not take: radiance NaN, infinite, negative, or too large for the
// EXR's 32-bit floats (above 3.4e38). The first is the one with the lowest (pixel index,
// sample index), so it is the same for any thread count.
struct BadSample {
    int x = -1, y = -1;  // the pixel; -1 when there was none
    std::uint64_t sampleIndex = 0;  // the sample's index in the pixel (the random stream's key)
    int channel = 0;  // 0, 1, 2: R, G, B, the first channel that was bad
    double value = 0.0;  // that channel's value

    bool found() const { return x >= 0; }
    std::string describe() const;  // "pixel (3, 7), sample 12: NaN in the green channel"
};

struct RenderReport {
    double seconds = 0.0;
    std::uint64_t cameraSamples = 0;  // the camera samples taken (fewer when interrupted)
    std::uint64_t badSamples = 0;  // NaN, infinite, negative or too large: counted, left out
    BadSample firstBadSample;
    bool interrupted = false;  // settings.stop ended the render early
    int passesStarted = 0;  // passes whose tiles were (at least partly) rendered
    RenderCounters counters;
};

// Renders into `film`. Each camera sample draws from its own stream, keyed by (seed,
// pixel, global sample index), and each pixel's estimates are added in a fixed order, so
// the film is bit-identical for any thread count.
RenderReport render(const Camera& camera, Integrator& integrator, const RenderSettings& settings, Film& film);

// The number of worker threads `threads` asks for (0 means all cores).
int resolveThreadCount(int threads);

}  // namespace caustic
