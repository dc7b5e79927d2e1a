#include "comparison_pictures.h"

#include <algorithm>
#include <cmath>

namespace caustic {
namespace {

double luminance(const ChannelImage& image, std::size_t pixel)
{
    return 0.2126 * image.channel("R", "image")[pixel] + 0.7152 * image.channel("G", "image")[pixel] +
           0.0722 * image.channel("B", "image")[pixel];
}

// Diverging colour for t in [-1, 1]: blue, white at 0, red.
void divergingColour(double t, float* rgb)
{
    t = std::clamp(t, -1.0, 1.0);
    const float fade = float(1.0 - std::abs(t));
    rgb[0] = t > 0 ? 1.0f : fade;
    rgb[1] = fade;
    rgb[2] = t < 0 ? 1.0f : fade;
}

}  // namespace

void writePreviewPng(const std::filesystem::path& path, const ChannelImage& image)
{
    std::vector<float> rgb(std::size_t(image.width) * image.height * 3);
    const char* names[3] = {"R", "G", "B"};
    for (int c = 0; c < 3; ++c) {
        const std::vector<float>& values = image.channel(names[c], path.string());
        for (std::size_t i = 0; i < values.size(); ++i) rgb[i * 3 + std::size_t(c)] = values[i];
    }
    writePng(path, image.width, image.height, rgb);
}

void writeRelativeDifferencePng(const std::filesystem::path& path, const ChannelImage& submission,
                                const ChannelImage& reference, double fullScale)
{
    const std::size_t pixels = std::size_t(reference.width) * reference.height;
    double meanReference = 0.0;
    for (std::size_t i = 0; i < pixels; ++i) meanReference += luminance(reference, i);
    meanReference /= double(pixels);
    // Dark pixels are compared against a floor of 1% of the image's mean, so that black
    // pixels do not turn a speck of noise into an infinite ratio.
    const double floor = std::max(1e-6, 0.01 * meanReference);
    std::vector<float> rgb(pixels * 3);
    for (std::size_t i = 0; i < pixels; ++i) {
        const double s = luminance(submission, i), r = luminance(reference, i);
        const double relative = std::isfinite(s) ? (s - r) / std::max(r, floor) : 1e9;
        divergingColour(relative / fullScale, &rgb[i * 3]);
    }
    writePng(path, reference.width, reference.height, rgb);
}

void writeBlockMapPng(const std::filesystem::path& path, const ReferenceStatistics& reference,
                      const Comparison& comparison)
{
    const ComparisonLayout& layout = reference.layout;
    std::vector<float> rgb(std::size_t(layout.width) * layout.height * 3, 1.0f);
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        const TestedArea& area = reference.areas[a];
        if (area.kind != "block") continue;
        double z = 0.0;
        bool rejected = false;
        for (int c = 0; c < 3; ++c) {
            const AreaTest& test = comparison.tests[a * 3 + std::size_t(c)];
            if (std::abs(test.z) > std::abs(z)) z = test.z;
            rejected = rejected || test.rejected;
        }
        float colour[3];
        divergingColour(z / comparison.criticalZ, colour);
        for (int y = area.rect.y0; y < area.rect.y1; ++y)
            for (int x = area.rect.x0; x < area.rect.x1; ++x) {
                const bool edge =
                    x == area.rect.x0 || y == area.rect.y0 || x == area.rect.x1 - 1 || y == area.rect.y1 - 1;
                float* pixel = &rgb[(std::size_t(y) * layout.width + x) * 3];
                const float yellow[3] = {1.0f, 0.85f, 0.0f};
                std::copy(rejected && edge ? yellow : colour, (rejected && edge ? yellow : colour) + 3, pixel);
            }
    }
    writePng(path, layout.width, layout.height, rgb);
}

}  // namespace caustic
