// A2.1 - A2.5: photon emission, which photons go in which map, density estimation against
// closed forms, and the factor pi of final gathering. Statistical checks are at a
// family-wise false-failure rate of 1% per test case.
#include "../support/analytic.h"
#include "../support/scene_fixture.h"
#include "../support/statistics.h"
#include "lights.h"
#include "photon_integrator.h"
#include "sampling.h"

#include "../support/catch.h"

using namespace caustic;

namespace {

const char* const kSquareLightScene = R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5,
    square { material = { emissive = (3, 3, 3); }; })))
translate(0, 0, 0, rotate(1, 0, 0, -1.5707963267948966, scale(20,
    square { material = { diffuse = (0.5, 0.5, 0.5); }; })))
)";

const char* const kPointLightScene = R"(SBT-raytracer 1.0
point_light { position = (0, 1, 0); color = (2, 2, 2); }
translate(0, 0, 0, rotate(1, 0, 0, -1.5707963267948966, scale(20,
    square { material = { diffuse = (0.5, 0.5, 0.5); }; })))
)";

// A diffuse floor, a mirror ball above it at (0, 1, 0), a glass ball at (3, 1, 0).
const char* const kSpecularScene = R"(SBT-raytracer 1.0
rotate(1, 0, 0, -1.5707963267948966, scale(20, square { material = { diffuse = (0.5, 0.5, 0.5); }; }))
translate(0, 1, 0, scale(0.5, sphere { material = { reflective = (1, 1, 1); }; }))
translate(3, 1, 0, scale(0.5, sphere { material = { transmissive = (1, 1, 1); index = 1.5; }; }))
)";

Hit floorHit(const Vec3& position)
{
    Hit hit;
    hit.position = position;
    hit.normal = Vec3(0, 1, 0);
    hit.frontFace = true;
    return hit;
}

}  // namespace

TEST_CASE("A2.1 area-light photons: flux pi Le A and cosine-distributed directions", "[statistical][A2.1]")
{
    const auto scene = testing::sceneFromText(kSquareLightScene);
    const auto& light = dynamic_cast<const AreaLight&>(*scene->lights().at(0));
    constexpr int kCells = 10, kSamples = 50000;
    std::vector<double> cosineCells(kCells, 0.0), pointCells(kCells * kCells, 0.0);
    testing::forEachSample(testing::testSeed(), kSamples, [&](long long) {
        const EmittedPhoton photon = emitPhoton(light);
        REQUIRE(photon.flux.x == Approx(kPi * 0.25 * 3.0));
        const double cosine = glm::dot(photon.ray.direction, light.square.normal);
        REQUIRE(cosine >= 0.0);
        cosineCells[std::min(kCells - 1, int(cosine * cosine * kCells))] += 1.0;  // uniform in cos^2
        const Vec3 local = photon.ray.origin - light.square.corner;
        const double u = glm::dot(local, light.square.edgeU) / glm::dot(light.square.edgeU, light.square.edgeU);
        const double v = glm::dot(local, light.square.edgeV) / glm::dot(light.square.edgeV, light.square.edgeV);
        pointCells[std::clamp(int(u * kCells), 0, kCells - 1) * kCells + std::clamp(int(v * kCells), 0, kCells - 1)] +=
            1;
    });
    const double level = testing::sidakLevel(0.01, 2);
    // Under the level: the directions are not cosine-distributed about the light's normal.
    {
        INFO("chi-square p-value of the photon directions against cos(theta)/pi; it must exceed " << level);
        CHECK(testing::chiSquarePValue(cosineCells, std::vector<double>(kCells, kSamples / double(kCells))) > level);
    }
    // Under the level: the photons do not leave uniformly distributed points of the square.
    {
        INFO("chi-square p-value of the photon origins against uniform over the square; it must exceed " << level);
        CHECK(testing::chiSquarePValue(
                  pointCells, std::vector<double>(kCells * kCells, kSamples / double(kCells * kCells))) > level);
    }
}

TEST_CASE("A2.1 point-light photons: flux 4 pi I and uniform directions", "[statistical][A2.1]")
{
    const auto scene = testing::sceneFromText(kPointLightScene);
    const auto& light = dynamic_cast<const PointLight&>(*scene->lights().at(0));
    constexpr int kCells = 20, kSamples = 50000;
    std::vector<double> zCells(kCells, 0.0), phiCells(kCells, 0.0);
    testing::forEachSample(testing::testSeed(), kSamples, [&](long long) {
        const EmittedPhoton photon = emitPhoton(light);
        REQUIRE(photon.flux.x == Approx(4.0 * kPi * 2.0));
        REQUIRE(glm::length(photon.ray.origin - light.position) < 1e-9);
        const Vec3 d = photon.ray.direction;
        zCells[std::min(kCells - 1, int((d.z + 1.0) / 2.0 * kCells))] += 1.0;  // uniform in z (Archimedes)
        phiCells[std::min(kCells - 1, int((std::atan2(d.y, d.x) + kPi) / (2 * kPi) * kCells))] += 1.0;
    });
    const double level = testing::sidakLevel(0.01, 2);
    const std::vector<double> expected(kCells, kSamples / double(kCells));
    // Uniform over the sphere means z uniform in [-1, 1] and phi uniform: a p-value under the
    // level says which of the two is not (z = cos(theta) with theta uniform crowds the poles).
    {
        INFO("chi-square p-value of the photon directions' z against uniform in [-1, 1]; it must exceed " << level);
        CHECK(testing::chiSquarePValue(zCells, expected) > level);
    }
    {
        INFO("chi-square p-value of the photon directions' azimuth against uniform; it must exceed " << level);
        CHECK(testing::chiSquarePValue(phiCells, expected) > level);
    }
}

TEST_CASE("A2.2 global map: every diffuse landing is stored with the flux it arrived with", "[unit][A2.2]")
{
    const auto scene = testing::sceneFromText(kSpecularScene);
    // Straight down onto the floor, away from both balls.
    const EmittedPhoton down{Ray{Vec3(-5, 2, 0), Vec3(0, -1, 0)}, Radiance(1.0, 2.0, 3.0)};
    testing::forEachSample(testing::testSeed(), 200, [&](long long) {
        std::vector<Photon> stored;
        traceGlobalPhoton(*scene, down, stored);
        REQUIRE(!stored.empty());
        CHECK(stored[0].normal.y == Approx(1.0));
        CHECK(stored[0].direction.y == Approx(-1.0));
        // Every later landing is on the floor too (the balls are not diffuse), and every
        // weight on the way is 1 (kd 0.5 survives with probability 0.5; mirror and glass 1).
        for (const Photon& photon : stored) {
            CHECK(photon.position.y == Approx(0.0).margin(1e-9));
            CHECK(photon.flux.x == Approx(1.0));
            CHECK(photon.flux.z == Approx(3.0));
        }
    });
    std::vector<Photon> none;
    traceGlobalPhoton(*scene, EmittedPhoton{Ray{Vec3(0, 5, 0), Vec3(0, 1, 0)}, Radiance(1.0)}, none);
    CHECK(none.empty());  // into the sky
}

TEST_CASE("A2.3 caustic map: only landings after specular bounces alone", "[unit][A2.3]")
{
    const auto scene = testing::sceneFromText(kSpecularScene);
    testing::forEachSample(testing::testSeed(), 200, [&](long long) {
        std::vector<Photon> stored;
        // Straight onto the floor: direct light, not a caustic.
        traceCausticPhoton(*scene, EmittedPhoton{Ray{Vec3(-5, 2, 0), Vec3(0, -1, 0)}, Radiance(1.0)}, stored);
        CHECK(stored.empty());
        // Sideways onto the mirror ball 30 degrees below its equator: reflected 60 degrees
        // downwards onto the floor at x = 0.866, one caustic photon with the full flux.
        traceCausticPhoton(*scene, EmittedPhoton{Ray{Vec3(1.5, 0.75, 0), Vec3(-1, 0, 0)}, Radiance(2.0)}, stored);
        REQUIRE(stored.size() == 1);
        CHECK(stored[0].position.y == Approx(0.0).margin(1e-9));
        CHECK(stored[0].position.x == Approx(std::sqrt(3.0) / 2.0));
        CHECK(stored[0].flux.x == Approx(2.0));
        stored.clear();
        // Straight down through the glass ball's centre (Fresnel may reflect it up: then none).
        traceCausticPhoton(*scene, EmittedPhoton{Ray{Vec3(3, 4, 0), Vec3(0, -1, 0)}, Radiance(1.0)}, stored);
        CHECK(stored.size() <= 1);
        for (const Photon& photon : stored) {
            CHECK(std::abs(photon.position.x - 3.0) < 1e-6);
            CHECK(photon.flux.x == Approx(1.0));
        }
    });
}

TEST_CASE("A2.4 photon density under a square light matches the closed-form irradiance (t-test over passes)",
          "[statistical][A2.4]")
{
    // Only direct landings exist (the floor's reflections escape), so the reflected
    // radiance is (kd / pi) E. Fixed-radius estimates (k large) are unbiased for a smooth E
    // up to the curvature of E over the disc, far below the test's noise.
    const auto scene = testing::sceneFromText(kSquareLightScene);
    const PhotonLookup lookup{1000000, 0.05};
    const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(0.3, 0, 0.2), Vec3(-1.0, 0, 0.5)};
    std::vector<testing::RunningStatistics> passes(points.size());
    for (int pass = 0; pass < 24; ++pass) {
        PhotonMap map;
        map.build(tracePhotons(*scene, 100000, false, testing::testSeed(), std::uint64_t(pass), 2));
        for (std::size_t i = 0; i < points.size(); ++i) {
            Material floor(MaterialDescription{Vec3(0.5), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
            Hit hit = floorHit(points[i]);
            hit.material = &floor;
            passes[i].add(estimateReflectedRadiance(map, hit, floor.kd, lookup).y);
        }
    }
    const double level = testing::sidakLevel(0.01, int(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
        const Vec3& P = points[i];
        const double irradiance =
            3.0 * testing::rectangleIrradiance(-0.25 - P.x, 0.25 - P.x, -0.25 - P.z, 0.25 - P.z, 1.0);
        const double expected = 0.5 * kInvPi * irradiance;
        INFO("point " << i << ": " << passes[i].mean << " +- " << passes[i].standardError() << ", expected "
                      << expected);
        CHECK(testing::tTestPValue(passes[i], expected) > level);
    }
}

TEST_CASE("A2.4 photon density under a point light matches I cos / d^2 (t-test over passes)", "[statistical][A2.4]")
{
    const auto scene = testing::sceneFromText(kPointLightScene);
    const PhotonLookup lookup{1000000, 0.05};
    const std::vector<double> distances = {0.0, 0.5, 1.2};
    std::vector<testing::RunningStatistics> passes(distances.size());
    Material floor(MaterialDescription{Vec3(0.5), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
    for (int pass = 0; pass < 24; ++pass) {
        PhotonMap map;
        map.build(tracePhotons(*scene, 100000, false, testing::testSeed(), std::uint64_t(pass), 2));
        for (std::size_t i = 0; i < distances.size(); ++i) {
            Hit hit = floorHit(Vec3(distances[i], 0, 0));
            hit.material = &floor;
            passes[i].add(estimateReflectedRadiance(map, hit, floor.kd, lookup).x);
        }
    }
    const double level = testing::sidakLevel(0.01, int(distances.size()));
    for (std::size_t i = 0; i < distances.size(); ++i) {
        const double expected = 0.5 * kInvPi * testing::pointLightIrradiance(2.0, 1.0, distances[i]);
        INFO("distance " << distances[i] << ": " << passes[i].mean << " +- " << passes[i].standardError()
                         << ", expected " << expected);
        CHECK(testing::tTestPValue(passes[i], expected) > level);
    }
}

TEST_CASE("A2.4 the k-nearest estimate counts this side's photons strictly inside the k-th photon's distance",
          "[unit][A2.4]")
{
    // On the floor around the origin (normal +y), at distinct distances: two photons that
    // count, one on the other face right below the origin and one on a neighbouring wall at
    // x = -0.07 (both found, neither counts), and the 5th nearest at 0.1, which sets the
    // radius but lies on the disc's edge, not inside it. One far away is never found.
    const std::vector<Photon> photons = {
        Photon{Vec3(0.05, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0), Radiance(1.0), nullptr},
        Photon{Vec3(0, 0, 0.06), Vec3(0, -1, 0), Vec3(0, 1, 0), Radiance(2.0), nullptr},
        Photon{Vec3(0, -1e-4, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Radiance(100.0), nullptr},
        Photon{Vec3(-0.07, 0, 0), Vec3(-1, 0, 0), Vec3(1, 0, 0), Radiance(50.0), nullptr},
        Photon{Vec3(0, 0, -0.1), Vec3(0, -1, 0), Vec3(0, 1, 0), Radiance(4.0), nullptr},
        Photon{Vec3(0.3, 0, 0), Vec3(0, -1, 0), Vec3(0, 1, 0), Radiance(1000.0), nullptr},
    };
    PhotonMap map;
    map.build(photons);
    // k = 5 found within maxRadius 1: r = 0.1 (the 5th), E = (1 + 2) / (pi 0.1^2).
    const Radiance radiance = estimateReflectedRadiance(map, floorHit(Vec3(0.0)), Vec3(1.0), PhotonLookup{5, 1.0});
    CHECK(radiance.x == Approx(kInvPi * 3.0 / (kPi * 0.01)));
    // Fewer than k within maxRadius 0.065: r = 0.065 and every kept photon found counts.
    const Radiance capped = estimateReflectedRadiance(map, floorHit(Vec3(0.0)), Vec3(1.0), PhotonLookup{5, 0.065});
    CHECK(capped.x == Approx(kInvPi * 3.0 / (kPi * 0.065 * 0.065)));
}

namespace {

// A plane of uniform irradiance: `count` photons of flux 1 spread uniformly over the square
// [-side/2, side/2]^2 of the floor y = 0, so E = count / side^2 away from its edges.
std::vector<Photon> uniformFloorPhotons(std::uint64_t seed, std::uint64_t map, int count, double side,
                                        const Material* floor)
{
    RandomStream random(seed, 12, map);
    std::vector<Photon> photons;
    photons.reserve(std::size_t(count));
    for (int i = 0; i < count; ++i) {
        const double x = (random.nextDouble() - 0.5) * side, z = (random.nextDouble() - 0.5) * side;
        photons.push_back(Photon{Vec3(x, 0, z), Vec3(0, -1, 0), Vec3(0, 1, 0), Radiance(1.0), floor});
    }
    return photons;
}

}  // namespace

TEST_CASE("A2.4 on a plane of uniform irradiance the k = 50 estimate's mean is the irradiance (t-test, 0.3%)",
          "[statistical][A2.4]")
{
    // With the k - 1 photons strictly inside the k-th photon's distance r, (k - 1) / (pi r^2)
    // is an exactly unbiased density for uniformly spread photons, with or without the
    // maxRadius cap (derivations.md (g)); counting the k-th photon as well makes it
    // k / (k - 1) = 1.0204 times too bright at k = 50. One photon per unit area, r about 4;
    // the estimates of one map, on a grid 10 units inside its edges, are averaged into one
    // sample, and the maps are independent. Two settings: maxRadius 10 (never reached) and
    // maxRadius 4 (reached about half the time). Family-wise false-failure rate 1%; the
    // standard error is about 0.045% of E, so a bias of 0.3% fails with probability > 0.999.
    constexpr int kMaps = 24, kPhotons = 40000;
    constexpr double kSide = 200.0, kIrradiance = kPhotons / (kSide * kSide);
    const Material floor(MaterialDescription{Vec3(1.0), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
    const std::vector<double> maxRadii = {10.0, 4.0};
    std::vector<testing::RunningStatistics> maps(maxRadii.size());
    for (int m = 0; m < kMaps; ++m) {
        PhotonMap map;
        map.build(uniformFloorPhotons(testing::testSeed(), std::uint64_t(m), kPhotons, kSide, &floor));
        for (std::size_t setting = 0; setting < maxRadii.size(); ++setting) {
            testing::RunningStatistics estimates;
            for (double x = -90.0; x <= 90.0; x += 4.0)
                for (double z = -90.0; z <= 90.0; z += 4.0)
                    estimates.add(estimateReflectedRadiance(map, floorHit(Vec3(x, 0, z)), floor.kd,
                                                            PhotonLookup{50, maxRadii[setting]})
                                      .x);
            maps[setting].add(estimates.mean * kPi / kIrradiance);  // L_r = (kd / pi) E with kd = 1
        }
    }
    const double level = testing::sidakLevel(0.01, int(maxRadii.size()));
    for (std::size_t setting = 0; setting < maxRadii.size(); ++setting) {
        INFO("maxRadius " << maxRadii[setting] << ": estimate / E = " << maps[setting].mean << " +- "
                          << maps[setting].standardError() << " (counting the k-th photon too gives 1.0204)");
        REQUIRE(maps[setting].standardError() < 0.001);  // the power the 0.3% claim needs
        CHECK(testing::tTestPValue(maps[setting], 1.0) > level);
    }
}

TEST_CASE("A2.4 the precomputed global radiance, read at the nearest point as gathering does, keeps the mean (t-test)",
          "[statistical][A2.4]")
{
    // Final gathering reads the radiance precomputed at every 4th photon nearest to where
    // a ray ends (precomputeGlobalRadiance). On the uniform plane its mean over uniformly
    // spread reading points must still be (kd / pi) E: points estimated from the whole map
    // would give 1.02 (the photon counts itself) times 0.98 (nearest points favour sparse
    // surroundings) at k = 50, and 1.054 at k = 10, where the test runs to see it plainly.
    // Family-wise false-failure rate 1%.
    constexpr int kMaps = 24, kPhotons = 20000;
    constexpr double kSide = 100.0, kIrradiance = kPhotons / (kSide * kSide);
    const Material floor(MaterialDescription{Vec3(1.0), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
    testing::RunningStatistics maps;
    for (int m = 0; m < kMaps; ++m) {
        PhotonMap map;
        map.build(uniformFloorPhotons(testing::testSeed(), 1000 + std::uint64_t(m), kPhotons, kSide, &floor));
        const PrecomputedRadiance radiance = precomputeGlobalRadiance(map, 4, 1, PhotonLookup{10, 10.0});
        RandomStream random(testing::testSeed(), 13, std::uint64_t(m));
        testing::RunningStatistics readings;
        for (int i = 0; i < 4000; ++i) {
            const double x = (random.nextDouble() - 0.5) * 80.0, z = (random.nextDouble() - 0.5) * 80.0;
            readings.add(radiance.at(Vec3(x, 0, z), Vec3(0, 1, 0), 10.0).x);
        }
        maps.add(readings.mean * kPi / kIrradiance);
    }
    INFO("read radiance / ((kd / pi) E) = " << maps.mean << " +- " << maps.standardError());
    CHECK(testing::tTestPValue(maps, 1.0) > 0.01);
}

TEST_CASE("A2.5 final gathering: reflected radiance is kd times the mean gathered radiance (the factor pi)",
          "[unit][A2.5]")
{
    // A floor patch inside a diffuse ball of radius 1 whose precomputed radiance is L = 0.7
    // everywhere: every gathering ray reads 0.7, so the answer is exactly kd * 0.7. A missing
    // or doubled pi is off by a factor of 3.14.
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
scale(1, sphere { material = { diffuse = (0.5, 0.5, 0.5); }; })
rotate(1, 0, 0, -1.5707963267948966, scale(0.2, square { material = { diffuse = (0.6, 0.6, 0.6); }; }))
)");
    std::vector<Photon> photons;
    RandomStream random(3, 0, 0);
    for (int i = 0; i < 20000; ++i) {
        const double z = 1.0 - 2.0 * random.nextDouble(), phi = 2.0 * kPi * random.nextDouble();
        const double r = std::sqrt(1.0 - z * z);
        const Vec3 n(r * std::cos(phi), r * std::sin(phi), z);
        photons.push_back(Photon{n, n, -n, Radiance(1.0), nullptr});
    }
    PhotonMap globalMap, causticMap;
    globalMap.build(photons);
    PrecomputedRadiance radiance;
    radiance.build(globalMap, 1, 1, [](const Photon&) { return Radiance(0.7); });
    const RayTracer tracer(*scene);
    const PhotonContext context{tracer, globalMap, causticMap, radiance, PhotonLookup{50, 0.2}, 8};
    Hit patch = floorHit(Vec3(0.01, 0, -0.02));
    testing::forEachSample(testing::testSeed(), 100, [&](long long) {
        const Radiance gathered = finalGather(context, patch, Vec3(0.6, 0.3, 0.0));
        REQUIRE(gathered.x == Approx(0.6 * 0.7).epsilon(1e-9));
        REQUIRE(gathered.y == Approx(0.3 * 0.7).epsilon(1e-9));
        REQUIRE(gathered.z == 0.0);
    });
}
