// The stability suite's machinery: render a scene of tests/scenes/stability/ with one
// method and setting, exactly as the trace program would (the same factory, the same
// render loop), and measure what the suite records per scene x method x seed: the error
// against a reference, the largest pixel value, the NaN/Inf/negative samples, the paths
// cut at the depth cap, and the mean radiance over named regions of the image.
#pragma once

#include "film.h"
#include "render_loop.h"
#include "scene.h"

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace caustic::stability {

// One method with one setting, named in the CSV by `label` (it starts with the method).
struct MethodSetting {
    std::string label;
    std::string method;  // path | path-no-nee | photon
    int spp = 16;  // per pass for photon mapping
    int passes = 0;  // 0: the method's default (path 1; photon 8)
    long long globalPhotons = 5000;
    long long causticPhotons = 20000;
    int nearestPhotons = 50;
    double maxRadius = 0.1;
    int gatherRays = 4;
};

// A part of the image: pixels whose centre lies in the rectangle [x0, x1) x [y0, y1) of
// the image, in fractions of its width and height from the top left, and whose centre's
// camera ray passes `accepts` (given the nearest hit, or nullptr when the ray escapes).
struct Region {
    std::string name;
    double x0 = 0.0, y0 = 0.0, x1 = 1.0, y1 = 1.0;
    std::function<bool(const Scene&, const Hit*)> accepts;
};

// A scene of the suite and what it is built to break.
struct StabilityCase {
    std::string name;  // the file name without .ray
    std::string breaks;  // one line: which method fails here and how
    std::vector<Region> regions;
    std::string referenceScene;  // the scene the reference image is rendered from (usually name)
    MethodSetting reference;  // the most trustworthy method here, at high effort
};

std::unique_ptr<Scene> loadStabilityScene(const std::string& name);

struct RenderResult {
    Film film{1, 1};
    RenderReport report;
};

RenderResult renderWith(const Scene& scene, const MethodSetting& setting, int size, std::uint64_t seed,
                        int threads = 1);

// The pixels of each region, as indices y * size + x.
std::map<std::string, std::vector<int>> regionPixels(const Scene& scene, const std::vector<Region>& regions, int size);

struct Metrics {
    double relMSE = 0.0;  // mean over pixels and channels of (x - r)^2 / (r^2 + 0.01)
    double maxPixel = 0.0;  // the largest channel of any pixel's mean
    std::uint64_t badSamples = 0;  // NaN, infinite or negative samples (left out by the loop)
    std::uint64_t nonFinitePixels = 0;  // pixel means that are NaN or infinite
    std::uint64_t negativePixels = 0;  // pixel means below zero
    std::uint64_t truncatedPaths = 0;
    double seconds = 0.0;
    std::map<std::string, double> regionMean;  // mean over the region's pixels and channels
    // From the pixels' variances of the mean, as if pixels were independent: right for path
    // tracing, too small for photon mapping (a pass's pixels share its photon maps).
    std::map<std::string, double> regionStandardError;
};

Metrics measure(const RenderResult& result, const Film* reference,
                const std::map<std::string, std::vector<int>>& pixels);

// The largest |value| of a channel of a pixel mean of `film` over `pixels` (or all pixels).
double regionMax(const Film& film, const std::vector<int>& pixels);

}  // namespace caustic::stability
