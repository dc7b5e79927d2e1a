// Block and region statistics of rendered images, and the test that compares a render with
// a reference. One implementation, used by the grader (tests/grader/) and by a student's
// own self-checks (skeleton/grading/): the same data give the same verdict.
//
// The unit of independence. A render is an average of independent "units": camera samples
// for the path tracer (each pixel's samples are independent of every other pixel's), whole
// passes for the photon mapper (all pixels of one pass share its photon maps). A reference
// records, for every tested area (a block of pixels or a named region), the mean and the
// variance of ONE unit's estimate of that area's mean ("unit variance"). A render made of n
// units then has, if it is correct, an area mean whose variance is unitVariance / n.
//
// Why the reference's variance and not the submission's own: a render's own variance is
// low exactly when it missed the rare bright paths (caustics seen through glass), which
// makes a correct render look "significantly too dark"; it can also be forged by the code
// under test. The reference's variance is measured on many more units, includes the rare
// paths, and is out of reach of the submission.
#pragma once

#include "image_io.h"
#include "vector_math.h"

#include <string>
#include <vector>

namespace caustic {

// A rectangle of pixels [x0, x1) x [y0, y1), y counted from the top row.
struct PixelRect {
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;
    int pixelCount() const { return (x1 - x0) * (y1 - y0); }
};

// A region with a name a student can read ("caustic under the glass sphere"), given in
// fractions of the image's width and height so that it holds at any resolution.
struct NamedRegion {
    std::string name;
    double left = 0, top = 0, right = 1, bottom = 1;
};

// What is tested in an image: square blocks tiling it, plus named regions, plus the whole
// image. Blocks at the right and bottom edges may be smaller.
struct ComparisonLayout {
    int width = 0, height = 0;
    int blockSize = 8;
    std::vector<NamedRegion> regions;
};

struct TestedArea {
    std::string name;  // "block (3, 5)", a region's name, or "whole image"
    std::string kind;  // "block", "region" or "image"
    PixelRect rect;
};

std::vector<TestedArea> testedAreas(const ComparisonLayout& layout);

// The reference's knowledge of one area.
struct AreaReference {
    Radiance mean{0.0};
    Radiance unitVariance{0.0};
    double units = 0;  // how many units the reference's mean averages
    double degreesOfFreedom = 0;  // of unitVariance's estimate
};

struct ReferenceStatistics {
    ComparisonLayout layout;
    std::vector<TestedArea> areas;
    std::vector<AreaReference> values;  // parallel to areas
};

// From K images of `unitsPerImage` units each, all of the layout's size. With K = 1 the
// unit variance comes from the per-pixel variance channels (valid when pixels are
// independent: path tracing); with K >= 2 from the spread of the K area means (valid
// always: photon mapping, whose pixels within a pass are correlated).
ReferenceStatistics referenceStatistics(const ComparisonLayout& layout, const std::vector<ChannelImage>& images,
                                        double unitsPerImage);

// Before any statistics: is the image what was asked for? Empty when it is; else one
// message per problem ("64x48, expected 64x64", "12 NaN values (first at pixel (3, 7) R)").
std::vector<std::string> imageProblems(const ChannelImage& image, const std::string& file, int width, int height);

// One area and channel of the comparison.
struct AreaTest {
    int area = 0;  // index into ReferenceStatistics::areas
    int channel = 0;  // 0 R, 1 G, 2 B
    double submissionMean = 0, referenceMean = 0;
    double standardError = 0;  // of the difference
    double z = 0;  // (submission - reference) / standardError; +-inf when an exact value differs
    bool rejected = false;
};

struct ComparisonSettings {
    double submissionUnits = 1;  // spp (path) or passes (photon) the submission was asked for
    double familyAlpha = 0;  // false-failure rate of the whole comparison: the manifest's, never a default
    // Below this mean of z^2 over the block tests an image is closer to the reference than its
    // own noise allows: a copy of the reference's mean image, not a render (0: not checked).
    double replayFloor = 0;
};

struct Comparison {
    std::vector<AreaTest> tests;  // every area x channel
    int testCount = 0;
    double criticalZ = 0;  // |z| beyond this rejects
    int rejectedCount = 0;
    // A render of n units differs from the reference by its own noise: over the blocks, z^2
    // averages about 1 (more with heavy tails). A copy of the reference's mean image differs
    // by nothing, z^2 about 0. Blocks only (they tile the image once), and only the tests with
    // noise (a noiseless area's z is 0 or infinite, for a copy and a render alike).
    double meanSquaredBlockZ = 0;
    int closenessTests = 0;
    bool tooClose = false;
    bool passed() const { return rejectedCount == 0 && !tooClose; }
};

// The Sidak-corrected two-sided threshold for `tests` tests at family-wise `alpha`, from
// Student's t with the reference's degrees of freedom (normal when they are many).
double criticalValue(double familyAlpha, int tests, double degreesOfFreedom);

Comparison compareWithReference(const ReferenceStatistics& reference, const ChannelImage& submission,
                                const ComparisonSettings& settings);

// A failure must reproduce. Where the reference's renders have heavy tails (a rare bright
// path inside one pass, caustics found by chance), a correct render now and then crosses
// the threshold in one block; a bug crosses it in every render. So a rejected comparison is
// checked on a second, independent render (fresh seeds): each test the first rejected is
// tested again on the second, one-sided, in the direction it failed, Sidak-corrected over
// those tests at `confirmAlpha`. The case fails only if at least one is confirmed. For a
// correct render that is at most P(first rejects) x confirmAlpha; a bug whose shift is
// beyond the first threshold clears the lower second one almost always (measured in
// tests/docs/mutants.md and tests/docs/grader.md).
struct Confirmation {
    std::vector<AreaTest> tests;  // the second render's tests of what the first rejected; rejected = confirmed
    std::vector<double> firstZ;  // parallel to tests: the first render's z
    double criticalZ = 0;  // one-sided, in the first's direction
    double confirmAlpha = 0;
    int confirmedCount = 0;
    bool confirmed() const { return confirmedCount > 0; }
};

// The one-sided Sidak threshold for `tests` tests at family-wise `alpha`.
double oneSidedCriticalValue(double familyAlpha, int tests, double degreesOfFreedom);

// `firstRejected`: the first render's rejected tests (area, channel and z are read);
// `second`: the whole comparison of the second render.
Confirmation confirmRejections(const std::vector<AreaTest>& firstRejected, const Comparison& second,
                               double confirmAlpha, double degreesOfFreedom);

// The reference's fewest degrees of freedom over its areas: what the thresholds use.
double fewestDegreesOfFreedom(const ReferenceStatistics& reference);

// The mean of channel c over a rectangle.
double areaMean(const ChannelImage& image, const PixelRect& rect, int channel);

}  // namespace caustic
