#include "stability_render.h"

#include "camera.h"
#include "cli_options.h"
#include "integrator_factory.h"
#include "scene_parser.h"

#include <cmath>

namespace caustic::stability {

std::unique_ptr<Scene> loadStabilityScene(const std::string& name)
{
    return Scene::build(parseSceneFile(std::string(CAUSTIC_SOURCE_DIR) + "/tests/scenes/stability/" + name + ".ray"));
}

RenderResult renderWith(const Scene& scene, const MethodSetting& setting, int size, std::uint64_t seed, int threads)
{
    // The command line the trace program would parse, so the factory plans the render
    // exactly as `trace-reference --method ...` does.
    CommandLine line;
    line.method = setting.method;
    line.spp = setting.spp;
    if (setting.passes > 0) line.passes = setting.passes;
    line.seed = seed;
    line.globalPhotons = setting.globalPhotons;
    line.causticPhotons = setting.causticPhotons;
    line.nearestPhotons = setting.nearestPhotons;
    line.maxRadius = setting.maxRadius;
    line.gatherRays = setting.gatherRays;
    const MethodPlan plan = planMethod(line);
    const std::unique_ptr<Integrator> integrator = makeIntegrator(line, scene);

    RenderSettings settings;
    settings.passes = plan.passes;
    settings.estimatesPerPass = plan.estimatesPerPass;
    settings.samplesPerEstimate = plan.samplesPerEstimate;
    settings.seed = seed;
    settings.threads = threads;
    const Camera camera(scene.cameraDescription(), size, size);
    RenderResult result{Film(size, size), {}};
    result.report = render(camera, *integrator, settings, result.film);
    return result;
}

std::map<std::string, std::vector<int>> regionPixels(const Scene& scene, const std::vector<Region>& regions, int size)
{
    const Camera camera(scene.cameraDescription(), size, size);
    std::map<std::string, std::vector<int>> pixels;
    for (const Region& region : regions) {
        std::vector<int>& inside = pixels[region.name];
        for (int y = 0; y < size; ++y)
            for (int x = 0; x < size; ++x) {
                const double u = (x + 0.5) / size, v = (y + 0.5) / size;
                if (u < region.x0 || u >= region.x1 || v < region.y0 || v >= region.y1) continue;
                Hit hit;
                const bool found = scene.intersect(camera.generateRay(x + 0.5, y + 0.5), hit);
                if (!region.accepts || region.accepts(scene, found ? &hit : nullptr)) inside.push_back(y * size + x);
            }
    }
    return pixels;
}

Metrics measure(const RenderResult& result, const Film* reference,
                const std::map<std::string, std::vector<int>>& pixels)
{
    const Film& film = result.film;
    const int width = film.width(), height = film.height();
    Metrics metrics;
    metrics.badSamples = result.report.badSamples;
    metrics.truncatedPaths = result.report.counters.truncatedPaths;
    metrics.seconds = result.report.seconds;
    double squaredError = 0.0;
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const Radiance mean = film.pixel(x, y).mean();
            for (int c = 0; c < 3; ++c) {
                if (!std::isfinite(mean[c])) {
                    ++metrics.nonFinitePixels;
                    continue;
                }
                if (mean[c] < 0.0) ++metrics.negativePixels;
                metrics.maxPixel = std::max(metrics.maxPixel, mean[c]);
                if (reference) {
                    const double r = reference->pixel(x, y).mean()[c], d = mean[c] - r;
                    squaredError += d * d / (r * r + 0.01);
                }
            }
        }
    metrics.relMSE = squaredError / (3.0 * width * height);
    for (const auto& [name, indices] : pixels) {
        double sum = 0.0, variance = 0.0;
        for (int i : indices) {
            const PixelStatistics& pixel = film.pixel(i % width, i / width);
            const Radiance mean = pixel.mean(), varianceOfMean = pixel.varianceOfMean();
            sum += (mean[0] + mean[1] + mean[2]) / 3.0;
            // The channels are correlated (one path carries all three): bound the variance of
            // their mean by taking them as perfectly correlated.
            const double sd =
                (std::sqrt(varianceOfMean[0]) + std::sqrt(varianceOfMean[1]) + std::sqrt(varianceOfMean[2])) / 3.0;
            variance += sd * sd;
        }
        const double n = std::max<std::size_t>(1, indices.size());
        metrics.regionMean[name] = sum / n;
        metrics.regionStandardError[name] = std::sqrt(variance) / n;
    }
    return metrics;
}

double regionMax(const Film& film, const std::vector<int>& pixels)
{
    double largest = 0.0;
    for (int i : pixels) {
        const Radiance mean = film.pixel(i % film.width(), i / film.width()).mean();
        largest = std::max({largest, std::abs(mean[0]), std::abs(mean[1]), std::abs(mean[2])});
    }
    return largest;
}

}  // namespace caustic::stability
