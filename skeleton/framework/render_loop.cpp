#include "render_loop.h"

#include "progress_bar.h"
#include "random.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <exception>
#include <functional>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <system_error>
#include <thread>
#include <vector>

namespace caustic {

namespace {

constexpr int kTileSize = 16;
// The EXR stores 32-bit floats: a larger sample would be written as infinity.
constexpr double kLargestFloat = std::numeric_limits<float>::max();

// Written so that NaN fails too (every comparison with NaN is false).
bool isValidRadiance(const Radiance& radiance)
{
    return radiance.x >= 0.0 && radiance.x <= kLargestFloat && radiance.y >= 0.0 && radiance.y <= kLargestFloat &&
           radiance.z >= 0.0 && radiance.z <= kLargestFloat;
}

// Whether `a` comes before `b` in (pixel, sample) order; a sample not found comes last.
bool comesBefore(const BadSample& a, const BadSample& b)
{
    if (!b.found()) return a.found();
    if (!a.found()) return false;
    if (a.y != b.y) return a.y < b.y;
    if (a.x != b.x) return a.x < b.x;
    return a.sampleIndex < b.sampleIndex;
}

BadSample describeBadSample(int x, int y, std::uint64_t sampleIndex, const Radiance& radiance)
{
    BadSample bad{x, y, sampleIndex, 0, radiance.x};
    for (int c = 0; c < 3; ++c) {
        if (!(radiance[c] >= 0.0 && radiance[c] <= kLargestFloat)) {
            bad.channel = c;
            bad.value = radiance[c];
            break;
        }
    }
    return bad;
}

struct TileWork {
    const Camera& camera;
    const Integrator& integrator;
    const RenderSettings& settings;
    Film& film;
    int pass;
};

struct TileTally {
    std::uint64_t badSamples = 0;
    BadSample firstBadSample;
    std::uint64_t cameraSamples = 0;
};

// Renders one tile of one pass into the film, and adds to the tally.
void renderTile(const TileWork& work, int tileX, int tileY, TileTally& tally)
{
    const RenderSettings& s = work.settings;
    const int x1 = std::min(tileX + kTileSize, work.camera.width());
    const int y1 = std::min(tileY + kTileSize, work.camera.height());
    BadSample tileFirstBad;
    for (int y = tileY; y < y1; ++y) {
        for (int x = tileX; x < x1; ++x) {
            const std::uint64_t pixelIndex = std::uint64_t(y) * work.camera.width() + x;
            PixelStatistics& pixel = work.film.pixel(x, y);
            for (int e = 0; e < s.estimatesPerPass; ++e) {
                Radiance sum(0.0);
                int good = 0;
                for (int m = 0; m < s.samplesPerEstimate; ++m) {
                    const std::uint64_t sampleIndex =
                        (std::uint64_t(work.pass) * s.estimatesPerPass + e) * s.samplesPerEstimate + m;
                    RandomStream stream = makeStream(s.seed, StreamDomain::CameraSample, pixelIndex, sampleIndex);
                    ScopedRandomStream installed(stream);
                    // Box filter: a uniform position in the pixel's square.
                    const double px = x + stream.nextDouble();
                    const double py = y + stream.nextDouble();
                    const Radiance radiance = work.integrator.cameraRadiance(work.camera.generateRay(px, py));
                    if (isValidRadiance(radiance)) {
                        sum += radiance;
                        ++good;
                    } else {
                        // Pixels and samples come in increasing order: the tile's first is kept.
                        ++tally.badSamples;
                        if (!tileFirstBad.found()) tileFirstBad = describeBadSample(x, y, sampleIndex, radiance);
                    }
                }
                if (good > 0) pixel.add(sum / double(good));
            }
        }
    }
    if (comesBefore(tileFirstBad, tally.firstBadSample)) tally.firstBadSample = tileFirstBad;
    tally.cameraSamples += std::uint64_t(x1 - tileX) * std::uint64_t(y1 - tileY) * std::uint64_t(s.estimatesPerPass) *
                           s.samplesPerEstimate;
}

// Runs `prepare` (the integrator's beginPass) while the calling thread keeps the progress
// bar moving, so that a long photon-tracing phase shows as such.
void prepareWithProgress(const std::function<void()>& prepare, ProgressBar& progress, double fraction,
                         const std::string& stage)
{
    std::mutex mutex;
    std::condition_variable finished;
    bool done = false;
    std::exception_ptr failure;
    std::jthread preparing([&] {
        try {
            prepare();
        } catch (...) {
            failure = std::current_exception();
        }
        std::lock_guard lock(mutex);
        done = true;
        finished.notify_one();
    });
    std::unique_lock lock(mutex);
    do {
        progress.update(fraction, stage);
    } while (!finished.wait_for(lock, std::chrono::milliseconds(100), [&] { return done; }));
    lock.unlock();
    preparing.join();
    if (failure) std::rethrow_exception(failure);
}

}  // namespace

std::string BadSample::describe() const
{
    static const char* const kChannels[3] = {"red", "green", "blue"};
    char number[32];
    std::snprintf(number, sizeof number, "%.6g", value);
    const std::string what = std::isnan(value)   ? "NaN"
                             : std::isinf(value) ? (value > 0 ? "+infinity" : "-infinity")
                             : value < 0.0       ? "negative radiance " + std::string(number)
                                                 : "radiance " + std::string(number) + ", beyond a 32-bit float";
    return "pixel (" + std::to_string(x) + ", " + std::to_string(y) + "), sample " + std::to_string(sampleIndex) +
           ": " + what + " in the " + kChannels[channel] + " channel";
}

int resolveThreadCount(int threads)
{
    if (threads > 0) return threads;
    return std::max(1u, std::thread::hardware_concurrency());
}

RenderReport render(const Camera& camera, Integrator& integrator, const RenderSettings& settings, Film& film)
{
    const auto start = std::chrono::steady_clock::now();
    const int threadCount = resolveThreadCount(settings.threads);
    const int tilesX = (camera.width() + kTileSize - 1) / kTileSize;
    const int tilesY = (camera.height() + kTileSize - 1) / kTileSize;
    const int tilesPerPass = tilesX * tilesY;
    const long long totalTiles = (long long)tilesPerPass * settings.passes;

    RenderReport report;
    std::mutex reportMutex;
    std::atomic<long long> tilesDone{0};
    ProgressBar progress(settings.showProgress, "render");
    auto stopRequested = [&] { return settings.stop && settings.stop->load(std::memory_order_relaxed); };
    auto stage = [&](int pass, const std::string& what) {
        return settings.passes > 1
                   ? "pass " + std::to_string(pass + 1) + "/" + std::to_string(settings.passes) + ", " + what
                   : what;
    };

    for (int pass = 0; pass < settings.passes && !stopRequested(); ++pass) {
        auto prepare = [&] { integrator.beginPass(pass, threadCount); };
        if (progress.enabled() && !settings.preparationStage.empty())
            prepareWithProgress(prepare, progress, double(tilesDone.load()) / totalTiles,
                                stage(pass, settings.preparationStage));
        else
            prepare();
        if (stopRequested()) break;
        ++report.passesStarted;

        const TileWork work{camera, integrator, settings, film, pass};
        std::atomic<int> nextTile{0};
        std::atomic<bool> abandon{false};  // a worker failed: the others stop too
        std::exception_ptr failure;
        auto worker = [&]() {
            TileTally tally;
            RenderCounters& counters = threadCounters();
            const RenderCounters before = counters;
            try {
                for (int tile = nextTile++; tile < tilesPerPass; tile = nextTile++) {
                    if (stopRequested() || abandon.load(std::memory_order_relaxed)) break;
                    renderTile(work, (tile % tilesX) * kTileSize, (tile / tilesX) * kTileSize, tally);
                    ++tilesDone;
                }
            } catch (...) {
                abandon = true;
                std::lock_guard lock(reportMutex);
                if (!failure) failure = std::current_exception();
            }
            std::lock_guard lock(reportMutex);
            report.badSamples += tally.badSamples;
            if (comesBefore(tally.firstBadSample, report.firstBadSample)) report.firstBadSample = tally.firstBadSample;
            report.cameraSamples += tally.cameraSamples;
            report.counters.rays += counters.rays - before.rays;
            report.counters.truncatedPaths += counters.truncatedPaths - before.truncatedPaths;
        };
        std::vector<std::jthread> workers;
        try {
            for (int t = 1; t < threadCount; ++t) workers.emplace_back(worker);
            if (settings.showProgress) workers.emplace_back(worker);
        } catch (const std::system_error& error) {
            abandon = true;
            workers.clear();  // joins the ones that started
            throw std::runtime_error("cannot start " + std::to_string(threadCount) + " render threads (" +
                                     error.what() + "); ask for fewer with --threads");
        }
        if (settings.showProgress) {
            // The calling thread draws the bar; the workers do the rendering.
            while (nextTile.load() < tilesPerPass && !stopRequested() && !abandon.load()) {
                progress.update(double(tilesDone.load()) / totalTiles, stage(pass, "rendering"));
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        } else {
            worker();
        }
        workers.clear();  // joins
        if (failure) std::rethrow_exception(failure);
    }
    progress.finish();

    report.interrupted = stopRequested() && tilesDone.load() < totalTiles;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace caustic
