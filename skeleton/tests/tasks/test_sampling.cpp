// A1.1 and A1.2: the samplers draw from the densities they claim (chi-square tests, at a
// family-wise false-failure rate of 1% per test case, Sidak-corrected over its members).
#include "../support/light_sample.h"
#include "../support/scene_fixture.h"
#include "../support/statistics.h"
#include "lights.h"
#include "sampling.h"

#include "../support/catch.h"

using namespace caustic;

TEST_CASE("A1.1 cosine-weighted hemisphere sampling matches cos(theta)/pi (chi-square)", "[statistical][A1.1]")
{
    // Under the density cos/pi, (cos^2 theta, phi) is uniform on [0,1] x [0, 2pi): equal cells.
    const std::vector<Vec3> normals = {Vec3(0, 0, 1), Vec3(0, 0, -1), Vec3(0, 1, 0), glm::normalize(Vec3(1, -2, 0.5)),
                                       glm::normalize(Vec3(-0.3, 0.1, -0.9))};
    const double level = testing::sidakLevel(0.01, int(normals.size()));
    constexpr int kThetaCells = 10, kPhiCells = 20, kSamples = 100000;
    for (const Vec3& normal : normals) {
        const OrthonormalBasis frame(normal);
        std::vector<double> observed(kThetaCells * kPhiCells, 0.0);
        std::vector<double> expected(observed.size(), double(kSamples) / observed.size());
        int belowHorizon = 0;
        testing::forEachSample(testing::testSeed(), kSamples, [&](long long) {
            const double u1 = uniform01(), u2 = uniform01();
            const Vec3 d = sampleCosineHemisphere(normal, u1, u2);
            const double z = glm::dot(d, normal);
            if (z < 0.0 || std::abs(glm::length(d) - 1.0) > 1e-9) {
                ++belowHorizon;
                return;
            }
            double phi = std::atan2(glm::dot(d, frame.bitangent), glm::dot(d, frame.tangent));
            if (phi < 0.0) phi += 2.0 * kPi;
            const int i = std::min(kThetaCells - 1, int(z * z * kThetaCells));
            const int j = std::min(kPhiCells - 1, int(phi / (2.0 * kPi) * kPhiCells));
            observed[i * kPhiCells + j] += 1.0;
        });
        INFO("normal " << normal.x << ' ' << normal.y << ' ' << normal.z);
        INFO(belowHorizon << " of " << kSamples << " directions were below the surface or not unit length");
        CHECK(belowHorizon == 0);
        // A p-value under the level: the directions are not distributed as cos(theta)/pi about
        // this normal (uniform over the hemisphere, sqrt on the wrong variable, another axis).
        INFO("chi-square p-value of the directions against cos(theta)/pi over " << kThetaCells * kPhiCells
                                                                                << " cells; it must exceed " << level);
        CHECK(testing::chiSquarePValue(observed, expected) > level);
    }
}

TEST_CASE("A1.2 area-light points are uniform over the square (chi-square)", "[statistical][A1.2]")
{
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0.3, 2, -0.1, rotate(1, 0, 0, 1.5707963267948966, scale(0.5, 1.5, 1,
    square { material = { emissive = (4, 4, 4); }; }))))");
    INFO("the framework made one AreaLight from the scene's emissive square (lights.h, scene.cpp)");
    REQUIRE(scene->lights().size() == 1);
    const auto& light = dynamic_cast<const AreaLight&>(*scene->lights()[0]);
    const std::vector<Vec3> points = {Vec3(0.3, 0, -0.1), Vec3(2, 1, 1), Vec3(0, 1.9, 0)};
    const double level = testing::sidakLevel(0.01, int(points.size()));
    constexpr int kCells = 8, kSamples = 64000;
    const Parallelogram& square = light.square;
    const Vec3 crossUV = glm::cross(square.edgeU, square.edgeV);
    for (const Vec3& P : points) {
        std::vector<double> observed(kCells * kCells, 0.0),
            expected(observed.size(), double(kSamples) / observed.size());
        int offSquare = 0;
        testing::forEachSample(testing::testSeed(), kSamples, [&](long long) {
            const testing::LightSample info = testing::sampleAreaLight(light, P);
            const Vec3 local = P + info.distance * info.direction - square.corner;
            const double u = glm::dot(glm::cross(local, square.edgeV), crossUV) / glm::dot(crossUV, crossUV);
            const double v = glm::dot(glm::cross(square.edgeU, local), crossUV) / glm::dot(crossUV, crossUV);
            if (u < -1e-9 || u > 1 + 1e-9 || v < -1e-9 || v > 1 + 1e-9) {
                ++offSquare;
                return;
            }
            const int i = std::clamp(int(u * kCells), 0, kCells - 1), j = std::clamp(int(v * kCells), 0, kCells - 1);
            observed[i * kCells + j] += 1.0;
        });
        INFO("shading point " << P.x << ' ' << P.y << ' ' << P.z);
        INFO(offSquare << " of " << kSamples << " light points (P + distance * direction) lay off light.square");
        CHECK(offSquare == 0);
        // Under the level: the points are not uniform over the square (e.g. a fixed point, or
        // u and v not independent uniform numbers).
        INFO("chi-square p-value of the points against uniform over " << kCells * kCells << " cells; it must exceed "
                                                                      << level);
        CHECK(testing::chiSquarePValue(observed, expected) > level);
    }
}
