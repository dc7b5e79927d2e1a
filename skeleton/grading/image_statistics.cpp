#include "image_statistics.h"

#include <boost/math/distributions/normal.hpp>
#include <boost/math/distributions/students_t.hpp>

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace caustic {
namespace {

const char* const kChannels[3] = {"R", "G", "B"};
const char* const kVarianceChannels[3] = {"variance.R", "variance.G", "variance.B"};

PixelRect regionRect(const NamedRegion& region, int width, int height)
{
    auto clampTo = [](double value, int limit) { return std::max(0, std::min(limit, int(std::lround(value)))); };
    PixelRect rect{clampTo(region.left * width, width), clampTo(region.top * height, height),
                   clampTo(region.right * width, width), clampTo(region.bottom * height, height)};
    if (rect.x1 <= rect.x0 || rect.y1 <= rect.y0)
        throw std::runtime_error("region '" + region.name + "' covers no pixel of a " + std::to_string(width) + "x" +
                                 std::to_string(height) +
                                 " image; its fractions must satisfy left < right, top < bottom");
    return rect;
}

}  // namespace

std::vector<TestedArea> testedAreas(const ComparisonLayout& layout)
{
    if (layout.width <= 0 || layout.height <= 0 || layout.blockSize <= 0)
        throw std::runtime_error("a comparison layout needs a positive width, height and block size");
    std::vector<TestedArea> areas;
    for (int by = 0; by * layout.blockSize < layout.height; ++by)
        for (int bx = 0; bx * layout.blockSize < layout.width; ++bx) {
            const PixelRect rect{bx * layout.blockSize, by * layout.blockSize,
                                 std::min(layout.width, (bx + 1) * layout.blockSize),
                                 std::min(layout.height, (by + 1) * layout.blockSize)};
            areas.push_back({"block (" + std::to_string(bx) + ", " + std::to_string(by) + ")", "block", rect});
        }
    for (const NamedRegion& region : layout.regions)
        areas.push_back({region.name, "region", regionRect(region, layout.width, layout.height)});
    areas.push_back({"whole image", "image", PixelRect{0, 0, layout.width, layout.height}});
    return areas;
}

double areaMean(const ChannelImage& image, const PixelRect& rect, int channel)
{
    const std::vector<float>& values = image.channel(kChannels[channel], "image");
    double sum = 0.0;
    for (int y = rect.y0; y < rect.y1; ++y)
        for (int x = rect.x0; x < rect.x1; ++x) sum += values[std::size_t(y) * image.width + x];
    return sum / rect.pixelCount();
}

ReferenceStatistics referenceStatistics(const ComparisonLayout& layout, const std::vector<ChannelImage>& images,
                                        double unitsPerImage)
{
    if (images.empty()) throw std::runtime_error("a reference needs at least one image");
    for (const ChannelImage& image : images)
        if (image.width != layout.width || image.height != layout.height)
            throw std::runtime_error("a reference image is " + std::to_string(image.width) + "x" +
                                     std::to_string(image.height) + ", the layout says " +
                                     std::to_string(layout.width) + "x" + std::to_string(layout.height));
    ReferenceStatistics reference;
    reference.layout = layout;
    reference.areas = testedAreas(layout);
    const double count = double(images.size());
    for (const TestedArea& area : reference.areas) {
        AreaReference value;
        value.units = count * unitsPerImage;
        for (int c = 0; c < 3; ++c) {
            if (images.size() == 1) {
                // Independent pixels: the variance of the area mean is the sum of the pixels'
                // variances of their means over P^2; times the units, one unit's.
                const std::vector<float>& variance = images[0].channel(kVarianceChannels[c], "reference image");
                double sum = 0.0;
                for (int y = area.rect.y0; y < area.rect.y1; ++y)
                    for (int x = area.rect.x0; x < area.rect.x1; ++x)
                        sum += variance[std::size_t(y) * layout.width + x];
                const double pixels = area.rect.pixelCount();
                value.mean[c] = areaMean(images[0], area.rect, c);
                value.unitVariance[c] = sum / (pixels * pixels) * unitsPerImage;
                value.degreesOfFreedom = std::max(1.0, unitsPerImage - 1.0);
            } else {
                // Replicates: the spread of their area means, scaled to one unit.
                double sum = 0.0, sumOfSquares = 0.0;
                for (const ChannelImage& image : images) {
                    const double m = areaMean(image, area.rect, c);
                    sum += m;
                    sumOfSquares += m * m;
                }
                const double mean = sum / count;
                value.mean[c] = mean;
                value.unitVariance[c] =
                    std::max(0.0, (sumOfSquares - count * mean * mean) / (count - 1.0)) * unitsPerImage;
                value.degreesOfFreedom = count - 1.0;
            }
        }
        reference.values.push_back(value);
    }
    return reference;
}

std::vector<std::string> imageProblems(const ChannelImage& image, const std::string& file, int width, int height)
{
    std::vector<std::string> problems;
    if (image.width != width || image.height != height) {
        problems.push_back(file + " is " + std::to_string(image.width) + "x" + std::to_string(image.height) +
                           ", expected " + std::to_string(width) + "x" + std::to_string(height));
        return problems;
    }
    for (int c = 0; c < 3; ++c)
        if (!image.channels.count(kChannels[c])) problems.push_back(file + " has no channel " + kChannels[c]);
    if (!problems.empty()) return problems;
    struct Count {
        const char* what;
        long long count = 0;
        std::string first;
    } nan{"NaN", 0, {}}, inf{"infinite", 0, {}}, negative{"negative", 0, {}};
    for (int c = 0; c < 3; ++c) {
        const std::vector<float>& values = image.channels.at(kChannels[c]);
        for (std::size_t i = 0; i < values.size(); ++i) {
            Count* kind = std::isnan(values[i])   ? &nan
                          : std::isinf(values[i]) ? &inf
                          : values[i] < 0.0f      ? &negative
                                                  : nullptr;
            if (!kind) continue;
            if (kind->count++ == 0) {
                std::ostringstream where;
                where << "pixel (" << i % image.width << ", " << i / image.width << ") " << kChannels[c];
                kind->first = where.str();
            }
        }
    }
    for (const Count* kind : {&nan, &inf, &negative})
        if (kind->count > 0)
            problems.push_back(file + " has " + std::to_string(kind->count) + " " + kind->what + " values (first at " +
                               kind->first + ")");
    return problems;
}

namespace {

// The upper quantile of Student's t (normal when the degrees are many) at the Sidak level of
// `tests` tests at family-wise `alpha`, split over `sides` tails.
double sidakQuantile(double familyAlpha, int tests, double degreesOfFreedom, int sides)
{
    if (!(familyAlpha > 0.0 && familyAlpha < 1.0) || tests < 1)
        throw std::runtime_error("a critical value needs 0 < alpha < 1 and at least one test");
    const double perTest = -std::expm1(std::log1p(-familyAlpha) / tests);  // Sidak, accurate for tiny levels
    const double upper = perTest / sides;
    if (degreesOfFreedom > 1e6) return boost::math::quantile(boost::math::complement(boost::math::normal(), upper));
    return boost::math::quantile(boost::math::complement(boost::math::students_t(degreesOfFreedom), upper));
}

}  // namespace

double criticalValue(double familyAlpha, int tests, double degreesOfFreedom)
{
    return sidakQuantile(familyAlpha, tests, degreesOfFreedom, 2);
}

double oneSidedCriticalValue(double familyAlpha, int tests, double degreesOfFreedom)
{
    return sidakQuantile(familyAlpha, tests, degreesOfFreedom, 1);
}

double fewestDegreesOfFreedom(const ReferenceStatistics& reference)
{
    double fewest = 1e300;
    for (const AreaReference& value : reference.values) fewest = std::min(fewest, value.degreesOfFreedom);
    return fewest;
}

Confirmation confirmRejections(const std::vector<AreaTest>& firstRejected, const Comparison& second,
                               double confirmAlpha, double degreesOfFreedom)
{
    Confirmation result;
    result.confirmAlpha = confirmAlpha;
    if (firstRejected.empty()) return result;
    result.criticalZ = oneSidedCriticalValue(confirmAlpha, int(firstRejected.size()), degreesOfFreedom);
    for (const AreaTest& first : firstRejected) {
        const std::size_t index = std::size_t(first.area) * 3 + std::size_t(first.channel);
        if (index >= second.tests.size())
            throw std::runtime_error("the first comparison names a test the second does not have");
        AreaTest test = second.tests[index];
        // Same direction only: a block too bright in one render and too dark in the other is noise.
        test.rejected = first.z > 0 ? test.z > result.criticalZ : test.z < -result.criticalZ;
        result.confirmedCount += test.rejected;
        result.tests.push_back(test);
        result.firstZ.push_back(first.z);
    }
    return result;
}

Comparison compareWithReference(const ReferenceStatistics& reference, const ChannelImage& submission,
                                const ComparisonSettings& settings)
{
    Comparison result;
    result.testCount = int(reference.areas.size()) * 3;
    result.criticalZ = criticalValue(settings.familyAlpha, result.testCount, fewestDegreesOfFreedom(reference));
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        const AreaReference& value = reference.values[a];
        for (int c = 0; c < 3; ++c) {
            AreaTest test;
            test.area = int(a);
            test.channel = c;
            test.submissionMean = areaMean(submission, reference.areas[a].rect, c);
            test.referenceMean = value.mean[c];
            test.standardError =
                std::sqrt(value.unitVariance[c] * (1.0 / settings.submissionUnits + 1.0 / value.units));
            const double difference = test.submissionMean - test.referenceMean;
            if (test.standardError > 0.0) {
                test.z = difference / test.standardError;
            } else {
                // A noiseless area (black, or the light's face seen directly): exact up to float rounding.
                const double tolerance = 1e-5 * std::max(std::abs(test.referenceMean), 1e-6);
                test.z = std::abs(difference) <= tolerance ? 0.0 : std::copysign(INFINITY, difference);
            }
            test.rejected = std::abs(test.z) > result.criticalZ;
            result.rejectedCount += test.rejected;
            if (reference.areas[a].kind == "block" && test.standardError > 0.0) {
                result.meanSquaredBlockZ += test.z * test.z;
                ++result.closenessTests;
            }
            result.tests.push_back(test);
        }
    }
    if (result.closenessTests > 0) result.meanSquaredBlockZ /= result.closenessTests;
    result.tooClose =
        settings.replayFloor > 0 && result.closenessTests > 0 && result.meanSquaredBlockZ < settings.replayFloor;
    return result;
}

}  // namespace caustic
