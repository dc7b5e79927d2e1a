// ratio-map TEST.exr REFERENCE.exr SCENE.ray [--png RATIO.png] [--range R] [--block B] [--margin M]
//
// Where and by how much TEST differs from REFERENCE, surface by surface: for every
// primitive of SCENE that the camera sees, the ratio of TEST's to REFERENCE's mean radiance
// over the pixels that lie wholly on it (all of a pixel's 2 x 2 sub-positions hit it, so
// edges and the light's rim are left out; with --margin, so are the pixels of a square that
// come within M metres of its edges), per channel and over the channels; and,
// with --png, a ratio map: the luminance ratio of B x B blocks (default 4) as a colour,
// white where the images agree, red where TEST is brighter, blue where it is darker, full
// colour at a ratio of 1 +- R (default 0.1); black where the reference is black. A bar along
// the bottom runs from 1 - R (left) through 1 to 1 + R (right).
//
// Made for the handout's figure of what a correct photon-mapped image looks like against
// the path-traced reference (handouts/figures/README.md), but works for any two renders of
// a scene made at the same size.
#include "camera.h"
#include "image_io.h"
#include "scene.h"
#include "scene_parser.h"

#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <map>
#include <string>

using namespace caustic;

namespace {

// How far `point`, on the square `square`, lies from the square's nearest edge.
double distanceToEdge(const Parallelogram& square, const Vec3& point)
{
    const Vec3 local = point - square.corner;
    const double lengthU = glm::length(square.edgeU), lengthV = glm::length(square.edgeV);
    const double u = glm::dot(local, square.edgeU) / (lengthU * lengthU);
    const double v = glm::dot(local, square.edgeV) / (lengthV * lengthV);
    return std::min(std::min(u, 1.0 - u) * lengthU, std::min(v, 1.0 - v) * lengthV);
}

// The primitive a pixel lies on wholly, and (on a square) at least `margin` from its edges;
// otherwise -1 (background, an edge between two surfaces, or too near a square's edge).
std::vector<int> pixelPrimitives(const Scene& scene, int width, int height, double margin)
{
    const Camera camera(scene.cameraDescription(), width, height);
    std::vector<int> primitives(std::size_t(width) * height, -1);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            int primitive = -2;
            for (const double dy : {0.25, 0.75})
                for (const double dx : {0.25, 0.75}) {
                    Hit hit;
                    int found = scene.intersect(camera.generateRay(x + dx, y + dy), hit) ? hit.primitive : -1;
                    const int square = found - int(scene.spheres().size());
                    if (square >= 0 && distanceToEdge(scene.squares()[std::size_t(square)], hit.position) < margin)
                        found = -1;
                    primitive = (primitive == -2 || primitive == found) ? found : -1;
                }
            primitives[std::size_t(y) * width + x] = primitive;
        }
    return primitives;
}

// What a sphere is made of, as the scenes' comments say it: a mixed surface is named by its
// parts, since "glass" for a ball that is also diffuse would send a reader to the wrong code.
const char* sphereKind(const Material& material)
{
    const bool diffuse = material.diffuseProbability > 0.0;
    if (material.transmitProbability > 0.0) return diffuse ? " (kd + kt)" : " (glass)";
    if (material.reflectProbability > 0.0) return diffuse ? " (kd + kr)" : " (mirror)";
    return "";
}

std::string primitiveName(const Scene& scene, int primitive)
{
    const int spheres = int(scene.spheres().size());
    char name[160];
    if (primitive < spheres) {
        const Sphere& sphere = scene.spheres()[std::size_t(primitive)];
        const Material& material = scene.sphereMaterial(std::size_t(primitive));
        std::snprintf(name, sizeof name, "sphere at (%.2f, %.2f, %.2f)%s", sphere.center.x, sphere.center.y,
                      sphere.center.z, sphereKind(material));
    } else {
        const std::size_t i = std::size_t(primitive - spheres);
        const Parallelogram& square = scene.squares()[i];
        const Vec3 centre = square.corner + 0.5 * (square.edgeU + square.edgeV);
        const bool emits = glm::length(scene.squareMaterial(i).ke) > 0.0;
        std::snprintf(name, sizeof name, "square at (%.2f, %.2f, %.2f), normal (%.0f, %.0f, %.0f)%s", centre.x,
                      centre.y, centre.z, square.normal.x, square.normal.y, square.normal.z, emits ? " (light)" : "");
    }
    return name;
}

float srgbToLinear(double srgb)
{
    return float(srgb <= 0.04045 ? srgb / 12.92 : std::pow((srgb + 0.055) / 1.055, 2.4));
}

// White at ratio 1, towards red above and blue below, saturated at 1 +- range.
void ratioColour(double ratio, double range, float* rgb)
{
    const double s = std::clamp((ratio - 1.0) / range, -1.0, 1.0);
    const double fade = 1.0 - std::abs(s);
    const double red = s >= 0.0 ? 1.0 : fade, blue = s <= 0.0 ? 1.0 : fade, green = fade;
    rgb[0] = srgbToLinear(red), rgb[1] = srgbToLinear(green), rgb[2] = srgbToLinear(blue);
}

double luminance(const ChannelImage& image, std::size_t i, const char* file)
{
    return 0.2126 * image.channel("R", file)[i] + 0.7152 * image.channel("G", file)[i] +
           0.0722 * image.channel("B", file)[i];
}

void writeRatioMap(const std::string& path, const ChannelImage& test, const ChannelImage& reference,
                   const char* testFile, const char* referenceFile, int block, double range)
{
    const int width = test.width, height = test.height, bar = std::max(4, height / 32);
    std::vector<float> rgb(std::size_t(width) * (height + bar) * 3, 0.0f);
    for (int by = 0; by < height; by += block)
        for (int bx = 0; bx < width; bx += block) {
            double testSum = 0.0, referenceSum = 0.0;
            for (int y = by; y < std::min(height, by + block); ++y)
                for (int x = bx; x < std::min(width, bx + block); ++x) {
                    const std::size_t i = std::size_t(y) * width + x;
                    testSum += luminance(test, i, testFile);
                    referenceSum += luminance(reference, i, referenceFile);
                }
            float colour[3] = {0.0f, 0.0f, 0.0f};
            if (referenceSum > 1e-6 * block * block) ratioColour(testSum / referenceSum, range, colour);
            for (int y = by; y < std::min(height, by + block); ++y)
                for (int x = bx; x < std::min(width, bx + block); ++x)
                    std::memcpy(&rgb[(std::size_t(y) * width + x) * 3], colour, sizeof colour);
        }
    for (int y = height; y < height + bar; ++y)
        for (int x = 0; x < width; ++x)
            ratioColour(1.0 - range + 2.0 * range * (x + 0.5) / width, range, &rgb[(std::size_t(y) * width + x) * 3]);
    writePng(path, width, height + bar, rgb);
}

}  // namespace

int main(int argc, char** argv)
{
    std::vector<std::string> positional;
    std::string png;
    double range = 0.1, margin = 0.0;
    int block = 4;
    for (int i = 1; i < argc; ++i) {
        const std::string argument = argv[i];
        if (argument == "--png" && i + 1 < argc)
            png = argv[++i];
        else if (argument == "--range" && i + 1 < argc)
            range = std::stod(argv[++i]);
        else if (argument == "--margin" && i + 1 < argc)
            margin = std::stod(argv[++i]);
        else if (argument == "--block" && i + 1 < argc)
            block = std::max(1, std::stoi(argv[++i]));
        else
            positional.push_back(argument);
    }
    if (positional.size() != 3) {
        std::cerr << "usage: ratio-map TEST.exr REFERENCE.exr SCENE.ray [--png RATIO.png] [--range R] [--block B] "
                     "[--margin M]\n";
        return 2;
    }
    try {
        const char *testFile = positional[0].c_str(), *referenceFile = positional[1].c_str();
        const ChannelImage test = readExr(testFile), reference = readExr(referenceFile);
        if (test.width != reference.width || test.height != reference.height)
            throw std::runtime_error(positional[0] + " and " + positional[1] + " differ in size");
        const std::unique_ptr<Scene> scene = Scene::build(parseSceneFile(positional[2]));
        const std::vector<int> primitives = pixelPrimitives(*scene, test.width, test.height, margin);

        struct Sums {
            double test[3] = {0, 0, 0}, reference[3] = {0, 0, 0};
            double testVariance = 0.0, referenceVariance = 0.0;  // of the channel sums
            long long pixels = 0;
        };
        const auto variance = [](const ChannelImage& image, const char* channel, std::size_t i) {
            const auto found = image.channels.find(std::string("variance.") + channel);
            return found == image.channels.end() ? 0.0 : double(found->second[i]);
        };
        std::map<int, Sums> regions;
        const char* names[3] = {"R", "G", "B"};
        for (std::size_t i = 0; i < primitives.size(); ++i) {
            if (primitives[i] < 0) continue;
            Sums& sums = regions[primitives[i]];
            ++sums.pixels;
            for (int c = 0; c < 3; ++c) {
                sums.test[c] += test.channel(names[c], testFile)[i];
                sums.reference[c] += reference.channel(names[c], referenceFile)[i];
                sums.testVariance += variance(test, names[c], i);
                sums.referenceVariance += variance(reference, names[c], i);
            }
        }
        std::printf(
            "test / reference over the pixels wholly on each surface (R G B, all +- standard error from the\n"
            "variance channels, as if the pixels were independent: right for path tracing, too small for\n"
            "photon mapping, whose pixels of one pass share their photon maps):\n");
        for (const auto& [primitive, sums] : regions) {
            std::printf("  %-58s %6lld px", primitiveName(*scene, primitive).c_str(), sums.pixels);
            double testAll = 0.0, referenceAll = 0.0;
            for (int c = 0; c < 3; ++c) {
                std::printf("  %.4f", sums.reference[c] > 0.0 ? sums.test[c] / sums.reference[c] : 0.0);
                testAll += sums.test[c], referenceAll += sums.reference[c];
            }
            const double ratio = referenceAll > 0.0 ? testAll / referenceAll : 0.0;
            // The ratio's relative variance is the sum of the two sums' relative variances.
            const double error = referenceAll > 0.0 && testAll > 0.0
                                     ? ratio * std::sqrt(sums.testVariance / (testAll * testAll) +
                                                         sums.referenceVariance / (referenceAll * referenceAll))
                                     : 0.0;
            std::printf("  | %.4f +- %.4f\n", ratio, error);
        }
        if (!png.empty()) {
            writeRatioMap(png, test, reference, testFile, referenceFile, block, range);
            std::printf("wrote %s\n", png.c_str());
        }
    } catch (const std::exception& error) {
        std::cerr << "ratio-map: " << error.what() << '\n';
        return 2;
    }
    return 0;
}
