// The stability suite: each scene of tests/scenes/stability/ is built to break one method
// (stability_cases.h says how). What must hold everywhere is asserted exactly (no NaN, Inf
// or negative sample, ever); where a method is consistent, its error falls with effort and
// unbiased methods agree; where it is not, the failure is asserted as measured, so that a
// change in it is noticed. tests/docs/stability.md has the table of what a TA should expect.
//
// Statistical checks state their false-failure rate; every threshold was checked with
// CAUSTIC_TEST_SEED = 1..20 (the measured margins are in the comments). Renders are
// 32 x 32 pixels on one thread, so the whole suite takes seconds.
#include "../../skeleton/tests/support/scene_fixture.h"
#include "../../skeleton/tests/support/statistics.h"
#include "camera.h"
#include "stability_cases.h"

#include <boost/math/distributions/normal.hpp>
#include "../../skeleton/tests/support/catch.h"

#include <algorithm>
#include <fstream>
#include <sstream>

using namespace caustic;
using namespace caustic::stability;

namespace {

constexpr int kSize = 32;

MethodSetting setting(const std::string& label)
{
    for (const MethodSetting& s : suiteSettings())
        if (s.label == label) return s;
    throw std::runtime_error("no suite setting " + label);
}

const StabilityCase& stabilityCase(const std::string& name)
{
    static const std::vector<StabilityCase> cases = stabilityCases();
    for (const StabilityCase& c : cases)
        if (c.name == name) return c;
    throw std::runtime_error("no stability case " + name);
}

// Seeds of this run: distinct per test (offset) and per CAUSTIC_TEST_SEED.
std::uint64_t seedFor(int offset, int index)
{
    return testing::testSeed() * 100000 + std::uint64_t(offset) * 100 + std::uint64_t(index);
}

struct SeedRuns {
    std::vector<Metrics> metrics;
    std::vector<RenderResult> results;
    testing::RunningStatistics region(const std::string& name) const
    {
        testing::RunningStatistics s;
        for (const Metrics& m : metrics) s.add(m.regionMean.at(name));
        return s;
    }
};

SeedRuns runSeeds(const std::string& caseName, const MethodSetting& method, int seeds, int offset,
                  const Film* reference = nullptr)
{
    const auto scene = loadStabilityScene(caseName);
    const auto pixels = regionPixels(*scene, stabilityCase(caseName).regions, kSize);
    SeedRuns runs;
    for (int i = 0; i < seeds; ++i) {
        runs.results.push_back(renderWith(*scene, method, kSize, seedFor(offset, i)));
        runs.metrics.push_back(measure(runs.results.back(), reference, pixels));
    }
    return runs;
}

// Two-sided p-value of "films a and b have the same mean" for channel c, from one render
// each: the image means' standard errors come from the pixels' variances of the mean, which
// is right for path tracing (its pixels are independent), not for photon mapping.
double imageMeanPValue(const Film& a, const Film& b, int c)
{
    double sumA = 0.0, sumB = 0.0, variance = 0.0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            sumA += a.pixel(x, y).mean()[c];
            sumB += b.pixel(x, y).mean()[c];
            variance += a.pixel(x, y).varianceOfMean()[c] + b.pixel(x, y).varianceOfMean()[c];
        }
    const double z = (sumA - sumB) / std::sqrt(variance);
    return 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::abs(z)));
}

// The same for the mean over a region's pixels (channels averaged, taken as perfectly
// correlated, which bounds the variance of their mean from above).
double regionMeanPValue(const Film& a, const Film& b, const std::vector<int>& pixels)
{
    double sumA = 0.0, sumB = 0.0, variance = 0.0;
    for (int i : pixels) {
        const PixelStatistics &pa = a.pixel(i % a.width(), i / a.width()), &pb = b.pixel(i % b.width(), i / b.width());
        double sdA = 0.0, sdB = 0.0;
        for (int c = 0; c < 3; ++c) {
            sumA += pa.mean()[c] / 3.0, sumB += pb.mean()[c] / 3.0;
            sdA += std::sqrt(pa.varianceOfMean()[c]) / 3.0, sdB += std::sqrt(pb.varianceOfMean()[c]) / 3.0;
        }
        variance += sdA * sdA + sdB * sdB;
    }
    const double z = (sumA - sumB) / std::sqrt(variance);
    return 2.0 * boost::math::cdf(boost::math::complement(boost::math::normal(), std::abs(z)));
}

double median(std::vector<double> values)
{
    std::sort(values.begin(), values.end());
    const std::size_t n = values.size();
    return n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

TEST_CASE("stability: no method returns a NaN, infinite or negative sample in any scene of the suite", "[stability]")
{
    // Must hold without exception: the render loop counts such samples (badSamples) and
    // leaves them out, so a non-zero count is a bug however rare.
    for (const StabilityCase& c : stabilityCases())
        for (const char* label : {"path-16spp", "path-no-nee-16spp", "photon-5k"}) {
            const SeedRuns runs = runSeeds(c.name, setting(label), 2, 1);
            for (const Metrics& m : runs.metrics) {
                INFO(c.name << " by " << label << ": " << m.badSamples << " bad samples, " << m.nonFinitePixels
                            << " non-finite and " << m.negativePixels << " negative pixel values");
                CHECK(m.badSamples == 0);
                CHECK(m.nonFinitePixels == 0);
                CHECK(m.negativePixels == 0);
            }
        }
}

TEST_CASE("stability: the path tracers' error falls with effort (x4 spp) where they are consistent", "[stability]")
{
    // relMSE against a 2048-spp path-traced reference, median of 4 seeds, must fall by half
    // when spp grow x4 (it falls x4 in expectation; the reference's own noise adds 3% of the
    // 16-spp error). Measured over 20 seeds: ratios 0.16 - 0.34. Not light-near-wall: there
    // light sampling's heavy tail makes relMSE itself erratic (see its test).
    for (const char* name : {"camera-in-glass", "divided-box"}) {
        const auto scene = loadStabilityScene(name);
        const RenderResult reference = renderWith(*scene, pathReference(2048), kSize, seedFor(2, 99));
        for (const char* method : {"path", "path-no-nee"}) {
            const std::string low = std::string(method) + "-16spp", high = std::string(method) + "-64spp";
            std::vector<double> lowErrors, highErrors;
            for (const Metrics& m : runSeeds(name, setting(low), 4, 3, &reference.film).metrics)
                lowErrors.push_back(m.relMSE);
            for (const Metrics& m : runSeeds(name, setting(high), 4, 4, &reference.film).metrics)
                highErrors.push_back(m.relMSE);
            INFO(name << " by " << method << ": median relMSE " << median(lowErrors) << " at 16 spp, "
                      << median(highErrors) << " at 64 spp");
            CHECK(median(highErrors) < 0.5 * median(lowErrors));
        }
    }
}

TEST_CASE("stability small-light-glass: path tracing's caustic comes as fireflies, the caustic map's does not",
          "[stability]")
{
    // The caustic under the ball (floor within 10 cm of its axis, 14 pixels) is reached by
    // the path tracer only when a floor bounce passes through the ball into the 4 cm light:
    // such a sample is worth Le = 2000 (every weight is 1), 31 in a 64-spp pixel, where the
    // caustic's mean is about 3 (peak 17). So a 64-spp render holds about 1.3 such samples
    // in the whole caustic. Stated failure, over 8 seeds: the brightest caustic pixel exceeds
    // 5 x the caustic map's mean (no hit in all 8: probability e^-10 = 5e-5), and most
    // caustic pixels are dark (below 5% of the caustic map's mean: expected 90%, asserted
    // > 50%; over 20 seeds 88% - 96%). The caustic map has no dark caustic pixel (over 20
    // seeds: none), and path tracing's brightest was 8 - 34 x the caustic map's mean.
    const StabilityCase c = stabilityCase("small-light-glass");
    const auto scene = loadStabilityScene(c.name);
    const auto pixels = regionPixels(*scene, c.regions, kSize).at("caustic");
    REQUIRE(pixels.size() >= 10);
    const SeedRuns path = runSeeds(c.name, setting("path-64spp"), 8, 5);
    const SeedRuns photon = runSeeds(c.name, setting("photon-5k"), 2, 6);
    const double photonMean = photon.region("caustic").mean;
    auto darkFraction = [&](const SeedRuns& runs) {
        int dark = 0, all = 0;
        for (const RenderResult& r : runs.results)
            for (int i : pixels) {
                dark += regionMax(r.film, {i}) < 0.05 * photonMean;
                ++all;
            }
        return double(dark) / all;
    };
    double pathMax = 0.0;
    for (const RenderResult& r : path.results) pathMax = std::max(pathMax, regionMax(r.film, pixels));
    INFO("caustic: photon mapping's mean " << photonMean << "; path tracing's brightest pixel " << pathMax
                                           << "; dark pixels: path tracing " << darkFraction(path)
                                           << ", photon mapping " << darkFraction(photon));
    CHECK(pathMax > 5.0 * photonMean);
    CHECK(darkFraction(path) > 0.5);
    CHECK(darkFraction(photon) == 0.0);
}

TEST_CASE("stability glass-point-light: path tracing renders exactly black, photon mapping finds the known floor",
          "[stability]")
{
    // A point light at the centre of a glass ball: light sampling's shadow ray is blocked by
    // the ball and no bounce can hit a point, so the path tracers' expected value is missing
    // (every pixel exactly 0, deterministically). Photon mapping carries all of it in the
    // caustic map; the floor's true radiance is (kd / pi) I h / d^3 (the ball does not bend
    // light from its centre; scene file), averaged here over each pixel on an 8 x 8 grid.
    const StabilityCase c = stabilityCase("glass-point-light");
    for (const char* label : {"path-16spp", "path-no-nee-16spp"}) {
        const SeedRuns runs = runSeeds(c.name, setting(label), 1, 7);
        INFO(label << ": largest pixel " << runs.metrics[0].maxPixel);
        CHECK(runs.metrics[0].maxPixel == 0.0);
    }
    const auto scene = loadStabilityScene(c.name);
    const Camera camera(scene->cameraDescription(), kSize, kSize);
    const Vec3 light(0.0, 1.0, 0.0);
    const double kd = 0.5, intensity = 4.0;
    std::vector<int> floorPixels;
    double analyticSum = 0.0;
    for (int y = 0; y < kSize; ++y)
        for (int x = 0; x < kSize; ++x) {
            double sum = 0.0;
            bool allFloor = true;
            for (int j = 0; j < 8 && allFloor; ++j)
                for (int i = 0; i < 8 && allFloor; ++i) {
                    Hit hit;
                    const bool found = scene->intersect(camera.generateRay(x + (i + 0.5) / 8, y + (j + 0.5) / 8), hit);
                    allFloor = found && onFloor(&hit);
                    if (!allFloor) break;
                    const double d = glm::length(light - hit.position);
                    sum += kd * kInvPi * intensity * light.y / (d * d * d);
                }
            if (!allFloor) continue;
            floorPixels.push_back(y * kSize + x);
            analyticSum += sum / 64.0;
        }
    const double analytic = analyticSum / floorPixels.size();
    // Photon mapping, 4 seeds: the floor's mean over seeds against the closed form. The
    // difference is the density estimate's bias plus the ball's light sent back to the
    // floor (< 1%): measured over 20 seeds -0.3% to +0.3%; bound 2%.
    const SeedRuns photon = runSeeds(c.name, setting("photon-20k"), 4, 8);
    testing::RunningStatistics floor;
    for (const RenderResult& r : photon.results) {
        double sum = 0.0;
        for (int i : floorPixels) {
            const Radiance m = r.film.pixel(i % kSize, i / kSize).mean();
            sum += (m[0] + m[1] + m[2]) / 3.0;
        }
        floor.add(sum / floorPixels.size());
    }
    INFO("floor (" << floorPixels.size() << " pixels): photon mapping " << floor.mean << " +- " << floor.standardError()
                   << ", closed form " << analytic);
    CHECK(std::abs(floor.mean / analytic - 1.0) < 0.02);
}

TEST_CASE("stability light-near-wall: light sampling's 1/d^2 makes fireflies below the light, both tracers agree",
          "[stability]")
{
    // Light sampling's estimate Le cos cos A / d^2 of a point a distance s below the light
    // has a variance that grows like 1 / s^2: within a centimetre of the light most of the
    // irradiance comes from light points closer than s, drawn with probability ~ s^2 / A,
    // each worth ~ Le A / (4 s^2). The bounce-only tracer's samples are bounded by Le = 10
    // (a path ends on the light it hits, and every weight is 1), so no pixel of it exceeds
    // 10. Stated failure, over 32 seeds at 4 spp: light sampling's brightest pixel in the
    // band below the light exceeds that bound (over 20 seeds: 56 - 1010). Its band mean is
    // typically LOW (it is carried by rare huge samples: over 20 seeds, light sampling 2.50
    // against 2.62 for the bounce-only tracer at 64 spp), so no t-test is made there. Below
    // the band the two unbiased tracers agree: z-test of the region mean from the pixels'
    // variances, 8 renders of 64 spp pooled, at alpha 0.001 (over 20 seeds the smallest p
    // was 0.025). On the rest of the wall light sampling is the less noisy by far: seed-to-
    // seed spread ratio < 1 (over 20 seeds 0.03 - 0.59, the largest from indirect light
    // through the band).
    const StabilityCase c = stabilityCase("light-near-wall");
    const auto scene = loadStabilityScene(c.name);
    const auto pixels = regionPixels(*scene, c.regions, kSize);
    const SeedRuns nee = runSeeds(c.name, setting("path-64spp"), 8, 9);
    const SeedRuns bounce = runSeeds(c.name, setting("path-no-nee-64spp"), 8, 10);
    const std::vector<int>& band = pixels.at("band below the light");
    double neeMax = 0.0, bounceMax = 0.0;
    // The tail is P(sample > x) ~ 1 / x, so the brightest pixel grows with the number of
    // renders, not with their spp: 32 renders of 4 spp.
    for (const RenderResult& r : runSeeds(c.name, MethodSetting{"path-4spp", "path", 4}, 32, 19).results)
        neeMax = std::max(neeMax, regionMax(r.film, band));
    for (const RenderResult& r : runSeeds(c.name, MethodSetting{"path-no-nee-4spp", "path-no-nee", 4}, 32, 20).results)
        bounceMax = std::max(bounceMax, regionMax(r.film, band));
    // The 8 renders of each pooled into one film of 8 x 64 spp.
    auto pooled = [](const SeedRuns& runs) {
        Film film(kSize, kSize);
        for (const RenderResult& r : runs.results)
            for (int y = 0; y < kSize; ++y)
                for (int x = 0; x < kSize; ++x) {
                    PixelStatistics& to = film.pixel(x, y);
                    const PixelStatistics& from = r.film.pixel(x, y);
                    to.sum += from.sum, to.sumOfSquares += from.sumOfSquares, to.count += from.count;
                }
        return film;
    };
    const double p = regionMeanPValue(pooled(nee), pooled(bounce), pixels.at("wall below the band"));
    const auto neeWall = nee.region("wall"), bounceWall = bounce.region("wall");
    const double wallRatio = std::sqrt(neeWall.variance() / bounceWall.variance());
    INFO("band, 4 spp: brightest pixel: light sampling "
         << neeMax << ", bounces only " << bounceMax << "; band mean at 64 spp "
         << nee.region("band below the light").mean << " against " << bounce.region("band below the light").mean);
    INFO("below the band: p = " << p << "; wall: spread ratio light sampling / bounces only " << wallRatio);
    CHECK(bounceMax <= 10.0 + 1e-9);
    CHECK(neeMax > 10.0);
    CHECK(p > 0.001);
    CHECK(wallRatio < 1.0);
}

TEST_CASE("stability divided-box: no light reaches the dark room by path tracing, photon mapping leaks 0.1-3%",
          "[stability]")
{
    // Truth: exactly 0 in the dark room. The path tracers give 0 there except for a shadow
    // ray from within 1e-7 m of the divider's foot, which Scene::occluded's epsilon lets pass
    // (rare, one sample is worth 1e-5 of the lit room's mean): bound 1e-3 of the lit room.
    // Photon mapping's final gathering reads radiance precomputed at the nearest photon within
    // maxRadius, and the nearest one to the dark side of the divider lies on the lit side:
    // light leaks under the wall, and from there into the whole dark room. Measured over 20
    // seeds: 0.52% - 0.63% of the lit room's mean with 5 k photons and 0.52% - 0.59% with 20 k
    // (the leak is bounded by maxRadius, not by the photon count); the path tracers gave
    // exactly 0 in all 20. Asserted: photon mapping within 0.1% - 3%.
    for (const char* label : {"path-16spp", "path-no-nee-16spp", "photon-5k", "photon-20k"}) {
        const SeedRuns runs = runSeeds("divided-box", setting(label), 2, 11);
        const double dark = runs.region("dark room").mean, lit = runs.region("lit room").mean;
        INFO(label << ": dark room " << dark << ", lit room " << lit << ", ratio " << dark / lit);
        REQUIRE(lit > 0.1);
        if (std::string(label).rfind("photon", 0) == 0) {
            CHECK(dark > 1e-3 * lit);
            CHECK(dark < 3e-2 * lit);
        } else {
            CHECK(dark < 1e-3 * lit);
        }
    }
}

TEST_CASE("stability glass-furnace: every sample is exactly 1 unless cut at the depth cap, also 10 km out",
          "[stability]")
{
    // In the furnace every path ends on a wall of radiance 1 with weight exactly 1 (lossless
    // glass), so each camera sample is 1, or 0 when its path was cut at the depth cap. So
    // for every pixel, mean <= 1, and over the image the samples missing from the 1s are
    // exactly the truncated paths: anything else is a numerical error in the glass (a ray
    // trapped, lost through a seam of the box, or a weight off 1). Deterministic; over 20
    // seeds no path was cut and no sample was missing. (Planted: a glass weight of 0.999 fails.)
    for (const char* name : {"glass-furnace", "glass-furnace-far"})
        for (const char* label : {"path-64spp", "path-no-nee-64spp", "photon-5k"}) {
            const MethodSetting method = setting(label);
            const SeedRuns runs = runSeeds(name, method, 1, 12);
            const Film& film = runs.results[0].film;
            // The number of camera samples per estimate: photon mapping averages its spp.
            const double samplesPerEstimate = method.method == "photon" ? method.spp : 1.0;
            double missing = 0.0, largest = 0.0;
            for (int y = 0; y < kSize; ++y)
                for (int x = 0; x < kSize; ++x) {
                    const PixelStatistics& p = film.pixel(x, y);
                    largest = std::max(largest, p.mean()[0]);
                    missing += (1.0 - p.mean()[0]) * p.count * samplesPerEstimate;
                }
            const double truncated = double(runs.metrics[0].truncatedPaths);
            INFO(name << " by " << label << ": largest pixel - 1 = " << largest - 1.0 << ", samples missing " << missing
                      << ", truncated paths " << truncated);
            CHECK(largest <= 1.0 + 1e-12);
            CHECK(std::abs(missing - truncated) < 1e-6 * kSize * kSize * 64);
        }
}

TEST_CASE("stability camera-on-wall: a camera exactly on a wall's plane sees the wall's back, 1 mm inside the room",
          "[stability]")
{
    // Stated, measured failure. The camera sits on the plane of the left wall, whose rotated
    // normal carries rounding: its rays meet the wall at t ~ 1e-16 (> 0, the camera's tMin)
    // and see its back, so the image is exactly black for every method; 1 mm inside the room
    // the camera sees the room. If camera rays learn to start off the surface they begin on
    // (a tMin like spawnRay's offset), this test fails: then assert agreement instead.
    for (const char* label : {"path-16spp", "path-no-nee-16spp", "photon-5k"}) {
        const SeedRuns onWall = runSeeds("camera-on-wall", setting(label), 1, 13);
        INFO(label << ": camera on the wall, image mean " << onWall.metrics[0].regionMean.at("image"));
        CHECK(onWall.metrics[0].maxPixel == 0.0);
    }
    const auto nearWall = loadStabilityScene("camera-near-wall");
    const RenderResult inside = renderWith(*nearWall, setting("path-16spp"), kSize, seedFor(13, 50));
    const Metrics m = measure(inside, nullptr, regionPixels(*nearWall, {{"image", 0, 0, 1, 1, nullptr}}, kSize));
    INFO("camera 1 mm inside the room: image mean " << m.regionMean.at("image"));
    CHECK(m.regionMean.at("image") > 0.1);
}

TEST_CASE("stability camera-in-glass: every method renders the same room from inside a glass ball", "[stability]")
{
    // Both path tracers are unbiased: their image means agree, z-test per channel from one
    // 64-spp render each at Sidak alpha 0.001 over the 3 channels (65 k samples per render;
    // over 20 seeds the smallest p was 0.075). Photon mapping is biased by its density
    // estimates: measured -0.7% to -2.8% against path tracing over 20 seeds; asserted within 6%.
    const auto scene = loadStabilityScene("camera-in-glass");
    const RenderResult nee = renderWith(*scene, setting("path-64spp"), kSize, seedFor(14, 0));
    const RenderResult bounce = renderWith(*scene, setting("path-no-nee-64spp"), kSize, seedFor(15, 0));
    const double level = testing::sidakLevel(0.001, 3);
    for (int c = 0; c < 3; ++c) {
        const double p = imageMeanPValue(nee.film, bounce.film, c);
        INFO("channel " << c << ": path against path-no-nee, p = " << p);
        CHECK(p > level);
    }
    const SeedRuns photon = runSeeds("camera-in-glass", setting("photon-5k"), 2, 16);
    const auto pixels = regionPixels(*scene, stabilityCase("camera-in-glass").regions, kSize);
    const double pathMean = measure(nee, nullptr, pixels).regionMean.at("image");
    const double photonMean = photon.region("image").mean;
    INFO("image mean: path " << pathMean << ", photon " << photonMean);
    CHECK(std::abs(photonMean / pathMean - 1.0) < 0.06);
}

TEST_CASE("stability camera-inside-diffuse: inside a closed diffuse ball every method renders black", "[stability]")
{
    // No light enters the ball. The only light that can appear comes through Scene::occluded's
    // epsilon: a shadow ray that grazes the inside leaves the ball again within 1e-7 m of its
    // start, which is ignored; its cosine is then below 1e-7 / (2 r), so what it adds is below
    // 1e-6 (measured: one sample of 1e-7 in 2 M). Photon mapping must not count the photons on
    // the outside of the shell, a distance 0 away, nor gather from them (over 20 seeds: every
    // pixel exactly 0).
    for (const char* label : {"path-64spp", "path-no-nee-64spp", "photon-5k"}) {
        const SeedRuns runs = runSeeds("camera-inside-diffuse", setting(label), 1, 17);
        INFO(label << ": largest pixel " << runs.metrics[0].maxPixel);
        CHECK(runs.metrics[0].maxPixel < 1e-6);
    }
}

TEST_CASE("stability: path-no-nee agrees with path on the diffuse cornell-box (both unbiased)", "[stability]")
{
    // The image mean per channel, from one render each: z-test at Sidak alpha 1e-4 over the
    // 3 channels (16 k and 65 k samples). Light sampling's samples are heavy-tailed, so the
    // tail of p is heavier than nominal: over 220 seeds 2% had p < 0.01 and the smallest was
    // 5.6e-5, above the per-channel level 3.3e-5; so no seed failed. It catches gross errors
    // (emission counted twice or never: +-30%), not a 1% bias (the difference's standard
    // error is 2.6%).
    std::ifstream file(std::string(CAUSTIC_SOURCE_DIR) + "/assignments/monte-carlo/scenes/cornell-box.ray");
    std::stringstream text;
    text << file.rdbuf();
    const auto scene = testing::sceneFromText(text.str());
    const RenderResult nee = renderWith(*scene, setting("path-16spp"), kSize, seedFor(18, 0));
    const RenderResult bounce = renderWith(*scene, setting("path-no-nee-64spp"), kSize, seedFor(18, 1));
    const double level = testing::sidakLevel(1e-4, 3);
    for (int c = 0; c < 3; ++c) {
        const double p = imageMeanPValue(nee.film, bounce.film, c);
        INFO("channel " << c << ": p = " << p);
        CHECK(p > level);
    }
}
