// lights.cpp: the lights' functions, and task A1.2 (area lights). This file is yours to edit.
//
// What you write: AreaLight::getDirection and AreaLight::getAttenuation, and whatever
// your fix of lights.h's two-call problem needs (read the comment on AreaLight there
// first). PointLight below is complete: use it as the example of what the functions return.
//
// How it is checked: see lights.h (the grader's tests whose names start with "A1.2").
#include "lights.h"

#include "not_implemented.h"
#include "random.h"
#include "scene.h"

#include <limits>

namespace caustic {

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
    // TODO(A1.2): pick a uniform random point of `square` (Parallelogram::pointAt and
    // uniform01()), keep it for getAttenuation if you take fix (a), and return the unit
    // direction from P towards it. See handouts/assignment.md §A1.2 Area lights.
    reportNotImplemented("A1.2", __FILE__, __LINE__);
    (void)P;  // unused until you write the body
    return Vec3(0.0);  // "no direction": not a unit vector, so it cannot pass for an answer
}

Radiance AreaLight::getAttenuation(const Vec3& P) const
{
    // TODO(A1.2): what arrives at P from the light point: zero when it is behind the
    // emitting face or occluded (scene_.occluded), else the one-sample estimate
    // Le * cos(theta_light) / (distance^2 * pdfArea), with pdfArea = 1 / area for a uniform
    // point. See handouts/assignment.md §A1.2 Area lights.
    reportNotImplemented("A1.2", __FILE__, __LINE__);
    (void)P;  // unused until you write the body
    return Radiance(0.0);  // no light arrives
}

}  // namespace caustic
