// The trace programs (trace, trace-reference, and one per submission): read a scene,
// render it with the chosen method, write the OpenEXR result and a PNG preview.
//
// Every exit status means one thing (cli_options.cpp, kExitCodeHelp, printed by --help):
// 0 written, 1 failed before anything was written, 2 usage error, 3 written elsewhere than
// -o, 4 interrupted (what was done is written), 5 lost (could not be written anywhere).
#include "cli_options.h"
#include "exr_info.h"
#include "image_io.h"
#include "integrator_factory.h"
#include "interruption.h"
#include "memory_estimate.h"
#include "not_implemented.h"
#include "output_files.h"
#include "ray_tracer.h"
#include "render_loop.h"
#include "scene.h"
#include "scene_checks.h"
#include "scene_parser.h"
#include "terminal_text.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <new>

#ifndef CAUSTIC_SOLUTION_NAME
#define CAUSTIC_SOLUTION_NAME "unknown"
#endif
#ifndef CAUSTIC_BUILD_ID
#define CAUSTIC_BUILD_ID "unknown"
#endif

namespace caustic {
namespace {

enum ExitCode { kWritten = 0, kFailed = 1, kUsage = 2, kRescued = 3, kInterrupted = 4, kLost = 5 };

// What the program is doing, for the message when memory runs out.
const char* currentPhase = "starting";

// A share of the paths cut at the depth cap above which the image is visibly darker and
// the render much slower than it should be (cornell-spheres: about 1e-6 of the samples).
constexpr double kTruncatedShareToWarn = 0.001;

void warn(const std::string& message)
{
    std::cerr << printableMessage("caustic: warning: " + message) << '\n';
}

std::string numberText(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

// Refuses, with the figures, a render that cannot fit in memory: better now than a
// bad_alloc (or the kernel's OOM killer) after minutes of work.
void requireMemory(double bytes, const std::string& what)
{
    const auto available = availableMemoryBytes();
    if (!available || bytes <= double(*available)) return;
    throw std::runtime_error(what + " needs about " + formatBytes(bytes) + " of memory, and about " +
                             formatBytes(double(*available)) + " is available");
}

// Film-wide facts for the header: are the variances known, do the counts differ?
struct FilmSummary {
    std::uint32_t fewestEstimates = std::numeric_limits<std::uint32_t>::max();
    std::uint32_t mostEstimates = 0;
    long long varianceOverflows = 0;  // pixels whose variance is beyond a 32-bit float
};

FilmSummary summarise(const Film& film)
{
    FilmSummary summary;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const PixelStatistics& pixel = film.pixel(x, y);
            summary.fewestEstimates = std::min(summary.fewestEstimates, pixel.count);
            summary.mostEstimates = std::max(summary.mostEstimates, pixel.count);
            if (maxComponent(pixel.varianceOfMean()) > std::numeric_limits<float>::max()) ++summary.varianceOverflows;
        }
    return summary;
}

std::string joined(const std::vector<std::string>& lines)
{
    std::string text;
    for (const std::string& line : lines) text += (text.empty() ? "" : "\n") + line;
    return text;
}

int run(int argc, char** argv)
{
    const std::string programName = std::filesystem::path(argv[0]).filename().string();
    int exitCode = 0;
    const auto line = parseCommandLine(argc, argv, programName, exitCode);
    if (!line) return exitCode;
    if (!line->infoPath.empty()) {
        currentPhase = "reading the image";
        std::cout << describeExr(line->infoPath);
        return kWritten;
    }
    if (const std::string problem = outputPathProblem(line->outputPath, line->scenePath); !problem.empty()) {
        std::cerr << printableText(programName) << ": " << printableText(problem) << '\n';
        return kUsage;
    }

    currentPhase = "reading the scene";
    std::error_code sizeError;
    // About 7 bytes of memory per byte of scene text (measured on 17.6 MB of shapes with
    // materials; terse files need more, and then the bad_alloc handler in main() speaks).
    if (const auto bytes = std::filesystem::file_size(line->scenePath, sizeError); !sizeError)
        requireMemory(double(bytes) * 10.0,
                      "reading " + printableText(line->scenePath) + " (" + formatBytes(double(bytes)) + ")");
    const SceneDescription description = parseSceneFile(line->scenePath);
    checkSceneForMethod(description, line->method);
    currentPhase = "building the scene";
    const std::unique_ptr<Scene> scene = Scene::build(description);
    int width = 0, height = 0;
    resolveImageSize(line->width, line->height, description.camera, kMaxImageSide, width, height);
    requireMemory(double(filmMemoryBytes(width, height)),
                  "an image of " + std::to_string(width) + " x " + std::to_string(height) + " pixels");
    const Camera camera(description.camera, width, height);

    const MethodPlan plan = planMethod(*line);
    const int threads = resolveThreadCount(line->threads);
    // A pilot of a few thousand photons costs milliseconds; only worth it for large maps.
    if (line->method == "photon" && double(line->globalPhotons + line->causticPhotons) * 500.0 > 1e9)
        requireMemory(photonMemoryEstimate(*scene, line->globalPhotons, line->causticPhotons, line->seed, threads) +
                          double(filmMemoryBytes(width, height)),
                      "--global-photons " + std::to_string(line->globalPhotons) + " --caustic-photons " +
                          std::to_string(line->causticPhotons) + " (the photon maps of a pass, and the image)");
    std::unique_ptr<Integrator> integrator = makeIntegrator(*line, *scene);
    const double independentEstimates = double(plan.passes) * plan.estimatesPerPass;

    std::vector<std::string> warnings = sceneWarnings(description, *scene, line->method);
    if (independentEstimates < 2)
        warnings.push_back("each pixel gets one independent estimate (" +
                           std::string(line->method == "photon" || line->passes ? "--passes 1" : "--spp 1") +
                           "), so its variance is unknown, not zero: the variance channels hold 0 and the header says "
                           "varianceKnown = 0, which a grader refuses; use at least 2");
    for (const std::string& warning : warnings) warn(warning);

    RenderSettings settings;
    settings.passes = plan.passes;
    settings.estimatesPerPass = plan.estimatesPerPass;
    settings.samplesPerEstimate = plan.samplesPerEstimate;
    settings.seed = line->seed;
    settings.threads = line->threads;
    settings.showProgress = !line->quiet;
    settings.stop = &interruptRequested();
    if (line->method == "photon") settings.preparationStage = "tracing photons";

    currentPhase = "allocating the image";
    Film film(width, height);
    installInterruptHandlers();
    currentPhase = "rendering";
    const RenderReport report = render(camera, *integrator, settings, film);

    const FilmSummary summary = summarise(film);
    // Unknown with fewer than 2 estimates, and where a float cannot hold the variance.
    const bool varianceKnown = summary.fewestEstimates >= 2 && summary.varianceOverflows == 0;
    const double truncatedShare =
        report.cameraSamples > 0 ? double(report.counters.truncatedPaths) / double(report.cameraSamples) : 0.0;
    std::vector<std::string> renderWarnings;  // what the render showed
    if (truncatedShare > kTruncatedShareToWarn)
        renderWarnings.push_back(
            std::to_string(report.counters.truncatedPaths) + " paths (" + numberText(100.0 * truncatedShare) +
            "% of the " + std::to_string(report.cameraSamples) + " camera samples) were cut at the depth cap of " +
            std::to_string(RayTracer::kMaxDepth) +
            " bounces: their light is missing and the render is slow; is the camera or a light "
            "inside a closed mirror or glass object? (truncatedPaths in the header)");
    if (report.badSamples > 0)
        renderWarnings.push_back(
            std::to_string(report.badSamples) +
            " samples had NaN, infinite or negative radiance, or radiance beyond a 32-bit float; they "
            "were left out of the image (badSamples in the header); the first: " +
            report.firstBadSample.describe() + " (seed " + std::to_string(line->seed) + ")");
    if (summary.varianceOverflows > 0)
        renderWarnings.push_back(std::to_string(summary.varianceOverflows) +
                                 " pixels have a variance beyond a 32-bit float: it is stored as infinity, and the "
                                 "header says varianceKnown = 0");
    for (const std::string& warning : renderWarnings) warn(warning);
    warnings.insert(warnings.end(), renderWarnings.begin(), renderWarnings.end());

    ImageMetadata metadata;
    metadata.text["scene"] = line->scenePath;
    metadata.text["method"] = line->method;
    metadata.text["solution"] = CAUSTIC_SOLUTION_NAME;
    metadata.text["buildId"] = CAUSTIC_BUILD_ID;
    metadata.text["seed"] = std::to_string(line->seed);  // text: a double would round 64-bit seeds
    metadata.numbers["spp"] = double(plan.passes) * plan.estimatesPerPass * plan.samplesPerEstimate;
    metadata.numbers["independentEstimates"] = independentEstimates;
    metadata.numbers["passes"] = plan.passes;
    metadata.numbers["renderSeconds"] = report.seconds;
    metadata.numbers["badSamples"] = double(report.badSamples);
    metadata.numbers["truncatedPaths"] = double(report.counters.truncatedPaths);
    metadata.numbers["cameraSamples"] = double(report.cameraSamples);
    // 0 when some pixel has fewer than 2 independent estimates, or a variance beyond a float.
    metadata.numbers["varianceKnown"] = varianceKnown ? 1.0 : 0.0;
    // 1 when a signal stopped the render: pixels differ in their counts (channel estimates).
    metadata.numbers["interrupted"] = report.interrupted ? 1.0 : 0.0;
    if (report.firstBadSample.found()) metadata.text["firstBadSample"] = report.firstBadSample.describe();
    if (!warnings.empty()) metadata.text["warnings"] = joined(warnings);
    for (const auto& [name, value] : integrator->parameters()) metadata.numbers[name] = value;
    // The skeleton's stubs that this render reached: the grader reads "not implemented" here.
    std::string notImplemented;
    for (const std::string& task : notImplementedTasks()) notImplemented += (notImplemented.empty() ? "" : " ") + task;
    if (!notImplemented.empty()) metadata.text["notImplemented"] = notImplemented;

    // Even with --quiet: a stub's black is not a result.
    if (const std::string summaryLine = notImplementedSummary(); !summaryLine.empty())
        std::cerr << "caustic: " << summaryLine << '\n';

    if (report.interrupted && report.cameraSamples == 0) {
        std::cerr << "caustic: interrupted before any tile was rendered: nothing was written, and "
                  << printableText(line->outputPath) << " was left as it was\n";
        return kInterrupted;
    }
    currentPhase = "writing the image";
    WrittenResult written;
    try {
        written = writeResult(
            line->outputPath, film, metadata,
            summary.fewestEstimates != summary.mostEstimates || summary.mostEstimates != independentEstimates);
    } catch (const ResultLostError& error) {
        std::cerr << printableMessage(std::string("caustic: ") + error.what()) << '\n';
        return kLost;
    }
    // Said only now that it has happened.
    if (written.rescued)
        std::cerr << printableMessage("caustic: " + written.outputError) << "\n  the render is saved instead as "
                  << printableText(written.exr.string()) << "\n  fix: choose a writable output path with -o\n";
    if (!written.pngError.empty())
        warn(written.pngError + "; only the preview is missing: the result, " + written.exr.string() + ", was written");
    if (report.interrupted)
        std::cerr << "caustic: the render was interrupted after " << report.cameraSamples << " of "
                  << std::uint64_t(double(width) * height * metadata.numbers["spp"])
                  << " camera samples; the image holds what was done (interrupted = 1 in the header, each "
                     "pixel's number of estimates in the channel 'estimates')\n";

    if (!line->quiet) {
        const std::string samples = plan.passes > 1
                                        ? std::to_string(plan.passes) + " passes x " +
                                              std::to_string(plan.samplesPerEstimate * plan.estimatesPerPass) + " spp"
                                        : numberText(metadata.numbers["spp"]) + " spp";
        const std::string rays = line->method == "photon" ? "M rays/s: camera, shadow and gathering rays; photon "
                                                            "tracing is not counted"
                                                          : "M rays/s";
        std::printf("%s: %s, %dx%d, %s, %s in %.2f s (%.2f M samples/s, %.2f %s)\n", printableText(programName).c_str(),
                    printableText(line->scenePath).c_str(), width, height, line->method.c_str(), samples.c_str(),
                    report.seconds, double(report.cameraSamples) / report.seconds * 1e-6,
                    double(report.counters.rays) / report.seconds * 1e-6, rays.c_str());
        const auto parameters = integrator->parameters();
        auto parameter = [&](const char* name) {
            const auto found = parameters.find(name);
            return found == parameters.end() ? std::string("?") : numberText(found->second);
        };
        if (line->method == "photon")
            std::printf(
                "  photons per pass: %s global and %s caustic emitted; stored in the last pass: %s global, %s "
                "caustic; photon tracing took %.2f s of the %.2f s\n",
                parameter("globalPhotons").c_str(), parameter("causticPhotons").c_str(),
                parameter("storedGlobalPhotonsLastPass").c_str(), parameter("storedCausticPhotonsLastPass").c_str(),
                parameters.count("photonSeconds") ? parameters.at("photonSeconds") : 0.0, report.seconds);
        std::printf("  wrote %s\n", printableText(written.exr.string()).c_str());
        if (written.pngError.empty()) std::printf("  wrote %s\n", printableText(written.png.string()).c_str());
    }
    if (report.interrupted) return kInterrupted;
    return written.rescued ? kRescued : kWritten;
}

}  // namespace
}  // namespace caustic

int main(int argc, char** argv)
{
    try {
        return caustic::run(argc, argv);
    } catch (const std::bad_alloc&) {
        std::cerr << "caustic: out of memory while " << caustic::currentPhase
                  << "; nothing was written (a smaller image, fewer photons or a smaller scene would fit)\n";
        return caustic::kFailed;
    } catch (const std::exception& error) {
        std::cerr << caustic::printableMessage(std::string("caustic: ") + error.what()) << '\n';
        return caustic::kFailed;
    }
}
