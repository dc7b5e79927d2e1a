// Scenes with a known answer, rendered through the whole path tracer (A1.1 - A1.5).
// Each statistical check is a t-test at family-wise false-failure rate 1% per test case
// (Sidak over channels and points); exact checks have no randomness to hide behind.
#include "../support/analytic.h"
#include "../support/light_sample.h"
#include "../support/scene_fixture.h"
#include "../support/statistics.h"
#include "lights.h"
#include "path_integrator.h"
#include "ray_tracer.h"
#include "render_loop.h"

#include "../support/catch.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace caustic;

namespace {

// A closed cube [-1, 1]^3 of six squares, every face emitting `emitted` inward and
// reflecting `albedo` diffusely; `inside` adds shapes. Camera at the centre, looking -z.
std::string furnaceScene(double emitted, double albedo, const std::string& inside)
{
    const std::string material = "material = { emissive = (" + std::to_string(emitted) + ", " +
                                 std::to_string(emitted) + ", " + std::to_string(emitted) + "); diffuse = (" +
                                 std::to_string(albedo) + ", " + std::to_string(albedo) + ", " +
                                 std::to_string(albedo) + "); };";
    auto face = [&](const std::string& placement) { return placement + "scale(2, square { " + material + " }))) \n"; };
    const std::string halfPi = "1.5707963267948966", pi = "3.141592653589793";
    return "SBT-raytracer 1.0\n"
           "camera { position = (0, 0, 0.5); viewdir = (0, 0, -1); updir = (0, 1, 0); fov = 90; }\n" +
           face("translate(0, -1, 0, rotate(1, 0, 0, -" + halfPi + ", ") +
           face("translate(0, 1, 0, rotate(1, 0, 0, " + halfPi + ", ") +
           face("translate(0, 0, -1, rotate(0, 1, 0, 0, ") + face("translate(0, 0, 1, rotate(0, 1, 0, " + pi + ", ") +
           face("translate(-1, 0, 0, rotate(0, 1, 0, " + halfPi + ", ") +
           face("translate(1, 0, 0, rotate(0, 1, 0, -" + halfPi + ", ") + inside;
}

const std::string kGlassSphere =
    "translate(0.1, -0.2, -0.3, scale(0.45, sphere { material = { transmissive = (1, 1, 1); index = 1.5; }; })) \n";
const std::string kMirrorSphere =
    "translate(-0.5, 0.4, 0.3, scale(0.3, sphere { material = { reflective = (1, 1, 1); }; })) \n";  // apart from the glass

Film renderScene(const Scene& scene, int size, int spp, RenderReport* report = nullptr)
{
    const Camera camera(scene.cameraDescription(), size, size);
    PathIntegrator integrator(scene);
    RenderSettings settings;
    settings.seed = testing::testSeed();
    settings.estimatesPerPass = spp;
    Film film(size, size);
    const RenderReport done = render(camera, integrator, settings, film);
    if (report) *report = done;
    return film;
}

// Each pixel's mean is an independent, identically distributed estimate of the radiance.
void checkUniformRadiance(const Film& film, const Vec3& expected)
{
    const double level = testing::sidakLevel(0.01, 3);
    for (int c = 0; c < 3; ++c) {
        testing::RunningStatistics pixels;
        for (int y = 0; y < film.height(); ++y)
            for (int x = 0; x < film.width(); ++x) pixels.add(film.pixel(x, y).mean()[c]);
        INFO("channel " << c << ": mean " << pixels.mean << " +- " << pixels.standardError() << ", expected "
                        << expected[c]);
        CHECK(testing::tTestPValue(pixels, expected[c]) > level);
    }
}

}  // namespace

// Why no "cube of emitting diffuse walls" furnace: next-event estimation at a point near
// the edge where two emitting walls meet has a second moment ~ 1/distance^2, so over the
// image the per-sample variance is infinite and no t-test is valid (it failed 2 seeds in 25
// here). The two furnaces below have bounded per-sample values.

TEST_CASE("A1.5 furnace: inside a diffuse ball around a point light the radiance is kd I / (pi R^2 (1 - kd))",
          "[statistical][A1.5]")
{
    // Inside a Lambertian sphere every point sees every other with the same form factor, so
    // after the first bounce the irradiance is uniform: E = (I / R^2) (1 + kd / (1 - kd)).
    // With I = pi, R = 1: L = kd / (1 - kd) per channel. Every bounce of every path adds the
    // same bounded amount, and the roulette's weights (kd / max kd) are what make it right.
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
camera { position = (0.1, -0.2, 0.05); viewdir = (0, 0, -1); updir = (0, 1, 0); fov = 90; }
point_light { position = (0, 0, 0); color = (3.141592653589793, 3.141592653589793, 3.141592653589793); }
sphere { material = { diffuse = (0.5, 0.25, 0.75); }; }
)");
    const Film film = renderScene(*scene, 24, 16);
    const Vec3 kd(0.5, 0.25, 0.75);
    checkUniformRadiance(film, kd / (Vec3(1.0) - kd));
}

TEST_CASE("A1.5 furnace: a diffuse ball in an emitting box is lit the same with a glass and a mirror ball beside it",
          "[statistical][A1.5]")
{
    // Walls emit 1 and reflect nothing, so a convex diffuse ball has radiance kd. The glass
    // and mirror balls block its shadow rays; the light they hide must come back through
    // diffuse bounces that pass the glass or the mirror and hit a wall (emission counted
    // after a specular bounce). Double counting, loss, or wrong weights show as L != kd.
    const std::string balls =
        "translate(0, 0, -0.4, scale(0.3, sphere { material = { diffuse = (0.5, 0.25, 0.75); }; }))\n"
        "translate(0.45, 0.35, -0.4, scale(0.25, sphere { material = { transmissive = (1, 1, 1); index = 1.5; }; }))\n"
        "translate(-0.45, -0.35, -0.4, scale(0.25, sphere { material = { reflective = (1, 1, 1); }; }))\n";
    std::string text = furnaceScene(1.0, 0.0, balls);
    // Zoom in so that every pixel sees the diffuse ball (19 degrees of angular radius).
    text.replace(text.find("fov = 90"), 8, "fov = 20");
    const auto scene = testing::sceneFromText(text);
    checkUniformRadiance(renderScene(*scene, 24, 16), Vec3(0.5, 0.25, 0.75));
}

TEST_CASE("A1.5 furnace: a glass and a mirror sphere in a pure emitter are invisible (exact)", "[unit][A1.5]")
{
    // Walls emit 1 and reflect nothing: every path ends on a wall and sees exactly 1.
    const auto scene = testing::sceneFromText(furnaceScene(1.0, 0.0, kGlassSphere + kMirrorSphere));
    // The one exception: a path cut at RayTracer::kMaxDepth (inside the glass) brings back 0;
    // each pixel that is off must be explained by such a cut, and cuts must be rare.
    RenderReport report;
    const Film film = renderScene(*scene, 24, 32, &report);
    std::uint64_t pixelsOff = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x)
            if (maxComponent(glm::abs(film.pixel(x, y).mean() - Radiance(1.0))) > 1e-12) ++pixelsOff;
    INFO(pixelsOff << " pixels differ from 1; " << report.counters.truncatedPaths << " paths were cut");
    CHECK(pixelsOff <= report.counters.truncatedPaths);
    CHECK(report.counters.truncatedPaths * 100000 <= report.cameraSamples);
}

TEST_CASE("A1.2 irradiance under a square light matches the closed form (t-test)", "[statistical][A1.2]")
{
    // A light of radiance Le = 3 over [-0.25, 0.25]^2 at y = 1, facing down; a floor point
    // P = (px, 0, pz) with normal +y receives E = Le * rectangleIrradiance(...).
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5,
    square { material = { emissive = (3, 3, 3); }; }))))");
    const Light& light = *scene->lights().at(0);
    const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(0.2, 0, -0.1), Vec3(1.5, 0, 0.7), Vec3(0.1, 0.9, 0.0)};
    const double level = testing::sidakLevel(0.01, int(points.size()));
    for (const Vec3& P : points) {
        const double h = 1.0 - P.y;
        const double expected = 3.0 * testing::rectangleIrradiance(-0.25 - P.x, 0.25 - P.x, -0.25 - P.z, 0.25 - P.z, h);
        testing::RunningStatistics irradiance;
        testing::forEachSample(testing::testSeed(), 20000, [&](long long) {
            const testing::LightSample info = testing::sampleLight(light, P);
            irradiance.add(info.attenuation.x * std::max(0.0, info.direction.y));
        });
        INFO("P = (" << P.x << ", " << P.y << ", " << P.z << "): estimate " << irradiance.mean << " +- "
                     << irradiance.standardError() << ", closed form " << expected);
        CHECK(testing::tTestPValue(irradiance, expected) > level);
    }
}

TEST_CASE("A1.2 area light: no light behind its emitting face / and shadows are cast", "[unit][A1.2]")
{
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5,
    square { material = { emissive = (3, 3, 3); }; })))
translate(0, 0.5, 0, scale(0.1, sphere { material = { diffuse = (0.5, 0.5, 0.5); }; }))
)");
    const Light& light = *scene->lights().at(0);
    testing::forEachSample(testing::testSeed(), 1000, [&](long long) {
        REQUIRE(isBlack(testing::sampleLight(light, Vec3(0.1, 2.0, 0.0)).attenuation));  // above: back face
        // Straight below the occluder, the light subtends less than the sphere's shadow cone.
        REQUIRE(isBlack(testing::sampleLight(light, Vec3(0.0, 0.3, 0.0)).attenuation));
    });
}

TEST_CASE("A1.2 getDirection then getAttenuation describe one light point, whichever fix (exact)", "[unit][A1.2]")
{
    // The pair is called here even where the light has getAllLightInformation (fix b): the
    // framework offers both interfaces, and whoever calls the pair must get one light point
    // from it (handouts/assignment.md, section A1.2). The attenuation of the point the
    // direction leads to is known exactly: Le cos(theta_l) A / d^2, no occluder here.
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0.2, 1, -0.1, rotate(1, 0, 0, 1.5707963267948966, scale(0.8, 0.5, 1,
    square { material = { emissive = (3, 2, 1); }; }))))");
    const auto& light = dynamic_cast<const AreaLight&>(*scene->lights().at(0));
    const Parallelogram& square = light.square;
    const std::vector<Vec3> points = {Vec3(0.0, 0.0, 0.0), Vec3(0.9, 0.2, 0.4)};
    int pairs = 0, mismatched = 0;
    for (const Vec3& P : points)
        testing::forEachSample(testing::testSeed(), 2000, [&](long long) {
            const Vec3 direction = light.getDirection(P);  // first: fix (a) picks the point here
            const Radiance attenuation = light.getAttenuation(P);
            const double distance = square.intersect(Ray{P, direction}, 0.0, std::numeric_limits<double>::infinity());
            ++pairs;
            if (!std::isfinite(distance)) {
                ++mismatched;  // the direction does not even lead to the light
                return;
            }
            const double cosLight = -glm::dot(direction, square.normal);
            const Radiance expected = light.emittedRadiance * (cosLight * square.area() / (distance * distance));
            for (int c = 0; c < 3; ++c)
                if (std::abs(attenuation[c] - expected[c]) > 1e-9 * std::max(1.0, expected[c])) {
                    ++mismatched;
                    return;
                }
        });
    INFO(mismatched << " of " << pairs << " pairs gave an attenuation that is not the one of the light point their "
                    << "direction leads to: getDirection and getAttenuation picked different points (the two-call "
                    << "problem of section A1.2), or the attenuation is not Le cos A / d^2");
    CHECK(mismatched == 0);
}

TEST_CASE("lights: a point light gives intensity / d^2 (exact)", "[unit][lights]")
{
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
point_light { position = (0, 2, 0); color = (4, 8, 12); }
)");
    const Light& light = *scene->lights().at(0);
    testing::forEachSample(1, 1, [&](long long) {
        const testing::LightSample info = testing::sampleLight(light, Vec3(0, 0, 0));
        CHECK(glm::length(info.direction - Vec3(0, 1, 0)) < 1e-12);
        CHECK(info.attenuation.x == Approx(1.0));
        CHECK(info.attenuation.z == Approx(3.0));
    });
}

TEST_CASE("lights: a point light casts a hard shadow: an occluder between it and the point blocks it (exact)",
          "[unit][lights]")
{
    // The light at (0, 2, 0), a ball of radius 0.1 at (0, 1, 0) between it and the floor: the
    // point straight below is in the shadow, one a metre to the side is not (a point light
    // has no penumbra), and the light's one point gives the same answer every time.
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
point_light { position = (0, 2, 0); color = (4, 4, 4); }
translate(0, 1, 0, scale(0.1, sphere { material = { diffuse = (0.5, 0.5, 0.5); }; }))
)");
    const Light& light = *scene->lights().at(0);
    testing::forEachSample(1, 1, [&](long long) {
        INFO("below the ball: the ball hides the light");
        CHECK(isBlack(testing::sampleLight(light, Vec3(0, 0, 0)).attenuation));
        INFO("a metre to the side: nothing in between, intensity / d^2 = 4 / 5");
        CHECK(testing::sampleLight(light, Vec3(1, 0, 0)).attenuation.x == Approx(0.8));
    });
}

TEST_CASE("A1.3 direct lighting under a square light is (kd / pi) times the closed-form irradiance (t-test)",
          "[statistical][A1.3]")
{
    const auto scene = testing::sceneFromText(R"(SBT-raytracer 1.0
translate(0, 1, 0, rotate(1, 0, 0, 1.5707963267948966, scale(0.5,
    square { material = { emissive = (3, 3, 3); }; })))
point_light { position = (0.5, 0.5, 0.0); color = (0.2, 0.4, 0.6); }
)");
    const RayTracer tracer(*scene);
    const Material floor(MaterialDescription{Vec3(0.5, 0.25, 1.0), Vec3(0.0), Vec3(0.0), Vec3(0.0), 1.0});
    const std::vector<Vec3> points = {Vec3(0, 0, 0), Vec3(0.4, 0, -0.3)};
    const double level = testing::sidakLevel(0.01, 3 * int(points.size()));
    for (const Vec3& P : points) {
        Hit hit;
        hit.position = P;
        hit.normal = Vec3(0, 1, 0);
        hit.frontFace = true;
        hit.material = &floor;
        // Both lights: the square's closed form, plus the point light's I cos / d^2.
        const double square = 3.0 * testing::rectangleIrradiance(-0.25 - P.x, 0.25 - P.x, -0.25 - P.z, 0.25 - P.z, 1.0);
        const Vec3 toPoint = Vec3(0.5, 0.5, 0.0) - P;
        const double d2 = glm::dot(toPoint, toPoint), cosine = toPoint.y / std::sqrt(d2);
        std::vector<testing::RunningStatistics> channels(3);
        testing::forEachSample(testing::testSeed(), 20000, [&](long long) {
            const Radiance radiance = floor.directLighting(tracer, hit);
            for (int c = 0; c < 3; ++c) channels[std::size_t(c)].add(radiance[c]);
        });
        for (int c = 0; c < 3; ++c) {
            const double expected = floor.kd[c] * kInvPi * (square + Vec3(0.2, 0.4, 0.6)[c] * cosine / d2);
            INFO("P = (" << P.x << ", " << P.z << ") channel " << c << ": " << channels[std::size_t(c)].mean << " +- "
                         << channels[std::size_t(c)].standardError() << ", expected " << expected);
            CHECK(testing::tTestPValue(channels[std::size_t(c)], expected) > level);
        }
    }
}
