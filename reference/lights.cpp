#include "lights.h"

#include "random.h"
#include "scene.h"

#include <limits>

namespace caustic {

LightInformation Light::getAllLightInformation(const Vec3& P) const
{
    return LightInformation{getDirection(P), std::numeric_limits<double>::infinity(), getAttenuation(P)};
}

PointLight::PointLight(const Scene& scene, const PointLightDescription& description)
    : Light(scene),
      position(description.position),
      intensity(description.color),
      constantAttenuation(description.constantAttenuation),
      linearAttenuation(description.linearAttenuation),
      quadraticAttenuation(description.quadraticAttenuation)
{
}

Vec3 PointLight::getDirection(const Vec3& P) const { return glm::normalize(position - P); }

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

Vec3 AreaLight::getDirection(const Vec3& P) const { return getAllLightInformation(P).direction; }

Radiance AreaLight::getAttenuation(const Vec3& P) const { return getAllLightInformation(P).attenuation; }

LightInformation AreaLight::getAllLightInformation(const Vec3& P) const
{
    // A uniform point on the square: pdf 1 / area with respect to area.
    const Vec3 lightPoint = square.pointAt(uniform01(), uniform01());
    const Vec3 toLight = lightPoint - P;
    const double distanceSquared = glm::dot(toLight, toLight);
    LightInformation info;
    info.distance = std::sqrt(distanceSquared);
    info.direction = toLight / info.distance;
    // One-sided: only points in front of the emitting face receive light.
    const double cosLight = -glm::dot(info.direction, square.normal);
    if (cosLight <= 0.0 || scene_.occluded(P, lightPoint)) return info;
    // Converting the area pdf to solid angle at P: pdfSolidAngle = d^2 / (cosLight * area),
    // so the estimate Le / pdfSolidAngle becomes:
    info.attenuation = emittedRadiance * (cosLight * square.area() / distanceSquared);
    return info;
}

}  // namespace caustic
