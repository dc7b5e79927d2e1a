#include "render_loop.h"

#include "progress_bar.h"
#include "random.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <thread>
#include <vector>

namespace caustic {

namespace {

constexpr int kTileSize = 16;

bool isValidRadiance(const Radiance& radiance)
{
    for (int c = 0; c < 3; ++c)
        if (!std::isfinite(radiance[c]) || radiance[c] < 0.0) return false;
    return true;
}

struct TileWork {
    const Camera& camera;
    const Integrator& integrator;
    const RenderSettings& settings;
    Film& film;
    int pass;
};

// Renders one tile of one pass; returns the number of bad samples.
std::uint64_t renderTile(const TileWork& work, int tileX, int tileY)
{
    const RenderSettings& s = work.settings;
    const int x1 = std::min(tileX + kTileSize, work.camera.width());
    const int y1 = std::min(tileY + kTileSize, work.camera.height());
    std::uint64_t badSamples = 0;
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
                        ++badSamples;
                    }
                }
                if (good > 0) pixel.add(sum / double(good));
            }
        }
    }
    return badSamples;
}

}  // namespace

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

    for (int pass = 0; pass < settings.passes; ++pass) {
        integrator.beginPass(pass, threadCount);
        const TileWork work{camera, integrator, settings, film, pass};
        std::atomic<int> nextTile{0};
        auto worker = [&]() {
            std::uint64_t badSamples = 0;
            RenderCounters& counters = threadCounters();
            const RenderCounters before = counters;
            for (int tile = nextTile++; tile < tilesPerPass; tile = nextTile++) {
                badSamples += renderTile(work, (tile % tilesX) * kTileSize, (tile / tilesX) * kTileSize);
                ++tilesDone;
            }
            std::lock_guard lock(reportMutex);
            report.badSamples += badSamples;
            report.counters.rays += counters.rays - before.rays;
            report.counters.truncatedPaths += counters.truncatedPaths - before.truncatedPaths;
        };
        std::vector<std::jthread> workers;
        for (int t = 1; t < threadCount; ++t) workers.emplace_back(worker);
        if (settings.showProgress) {
            // The calling thread draws the bar; the workers do the rendering.
            workers.emplace_back(worker);
            while (nextTile.load() < tilesPerPass) {
                progress.update(double(tilesDone.load()) / totalTiles);
                std::this_thread::sleep_for(std::chrono::milliseconds(100));
            }
        } else {
            worker();
        }
        workers.clear();  // joins
    }
    progress.finish();

    report.cameraSamples = std::uint64_t(camera.width()) * camera.height() * settings.passes *
                           settings.estimatesPerPass * settings.samplesPerEstimate;
    report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
}

}  // namespace caustic
