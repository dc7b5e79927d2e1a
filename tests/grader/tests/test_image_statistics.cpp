// The image statistics of the grader and of the students' compare-images: exact checks on
// small synthetic images (no rendering), and the calibration of the test on noise whose law
// is known.
#include "image_statistics.h"

#include "../../skeleton/tests/support/catch.h"

#include <cmath>
#include <random>

using namespace caustic;

namespace {

// A w x h image of constant mean `value` whose pixels carry `variance` as the variance of
// their means (as a render with that noise would).
ChannelImage flatImage(int w, int h, float value, float variance)
{
    ChannelImage image;
    image.width = w;
    image.height = h;
    for (const char* name : {"R", "G", "B"}) image.channels[name].assign(std::size_t(w) * h, value);
    for (const char* name : {"variance.R", "variance.G", "variance.B"})
        image.channels[name].assign(std::size_t(w) * h, variance);
    return image;
}

}  // namespace

TEST_CASE("grader statistics: Sidak thresholds match the normal and Student's t tables")
{
    CHECK(criticalValue(0.05, 1, 1e9) == Approx(1.959964).epsilon(1e-6));
    CHECK(criticalValue(0.01, 1, 1e9) == Approx(2.575829).epsilon(1e-6));
    CHECK(criticalValue(0.05, 1, 10) == Approx(2.228139).epsilon(1e-6));
    // 100 tests at family-wise 5%: each at 1 - 0.95^(1/100) = 5.1292e-4, two-sided.
    CHECK(criticalValue(0.05, 100, 1e9) == Approx(3.4721).epsilon(1e-3));
}

TEST_CASE("grader statistics: blocks, regions and the whole image tile as documented")
{
    ComparisonLayout layout{20, 12, 8, {{"left half", 0.0, 0.0, 0.5, 1.0}}};
    const auto areas = testedAreas(layout);
    REQUIRE(areas.size() == 3 * 2 + 1 + 1);  // 3 x 2 blocks (edge blocks smaller), a region, the image
    CHECK(areas[2].rect.x1 == 20);
    CHECK(areas[2].rect.pixelCount() == 4 * 8);
    CHECK(areas[6].name == "left half");
    CHECK(areas[6].rect.x1 == 10);
    CHECK(areas.back().kind == "image");
    ComparisonLayout empty{20, 12, 8, {{"nothing", 0.5, 0.5, 0.5, 0.6}}};
    CHECK_THROWS_WITH(testedAreas(empty), caustic::test::containsText("covers no pixel"));
}

TEST_CASE("grader statistics: z is the difference over the reference's noise at the submission's sample count")
{
    // Reference: mean 1, per-pixel variance of its mean 1e-4 at 10000 units, so one unit's
    // pixel variance is 1; an 8x8 block's unit variance is 1 / 64.
    const ComparisonLayout layout{8, 8, 8, {}};
    const ReferenceStatistics reference = referenceStatistics(layout, {flatImage(8, 8, 1.0f, 1e-4f)}, 10000);
    CHECK(reference.values[0].unitVariance.r == Approx(1.0 / 64).epsilon(1e-5));
    ComparisonSettings settings;
    settings.submissionUnits = 100;
    settings.familyAlpha = 0.001;
    // Submission 5% bright at 100 units: se = sqrt(1/64 (1/100 + 1/10000)) = 0.012562.
    const Comparison comparison = compareWithReference(reference, flatImage(8, 8, 1.05f, 0.0f), settings);
    CHECK(comparison.tests[0].standardError == Approx(std::sqrt(1.0 / 64 * (0.01 + 1e-4))).epsilon(1e-6));
    CHECK(comparison.tests[0].z == Approx(0.05 / comparison.tests[0].standardError).epsilon(1e-5));
    CHECK_FALSE(comparison.passed());
    // The submission's own variance channels play no part: forging them changes nothing.
    const Comparison forged = compareWithReference(reference, flatImage(8, 8, 1.05f, 1e9f), settings);
    CHECK(forged.tests[0].z == comparison.tests[0].z);
}

TEST_CASE("grader statistics: a failure is confirmed only by the same test, in the same direction, on a second render")
{
    CHECK(oneSidedCriticalValue(0.001, 1, 1e9) == Approx(3.090232).epsilon(1e-6));
    CHECK(oneSidedCriticalValue(0.05, 1, 10) == Approx(1.812461).epsilon(1e-6));
    // Reference mean 1, block unit variance 1/64 (as above); a render of 100 units.
    const ComparisonLayout layout{16, 8, 8, {}};  // two blocks, the whole image
    const ReferenceStatistics reference = referenceStatistics(layout, {flatImage(16, 8, 1.0f, 1e-4f)}, 10000);
    ComparisonSettings settings;
    settings.submissionUnits = 100;
    settings.familyAlpha = 0.001;
    ChannelImage first = flatImage(16, 8, 1.0f, 0.0f);
    for (int y = 0; y < 8; ++y) first.channels["G"][std::size_t(y) * 16 + 3] = 2.0f;  // block (0, 0) G: 12.5% bright
    const Comparison firstComparison = compareWithReference(reference, first, settings);
    REQUIRE(firstComparison.rejectedCount == 2);  // block (0, 0) G, and the whole image's G
    std::vector<AreaTest> rejected;
    for (const AreaTest& test : firstComparison.tests)
        if (test.rejected) rejected.push_back(test);
    const double dof = fewestDegreesOfFreedom(reference);
    // Two tests to confirm at 0.001: one-sided Sidak over 2.
    const double expectedZ = oneSidedCriticalValue(0.001, 2, dof);
    SECTION("a correct second render confirms nothing")
    {
        const Confirmation none = confirmRejections(
            rejected, compareWithReference(reference, flatImage(16, 8, 1.0f, 0.0f), settings), 0.001, dof);
        CHECK_FALSE(none.confirmed());
        CHECK(none.tests.size() == 2);
        CHECK(none.criticalZ == Approx(expectedZ));
    }
    SECTION("the same bug again is confirmed, and only where the first failed")
    {
        const Confirmation again =
            confirmRejections(rejected, compareWithReference(reference, first, settings), 0.001, dof);
        CHECK(again.confirmedCount == 2);
        CHECK(again.firstZ[0] == firstComparison.tests[again.tests[0].area * 3 + 1].z);
    }
    SECTION("a shift the other way, or in another block, confirms nothing")
    {
        ChannelImage dark = flatImage(16, 8, 1.0f, 0.0f), elsewhere = flatImage(16, 8, 1.0f, 0.0f);
        for (int y = 0; y < 8; ++y) {
            dark.channels["G"][std::size_t(y) * 16 + 3] = 0.0f;
            elsewhere.channels["G"][std::size_t(y) * 16 + 12] = 2.0f;  // block (1, 0)
        }
        CHECK_FALSE(
            confirmRejections(rejected, compareWithReference(reference, dark, settings), 0.001, dof).confirmed());
        const Confirmation moved =
            confirmRejections(rejected, compareWithReference(reference, elsewhere, settings), 0.001, dof);
        CHECK(moved.confirmedCount == 1);  // the whole image, still too bright in G; block (0, 0) is not
        CHECK(moved.tests[0].rejected == false);
    }
}

TEST_CASE("grader statistics: a noiseless area must match exactly, and NaN, size and negatives are refused")
{
    const ComparisonLayout layout{4, 4, 4, {}};
    const ReferenceStatistics reference = referenceStatistics(layout, {flatImage(4, 4, 15.0f, 0.0f)}, 64);
    ComparisonSettings settings;
    settings.familyAlpha = 0.001;
    CHECK(compareWithReference(reference, flatImage(4, 4, 15.0f, 0.0f), settings).passed());
    CHECK_FALSE(compareWithReference(reference, flatImage(4, 4, 14.9f, 0.0f), settings).passed());
    ChannelImage bad = flatImage(4, 4, 1.0f, 0.0f);
    bad.channels["G"][5] = std::nanf("");
    bad.channels["B"][6] = -1.0f;
    const auto problems = imageProblems(bad, "x.exr", 4, 4);
    REQUIRE(problems.size() == 2);
    CHECK_THAT(problems[0], caustic::test::containsText("1 NaN values (first at pixel (1, 1) G)"));
    CHECK_THAT(problems[1], caustic::test::containsText("negative"));
    CHECK_THAT(imageProblems(bad, "x.exr", 8, 4).at(0), caustic::test::containsText("4x4, expected 8x4"));
}

TEST_CASE("grader statistics: with Gaussian noise of the stated variance, the test rejects at its nominal rate")
{
    // 2000 comparisons of a 16x16 image (4 blocks + image = 15 tests each) at family-wise
    // 10%: the rejection count is Binomial(2000, 0.1); fail only beyond 5 sigma of it
    // (false-failure rate < 1e-6). A mis-scaled standard error moves the rate far outside.
    const ComparisonLayout layout{16, 16, 8, {}};
    const double unitVariance = 0.04, units = 16;  // per pixel, one unit
    const ReferenceStatistics reference =
        referenceStatistics(layout, {flatImage(16, 16, 2.0f, float(unitVariance / 1e6))}, 1e6);
    std::mt19937_64 generator(20261214);
    std::normal_distribution<double> noise(0.0, std::sqrt(unitVariance / units));
    ComparisonSettings settings;
    settings.submissionUnits = units;
    settings.familyAlpha = 0.1;
    int rejected = 0;
    const int trials = 2000;
    for (int trial = 0; trial < trials; ++trial) {
        ChannelImage image = flatImage(16, 16, 2.0f, 0.0f);
        for (const char* name : {"R", "G", "B"})
            for (float& value : image.channels[name]) value = float(2.0 + noise(generator));
        rejected += compareWithReference(reference, image, settings).passed() ? 0 : 1;
    }
    const double expected = trials * 0.1, sigma = std::sqrt(trials * 0.1 * 0.9);
    INFO("rejected " << rejected << " of " << trials << ", expected " << expected);
    CHECK(std::abs(rejected - expected) < 5 * sigma);
}

TEST_CASE("grader statistics: a copy of the reference is too close, a render with the stated noise is not")
{
    // 64x64, 8x8 blocks: 64 blocks x 3 channels. The reference's mean image itself gives
    // z = 0 in every block (mean z^2 0); noise of the stated variance gives mean z^2 near 1
    // (chi-square with 192 degrees of freedom over 192: below 0.5 about once in 1e9).
    const ComparisonLayout layout{64, 64, 8, {}};
    const double unitVariance = 0.04, units = 16;
    const ReferenceStatistics reference =
        referenceStatistics(layout, {flatImage(64, 64, 2.0f, float(unitVariance / 1e6))}, 1e6);
    ComparisonSettings settings;
    settings.submissionUnits = units;
    settings.familyAlpha = 0.001;
    settings.replayFloor = 0.1;
    const Comparison copy = compareWithReference(reference, flatImage(64, 64, 2.0f, 0.0f), settings);
    CHECK(copy.closenessTests == 64 * 3);
    CHECK(copy.meanSquaredBlockZ == Approx(0.0).margin(1e-9));
    CHECK(copy.rejectedCount == 0);
    CHECK(copy.tooClose);
    CHECK_FALSE(copy.passed());
    std::mt19937_64 generator(20261218);
    std::normal_distribution<double> noise(0.0, std::sqrt(unitVariance / units));
    ChannelImage render = flatImage(64, 64, 2.0f, 0.0f);
    for (const char* name : {"R", "G", "B"})
        for (float& value : render.channels[name]) value = float(2.0 + noise(generator));
    const Comparison rendered = compareWithReference(reference, render, settings);
    INFO("mean z^2 of a render with the stated noise: " << rendered.meanSquaredBlockZ);
    CHECK(rendered.meanSquaredBlockZ > 0.5);
    CHECK(rendered.meanSquaredBlockZ < 1.5);
    CHECK_FALSE(rendered.tooClose);
    // Without a floor nothing is looked for.
    settings.replayFloor = 0;
    CHECK_FALSE(compareWithReference(reference, flatImage(64, 64, 2.0f, 0.0f), settings).tooClose);
}
