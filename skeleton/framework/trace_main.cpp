// The trace programs (trace, trace-reference, and one per submission): read a scene,
// render it with the chosen method, write the OpenEXR result and a PNG preview.
#include "cli_options.h"
#include "image_io.h"
#include "integrator_factory.h"
#include "not_implemented.h"
#include "render_loop.h"
#include "scene.h"
#include "scene_parser.h"

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#ifndef CAUSTIC_SOLUTION_NAME
#define CAUSTIC_SOLUTION_NAME "unknown"
#endif
#ifndef CAUSTIC_BUILD_ID
#define CAUSTIC_BUILD_ID "unknown"
#endif

namespace caustic {
namespace {

// Width and height from the command line and the camera's aspect ratio.
void resolveImageSize(const CommandLine& line, const CameraDescription& camera, int& width, int& height)
{
    const double aspect = camera.aspectRatio;
    width = line.width.value_or(line.height ? int(std::lround(*line.height * aspect)) : 256);
    height = line.height.value_or(std::max(1, int(std::lround(width / aspect))));
    if (camera.aspectRatioGiven && std::abs(double(width) / height - aspect) > 1.0 / std::min(width, height))
        throw std::runtime_error("--width " + std::to_string(width) + " --height " + std::to_string(height) +
                                 " does not match the camera's aspectratio " + std::to_string(aspect) +
                                 "; give only one of them, or change aspectratio in the scene");
}

// Writes the result. Never loses it: if OUT cannot be written, the film goes to a file in
// the temporary directory instead, and the message says where.
std::filesystem::path writeResult(const std::filesystem::path& output, const Film& film, const ImageMetadata& metadata)
{
    try {
        if (output.has_parent_path()) std::filesystem::create_directories(output.parent_path());
        writeFilmExr(output, film, metadata);
        return output;
    } catch (const std::exception& error) {
        const auto rescue =
            std::filesystem::temp_directory_path() / ("caustic-rescued-" + std::to_string(getpid()) + ".exr");
        std::cerr << "caustic: " << error.what() << "\n  the render is saved instead as " << rescue
                  << "\n  fix: choose a writable output path with -o\n";
        writeFilmExr(rescue, film, metadata);
        return rescue;
    }
}

int run(int argc, char** argv)
{
    const std::string programName = std::filesystem::path(argv[0]).filename().string();
    int exitCode = 0;
    const auto line = parseCommandLine(argc, argv, programName, exitCode);
    if (!line) return exitCode;

    const SceneDescription description = parseSceneFile(line->scenePath);
    const std::unique_ptr<Scene> scene = Scene::build(description);
    int width = 0, height = 0;
    resolveImageSize(*line, description.camera, width, height);
    const Camera camera(description.camera, width, height);

    const MethodPlan plan = planMethod(*line);
    std::unique_ptr<Integrator> integrator = makeIntegrator(*line, *scene);
    RenderSettings settings;
    settings.passes = plan.passes;
    settings.estimatesPerPass = plan.estimatesPerPass;
    settings.samplesPerEstimate = plan.samplesPerEstimate;
    settings.seed = line->seed;
    settings.threads = line->threads;
    settings.showProgress = !line->quiet;

    Film film(width, height);
    const RenderReport report = render(camera, *integrator, settings, film);

    ImageMetadata metadata;
    metadata.text["scene"] = line->scenePath;
    metadata.text["method"] = line->method;
    metadata.text["solution"] = CAUSTIC_SOLUTION_NAME;
    metadata.text["buildId"] = CAUSTIC_BUILD_ID;
    metadata.text["seed"] = std::to_string(line->seed);  // text: a double would round 64-bit seeds
    metadata.numbers["spp"] = double(plan.passes) * plan.estimatesPerPass * plan.samplesPerEstimate;
    metadata.numbers["independentEstimates"] = double(plan.passes) * plan.estimatesPerPass;
    metadata.numbers["passes"] = plan.passes;
    metadata.numbers["renderSeconds"] = report.seconds;
    metadata.numbers["badSamples"] = double(report.badSamples);
    metadata.numbers["truncatedPaths"] = double(report.counters.truncatedPaths);
    for (const auto& [name, value] : integrator->parameters()) metadata.numbers[name] = value;
    // The skeleton's stubs that this render reached: the grader reads "not implemented" here.
    std::string notImplemented;
    for (const std::string& task : notImplementedTasks()) notImplemented += (notImplemented.empty() ? "" : " ") + task;
    if (!notImplemented.empty()) metadata.text["notImplemented"] = notImplemented;

    const std::filesystem::path exrPath = writeResult(line->outputPath, film, metadata);
    const bool rescued = exrPath != std::filesystem::path(line->outputPath);
    std::filesystem::path pngPath = exrPath;
    pngPath.replace_extension(".png");
    writePngPreview(pngPath, film);

    if (report.badSamples > 0)
        std::cerr << "caustic: warning: " << report.badSamples
                  << " samples had NaN, infinite or negative radiance; they were left out of the image "
                     "(the count is in the EXR header as badSamples)\n";
    // Even with --quiet: a stub's black is not a result.
    if (const std::string summary = notImplementedSummary(); !summary.empty())
        std::cerr << "caustic: " << summary << '\n';
    if (!line->quiet) {
        std::printf("%s: %s, %dx%d, %s, %g spp in %.2f s (%.2f M samples/s, %.2f M rays/s)\n", programName.c_str(),
                    line->scenePath.c_str(), width, height, line->method.c_str(), metadata.numbers["spp"],
                    report.seconds, report.cameraSamples / report.seconds * 1e-6,
                    report.counters.rays / report.seconds * 1e-6);
        std::printf("  wrote %s\n  wrote %s\n", exrPath.c_str(), pngPath.c_str());
    }
    return rescued ? 3 : 0;  // 3: the image is safe, but not where it was asked for
}

}  // namespace
}  // namespace caustic

int main(int argc, char** argv)
{
    try {
        return caustic::run(argc, argv);
    } catch (const std::exception& error) {
        std::cerr << "caustic: " << error.what() << '\n';
        return 1;
    }
}
