// Fix (a) of A1.2 (see lights.h): getDirection picks the light point and keeps it in a
// thread_local slot with the light and the shading point it was picked for;
// getAttenuation, called next on the same thread, uses it.
#include "lights.h"

#include "random.h"
#include "scene.h"

namespace caustic {

namespace {

struct ChosenPoint {
    const AreaLight* light = nullptr;
    Vec3 shadingPoint{0.0};
    Vec3 lightPoint{0.0};
};
thread_local ChosenPoint chosen;  // one per render thread: no data race

}  // namespace

PointLight::PointLight(const Scene& scene, const PointLightDescription& description)
    : Light(scene),
      position(description.position),
      intensity(description.color),
      constantAttenuation(description.constantAttenuation),
      linearAttenuation(description.linearAttenuation),
      quadraticAttenuation(description.quadraticAttenuation)
{
}

Vec3 PointLight::getDirection(const Vec3& P) const
{
    return glm::normalize(position - P);
}

Radiance PointLight::getAttenuation(const Vec3& P) const
{
    if (scene_.occluded(P, position)) return Radiance(0.0);
    const double d = glm::length(position - P);
    return intensity / (constantAttenuation + linearAttenuation * d + quadraticAttenuation * d * d);
}

AreaLight::AreaLight(const Scene& scene, const Parallelogram& square, const Radiance& emittedRadiance)
    : Light(scene), square(square), emittedRadiance(emittedRadiance)
{
}

Vec3 AreaLight::getDirection(const Vec3& P) const
{
    const double u = uniform01(), v = uniform01();
    chosen = ChosenPoint{this, P, square.pointAt(u, v)};
    return glm::normalize(chosen.lightPoint - P);
}

Radiance AreaLight::getAttenuation(const Vec3& P) const
{
    if (chosen.light != this || chosen.shadingPoint != P) getDirection(P);  // called out of order
    const Vec3 toLight = chosen.lightPoint - P;
    const double distanceSquared = glm::dot(toLight, toLight);
    const double cosLight = -glm::dot(toLight, square.normal) / std::sqrt(distanceSquared);
    if (cosLight <= 0.0 || scene_.occluded(P, chosen.lightPoint)) return Radiance(0.0);
    return emittedRadiance * (cosLight * square.area() / distanceSquared);
}

}  // namespace caustic
