// A2.1 - A2.5: photon emission, which photons go in which map, density estimation against
// closed forms, and the factor pi of final gathering. Statistical checks are at a
// family-wise false-failure rate of 1% per test case.
#include "../support/analytic.h"
#include "../support/scene_fixture.h"
#include "../support/statistics.h"
#include "lights.h"
#include "photon_integrator.h"
#include "sampling.h"

#include <catch2/catch.hpp>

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
    CHECK(testing::chiSquarePValue(cosineCells, std::vector<double>(kCells, kSamples / double(kCells))) > level);
    CHECK(testing::chiSquarePValue(pointCells,
                                   std::vector<double>(kCells * kCells, kSamples / double(kCells * kCells))) > level);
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
    CHECK(testing::chiSquarePValue(zCells, expected) > level);
    CHECK(testing::chiSquarePValue(phiCells, expected) > level);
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

TEST_CASE("A2.4 the k-nearest estimate uses the k-th photon's distance and this side's photons only", "[unit][A2.4]")
{
    // Four photons of flux 1 on the floor at distance 0.1, one below it (other side).
    std::vector<Photon> photons;
    for (int i = 0; i < 4; ++i) {
        const double angle = i * kPi / 2;
        photons.push_back(Photon{Vec3(0.1 * std::cos(angle), 0, 0.1 * std::sin(angle)), Vec3(0, -1, 0), Vec3(0, 1, 0),
                                 Radiance(1.0), nullptr});
    }
    photons.push_back(Photon{Vec3(0, -1e-4, 0), Vec3(0, 1, 0), Vec3(0, -1, 0), Radiance(100.0), nullptr});
    PhotonMap map;
    map.build(photons);
    const Radiance radiance = estimateReflectedRadiance(map, floorHit(Vec3(0.0)), Vec3(1.0), PhotonLookup{5, 1.0});
    // k = 5 photons found: the 5th (farthest) is at 0.1, so E = 4 / (pi 0.01).
    CHECK(radiance.x == Approx(kInvPi * 4.0 / (kPi * 0.01)));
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
