// The scenes of the stability suite (tests/scenes/stability/), the regions each one is
// measured in, and the method settings every scene is rendered with. Shared by the tests
// (test_stability.cpp) and the report that writes the instructor notes' table
// (stability_report.cpp), so that both measure the same thing.
#pragma once

#include "stability_render.h"

#include <cmath>

namespace caustic::stability {

// Region tests on the hit of a pixel centre's camera ray.
inline bool onFloor(const Hit* hit)
{
    return hit && std::abs(hit->normal.y) > 0.999 && hit->position.y < 1e-6;
}
inline double horizontalDistance(const Vec3& p, double x, double z)
{
    return std::hypot(p.x - x, p.z - z);
}

// The settings of the suite, at the effort of the default tests (32 x 32 pixels, one
// thread, well under a second per render). "x4" is four times the effort: spp for the path
// tracers, photons for photon mapping (its passes stay 4).
inline std::vector<MethodSetting> suiteSettings()
{
    MethodSetting path{"path-16spp", "path", 16};
    MethodSetting path4{"path-64spp", "path", 64};
    MethodSetting noNee{"path-no-nee-16spp", "path-no-nee", 16};
    MethodSetting noNee4{"path-no-nee-64spp", "path-no-nee", 64};
    MethodSetting photon{"photon-5k", "photon", 2, 4, 5000, 20000};
    MethodSetting photon4{"photon-20k", "photon", 2, 4, 20000, 80000};
    return {path, path4, noNee, noNee4, photon, photon4};
}

inline MethodSetting pathReference(int spp)
{
    return MethodSetting{"path-reference", "path", spp};
}

inline std::vector<StabilityCase> stabilityCases()
{
    std::vector<StabilityCase> cases;
    const MethodSetting reference = pathReference(2048);
    cases.push_back(
        {"small-light-glass",
         "path tracing meets the caustic under the ball only by chance: fireflies, slow convergence",
         {{"caustic", 0, 0, 1, 1,
           [](const Scene&, const Hit* h) { return onFloor(h) && horizontalDistance(h->position, 0, 0) < 0.1; }},
          {"lit floor", 0, 0, 1, 1,
           [](const Scene&, const Hit* h) { return onFloor(h) && horizontalDistance(h->position, 0, 0) > 0.45; }}},
         "small-light-glass",
         pathReference(16384)});  // its caustic converges slowly: 16384 spp, about 5% noise there
    MethodSetting photonReference{"photon-reference", "photon", 4, 16, 100000, 800000};
    cases.push_back({"glass-point-light",
                     "a point light inside glass: path tracing renders black, the expected value is missing",
                     {{"floor", 0, 0, 1, 1, [](const Scene&, const Hit* h) { return onFloor(h); }}},
                     "glass-point-light",
                     photonReference});
    cases.push_back({"light-near-wall",
                     "light sampling's 1/d^2 next to a light 1 mm from the wall: high variance in the band below it",
                     {{"band below the light", 0, 0, 1, 1,
                       [](const Scene&, const Hit* h) {
                           return h && h->position.z < 1e-6 && h->position.y > 0.9 && h->position.y < 0.999 &&
                                  std::abs(h->position.x) < 0.1;
                       }},
                      {"wall below the band", 0, 0, 1, 1,
                       [](const Scene&, const Hit* h) {
                           return h && h->position.z < 1e-6 && h->position.y > 0.6 && h->position.y < 0.85;
                       }},
                      {"wall", 0, 0, 1, 1,
                       [](const Scene&, const Hit* h) { return h && h->position.z < 1e-6 && h->position.y < 0.7; }}},
                     "light-near-wall",
                     reference});
    cases.push_back(
        {"divided-box",
         "photon density estimates leak light under a wall into a room no light reaches",
         {{"dark room", 0, 0, 1, 1, [](const Scene&, const Hit* h) { return h && h->position.x > 1e-6; }},
          {"dark floor by the wall", 0, 0, 1, 1,
           [](const Scene&, const Hit* h) { return onFloor(h) && h->position.x > 0 && h->position.x < 0.1; }},
          {"lit floor by the wall", 0, 0, 1, 1,
           [](const Scene&, const Hit* h) { return onFloor(h) && h->position.x < 0 && h->position.x > -0.1; }},
          {"lit room", 0, 0, 1, 1, [](const Scene&, const Hit* h) { return h && h->position.x < -1e-6; }}},
         "divided-box",
         reference});
    const auto wholeImage = std::vector<Region>{{"image", 0, 0, 1, 1, nullptr}};
    cases.push_back({"glass-furnace",
                     "grazing glass of index 2.4: total internal reflection, long paths, the depth cap", wholeImage,
                     "glass-furnace", reference});
    cases.push_back({"glass-furnace-far", "the same, 10 km from the origin: rounding in hit points", wholeImage,
                     "glass-furnace-far", reference});
    cases.push_back({"camera-on-wall", "the camera exactly on a wall's plane: camera rays start on a surface",
                     wholeImage, "camera-near-wall", reference});
    cases.push_back({"camera-in-glass", "the camera inside a glass ball: every camera ray starts inside it", wholeImage,
                     "camera-in-glass", reference});
    cases.push_back({"camera-inside-diffuse",
                     "the camera inside a closed diffuse ball in a lit room: the true image is black", wholeImage,
                     "camera-inside-diffuse", reference});
    return cases;
}

}  // namespace caustic::stability
