// image-error TEST.exr REFERENCE.exr [--region NAME X0 Y0 X1 Y1]... [--write-pfm FILE.pfm]: prints the relative
// mean squared error of TEST against REFERENCE, mean over pixels and channels of
// (x - ref)^2 / (ref^2 + 0.01), and each image's header numbers. The error measure of the
// speed-accuracy benchmarks and charts (make_figures.py).
//
// Also printed, for the whole image and for each region (pixels x in [X0, X1), y in
// [Y0, Y1), from the top left):
//   relVariance  the same mean of (var x + var ref) / (ref^2 + 0.01), from the images'
//                variance channels: the part of relMSE that noise explains, so that
//   relBias2     = relMSE - relVariance estimates the relative squared bias (the floor a
//                biased method cannot go below however long it runs).
//   maxPixel     the largest channel of any pixel of TEST (fireflies).
// --write-pfm writes TEST's mean radiance as a PFM (float RGB, bottom row first), a format
// numpy reads in two lines, for figures that need the linear values (make_figures.py).
#include "image_io.h"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

using namespace caustic;

namespace {

struct Region {
    std::string name;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

struct Error {
    double squared = 0.0, variance = 0.0, maxPixel = 0.0;
    long long n = 0;
};

Error regionError(const ChannelImage& test, const ChannelImage& reference, const Region& region, const char* testName,
                  const char* referenceName)
{
    Error error;
    const bool haveVariance = test.channels.count("variance.R") && reference.channels.count("variance.R");
    for (const char* name : {"R", "G", "B"}) {
        const auto& x = test.channel(name, testName);
        const auto& r = reference.channel(name, referenceName);
        const std::string varianceName = std::string("variance.") + name;
        const std::vector<float>* vx = haveVariance ? &test.channel(varianceName, testName) : nullptr;
        const std::vector<float>* vr = haveVariance ? &reference.channel(varianceName, referenceName) : nullptr;
        for (int py = std::max(0, region.y0); py < std::min(test.height, region.y1); ++py)
            for (int px = std::max(0, region.x0); px < std::min(test.width, region.x1); ++px, ++error.n) {
                const std::size_t i = std::size_t(py) * test.width + px;
                const double d = double(x[i]) - r[i], scale = double(r[i]) * r[i] + 0.01;
                error.squared += d * d / scale;
                if (haveVariance) error.variance += (double((*vx)[i]) + (*vr)[i]) / scale;
                error.maxPixel = std::max(error.maxPixel, double(x[i]));
            }
    }
    return error;
}

void writePfm(const std::string& path, const ChannelImage& image, const char* name)
{
    std::FILE* file = std::fopen(path.c_str(), "wb");
    if (!file) throw std::runtime_error("cannot write " + path);
    std::fprintf(file, "PF\n%d %d\n-1.0\n", image.width, image.height);  // -1: little-endian
    const auto &r = image.channel("R", name), &g = image.channel("G", name), &b = image.channel("B", name);
    for (int y = image.height - 1; y >= 0; --y)
        for (int x = 0; x < image.width; ++x) {
            const std::size_t i = std::size_t(y) * image.width + x;
            const float rgb[3] = {r[i], g[i], b[i]};
            std::fwrite(rgb, sizeof(float), 3, file);
        }
    std::fclose(file);
}

void print(const std::string& prefix, const Error& error)
{
    const double n = double(std::max(1LL, error.n));
    std::printf("%srelMSE %.6g\n", prefix.c_str(), error.squared / n);
    std::printf("%srelVariance %.6g\n", prefix.c_str(), error.variance / n);
    std::printf("%srelBias2 %.6g\n", prefix.c_str(), (error.squared - error.variance) / n);
    std::printf("%smaxPixel %.6g\n", prefix.c_str(), error.maxPixel);
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc < 3) {
        std::cerr
            << "usage: image-error TEST.exr REFERENCE.exr [--region NAME X0 Y0 X1 Y1]... [--write-pfm FILE.pfm]\n";
        return 2;
    }
    try {
        std::vector<Region> regions;
        std::string pfmPath;
        for (int i = 3; i < argc;) {
            const std::string option = argv[i];
            if (option == "--write-pfm" && i + 1 < argc) {
                pfmPath = argv[i + 1];
                i += 2;
            } else if (option == "--region" && i + 5 < argc) {
                regions.push_back(Region{argv[i + 1], std::stoi(argv[i + 2]), std::stoi(argv[i + 3]),
                                         std::stoi(argv[i + 4]), std::stoi(argv[i + 5])});
                i += 6;
            } else {
                std::cerr << "image-error: expected --region NAME X0 Y0 X1 Y1 or --write-pfm FILE, found " << option
                          << "\n";
                return 2;
            }
        }
        const ChannelImage test = readExr(argv[1]), reference = readExr(argv[2]);
        if (test.width != reference.width || test.height != reference.height) {
            std::cerr << "image-error: " << argv[1] << " is " << test.width << "x" << test.height << " but " << argv[2]
                      << " is " << reference.width << "x" << reference.height << "\n";
            return 2;
        }
        // The whole image first: the benchmark scripts read the first "relMSE".
        print("", regionError(test, reference, Region{"image", 0, 0, test.width, test.height}, argv[1], argv[2]));
        for (const auto& [name, value] : test.metadata.numbers) std::printf("  %s %g\n", name.c_str(), value);
        for (const Region& region : regions)
            print("region " + region.name + " ", regionError(test, reference, region, argv[1], argv[2]));
        if (!pfmPath.empty()) writePfm(pfmPath, test, argv[1]);
    } catch (const std::exception& error) {
        std::cerr << "image-error: " << error.what() << '\n';
        return 2;
    }
    return 0;
}
