// Check scenes for the classic bugs of A1.2 and A1.3, each with its closed-form answer.
// Neither bug shows in the canonical image: with direction and attenuation taken from two
// different light points, a 256-spp cornell-spheres still passes the block comparison
// (measured ratio 1.003: its light is small and far), and with hit.normal instead of
// hit.facingNormal() it is identical (no back face is ever lit there). Here the light is
// large and close, and the lit faces are back faces, so each bug moves the answer by many
// standard errors. Statistical checks are t-tests at a family-wise false-failure rate of
// 1% per test case (Sidak over points and channels).
#include "../support/analytic.h"
#include "../support/light_sample.h"
#include "../support/scene_fixture.h"
#include "../support/statistics.h"
#include "lights.h"
#include "ray_tracer.h"

#include "../support/catch.h"

using namespace caustic;

namespace {

// A 2 m x 2 m light of radiance 3 at height 1, emitting down, over the floor y = 0. Halfway
// up, a black square covers x < 0: a floor point P sees the light points y with
// y.x >= -P.x (the segment from P to y crosses the height 0.5 at x = (P.x + y.x) / 2), so
// it stands in a 2 m wide penumbra for -1 < P.x < 1, and the lit part of the light is a
// rectangle whose irradiance has a closed form.
const char* const kPenumbraScene = R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(2,
    square { material = { emissive = (3, 3, 3); }; })))
translate(-5, 0.5, 0, rotate(1, 0, 0, 1.5707963267948966, scale(10, 20, 1, square { })))
)";

// Floor points across the penumbra: in full shadow, in it, and in full light.
const std::vector<Vec3> kPenumbraPoints = {Vec3(-1.5, 0, 0.0), Vec3(-0.5, 0, 0.3), Vec3(0.0, 0, -0.2),
                                           Vec3(0.5, 0, 0.0), Vec3(1.5, 0, 0.4)};

// The irradiance at floor point P (normal +y) under kPenumbraScene's light, occluder included.
double penumbraIrradiance(const Vec3& P)
{
    const double x0 = std::max(-1.0, -P.x), x1 = 1.0;  // the lit part of the light, in x
    if (x0 >= x1) return 0.0;
    return 3.0 * testing::rectangleIrradiance(x0 - P.x, x1 - P.x, -1.0 - P.z, 1.0 - P.z, 1.0);
}

Hit floorHit(const Vec3& position, const Material& material)
{
    Hit hit;
    hit.position = position;
    hit.normal = Vec3(0, 1, 0);
    hit.frontFace = true;
    hit.material = &material;
    return hit;
}

}  // namespace

TEST_CASE("A1.2 soft shadow: a large light close to an occluder gives the closed-form penumbra (t-test)",
          "[statistical][A1.2]")
{
    // attenuation * cos at P is one sample of the irradiance only when both come from the same
    // light point. From two independent points its mean is E[attenuation] * E[cos] instead:
    // measured with that bug planted, 7 to 60 % off at the lit points, 9 to 50 standard
    // errors (at P.x = -0.5 in the penumbra: 0.590 +- 0.008 against 0.369).
    const auto scene = testing::sceneFromText(kPenumbraScene);
    const Light& light = *scene->lights().at(0);
    const double level = testing::sidakLevel(0.01, int(kPenumbraPoints.size()));
    for (const Vec3& P : kPenumbraPoints) {
        testing::RunningStatistics irradiance;
        testing::forEachSample(testing::testSeed(), 20000, [&](long long) {
            const testing::LightSample info = testing::sampleLight(light, P);
            irradiance.add(info.attenuation.x * std::max(0.0, info.direction.y));
        });
        const double expected = penumbraIrradiance(P);
        INFO("P = (" << P.x << ", " << P.y << ", " << P.z << "): estimate " << irradiance.mean << " +- "
                     << irradiance.standardError() << ", closed form " << expected);
        CHECK(testing::tTestPValue(irradiance, expected) > level);
    }
}

TEST_CASE("A1.3 soft shadow: direct lighting in the penumbra of a large light close to an occluder (t-test)",
          "[statistical][A1.3]")
{
    // The same scene through directLighting: catches a directLighting that takes the
    // direction and the attenuation from two calls that each pick their own light point
    // (measured with that bug planted: 5 to 25 % off, 6 to 32 standard errors).
    const auto scene = testing::sceneFromText(kPenumbraScene);
    const RayTracer tracer(*scene);
    const Material floor(MaterialDescription{Vec3(0.5, 0.25, 1.0), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
    const double level = testing::sidakLevel(0.01, 3 * int(kPenumbraPoints.size()));
    for (const Vec3& P : kPenumbraPoints) {
        const Hit hit = floorHit(P, floor);
        std::vector<testing::RunningStatistics> channels(3);
        testing::forEachSample(testing::testSeed(), 20000, [&](long long) {
            const Radiance radiance = floor.directLighting(tracer, hit);
            for (int c = 0; c < 3; ++c) channels[std::size_t(c)].add(radiance[c]);
        });
        for (int c = 0; c < 3; ++c) {
            const double expected = floor.kd[c] * kInvPi * penumbraIrradiance(P);
            INFO("P = (" << P.x << ", " << P.z << ") channel " << c << ": " << channels[std::size_t(c)].mean << " +- "
                         << channels[std::size_t(c)].standardError() << ", expected " << expected);
            CHECK(testing::tTestPValue(channels[std::size_t(c)], expected) > level);
        }
    }
}

TEST_CASE("A1.3 direct lighting on back faces (a square lit from behind, a sphere from inside) matches the closed form",
          "[statistical][A1.3]")
{
    // Hit::normal is never flipped: here it points away from the light, and a cosine taken
    // with it is negative, so the light is skipped and the answer is black. The hits come
    // from Scene::intersect, as in a render, so frontFace is the framework's own.
    SECTION("a floor square whose normal points down, lit from above")
    {
        const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5,
    square { material = { emissive = (3, 3, 3); }; })))
rotate(1, 0, 0, 1.5707963267948966, scale(4, square { material = { diffuse = (0.5, 0.25, 1.0); }; }))
)");
        const RayTracer tracer(*scene);
        const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(0.3, 0, -0.2)};
        const double level = testing::sidakLevel(0.01, 3 * int(points.size()));
        for (const Vec3& P : points) {
            Hit hit;
            REQUIRE(scene->intersect(Ray{P + Vec3(0, 0.5, 0), Vec3(0, -1, 0)}, hit));
            REQUIRE_FALSE(hit.frontFace);  // the ray arrives on the side the normal points to
            const Material* material = hit.material;
            std::vector<testing::RunningStatistics> channels(3);
            testing::forEachSample(testing::testSeed(), 20000, [&](long long) {
                const Radiance radiance = material->directLighting(tracer, hit);
                for (int c = 0; c < 3; ++c) channels[std::size_t(c)].add(radiance[c]);
            });
            const double irradiance =
                3.0 * testing::rectangleIrradiance(-0.25 - P.x, 0.25 - P.x, -0.25 - P.z, 0.25 - P.z, 1.0);
            for (int c = 0; c < 3; ++c) {
                const double expected = material->kd[c] * kInvPi * irradiance;
                INFO("P = (" << P.x << ", " << P.z << ") channel " << c << ": " << channels[std::size_t(c)].mean
                             << " +- " << channels[std::size_t(c)].standardError() << ", expected " << expected);
                CHECK(testing::tTestPValue(channels[std::size_t(c)], expected) > level);
            }
        }
    }
    SECTION("the inside of a diffuse sphere around a point light (exact)")
    {
        const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
point_light { position = (0, 0.5, 0); color = (2, 2, 2); }
sphere { material = { diffuse = (0.5, 0.25, 1.0); }; }
)");
        const RayTracer tracer(*scene);
        Hit hit;
        REQUIRE(scene->intersect(Ray{Vec3(0.0), Vec3(0.6, 0.0, 0.8)}, hit));
        REQUIRE_FALSE(hit.frontFace);
        const Material* material = hit.material;
        // From P = (0.6, 0, 0.8) the light is at distance^2 1.25, at cos 1 / sqrt(1.25)
        // from the inward normal: E = I cos / d^2.
        const double irradiance = 2.0 / std::sqrt(1.25) / 1.25;
        testing::forEachSample(testing::testSeed(), 1, [&](long long) {
            const Radiance radiance = material->directLighting(tracer, hit);
            for (int c = 0; c < 3; ++c) CHECK(radiance[c] == Approx(material->kd[c] * kInvPi * irradiance));
        });
    }
}
