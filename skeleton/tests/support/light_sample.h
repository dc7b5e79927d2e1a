// One light sample as the A1.2 tests see it, whichever fix of the two-call problem a
// solution took (handouts/assignment.md §A1.2): with getAllLightInformation (fix b) it is
// one call; with the original interface alone (fix a) it is getDirection then
// getAttenuation on this thread, and the light point is found again by intersecting the
// ray towards it with the light's square.
#pragma once

#include "lights.h"

#include <limits>

namespace caustic::testing {

struct LightSample {
    Vec3 direction{0.0};
    double distance = std::numeric_limits<double>::infinity();  // to the light point
    Radiance attenuation{0.0};
};

template <typename AnyLight>
LightSample sampleLight(const AnyLight& light, const Vec3& P)
{
    if constexpr (requires { light.getAllLightInformation(P); }) {
        const auto info = light.getAllLightInformation(P);
        return LightSample{info.direction, info.distance, info.attenuation};
    } else {
        LightSample sample;
        sample.direction = light.getDirection(P);  // first: fix (a) picks the point here
        sample.attenuation = light.getAttenuation(P);
        return sample;
    }
}

// The same for an area light, with the distance to the chosen point always known.
inline LightSample sampleAreaLight(const AreaLight& light, const Vec3& P)
{
    LightSample sample = sampleLight(light, P);
    if (!std::isfinite(sample.distance))
        sample.distance =
            light.square.intersect(Ray{P, sample.direction}, 0.0, std::numeric_limits<double>::infinity());
    return sample;
}

}  // namespace caustic::testing
