// <<< reference-only
// INSTRUCTORS: this is the reference solution. skeleton/student/lights.cpp is generated
// from it by tests/tools/strip_solution.py (see the markers): edit here, then regenerate.
// >>>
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

// <<< solution A1.2 (fix (b): the default for lights with a single point)
LightInformation Light::getAllLightInformation(const Vec3& P) const
{
    return LightInformation{getDirection(P), std::numeric_limits<double>::infinity(), getAttenuation(P)};
}

// >>>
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

// <<< solution A1.2 (the two-call pair on top of fix (b))
namespace {
// Code that still asks getDirection(P) and then getAttenuation(P) (the original interface,
// fix (a)) must get both answers from ONE light point, so getDirection keeps the point's
// whole answer here, per render thread, with the light and the shading point it was drawn
// for; getAttenuation, asked next about the same light and point, returns its part.
struct PendingAnswer {
    const AreaLight* light = nullptr;
    Vec3 shadingPoint{0.0};
    LightInformation answer;
};
thread_local PendingAnswer pending;
}  // namespace

// >>>
AreaLight::AreaLight(const Scene& scene, const Parallelogram& square, const Radiance& emittedRadiance)
    : Light(scene), square(square), emittedRadiance(emittedRadiance)
{
}

Vec3 AreaLight::getDirection(const Vec3& P) const
{
    // <<< solution A1.2
    pending = PendingAnswer{this, P, getAllLightInformation(P)};
    return pending.answer.direction;
    // === stub
    //: // TODO(A1.2): pick a uniform random point of `square` (Parallelogram::pointAt and
    //: // uniform01()), keep it for getAttenuation if you take fix (a), and return the unit
    //: // direction from P towards it. See handouts/assignment.md §A1.2 Area lights.
    //: reportNotImplemented("A1.2", __FILE__, __LINE__);
    //: (void)P;  // unused until you write the body
    //: return Vec3(0.0);  // "no direction": not a unit vector, so it cannot pass for an answer
    // >>>
}

Radiance AreaLight::getAttenuation(const Vec3& P) const
{
    // <<< solution A1.2
    if (pending.light != this || pending.shadingPoint != P) return getAllLightInformation(P).attenuation;
    pending.light = nullptr;  // one answer per getDirection
    return pending.answer.attenuation;
    // === stub
    //: // TODO(A1.2): what arrives at P from the light point: zero when it is behind the
    //: // emitting face or occluded (scene_.occluded), else the one-sample estimate
    //: // Le * cos(theta_light) / (distance^2 * pdfArea), with pdfArea = 1 / area for a uniform
    //: // point. See handouts/assignment.md §A1.2 Area lights.
    //: reportNotImplemented("A1.2", __FILE__, __LINE__);
    //: (void)P;  // unused until you write the body
    //: return Radiance(0.0);  // no light arrives
    // >>>
}
// <<< solution A1.2 (fix (b))

LightInformation AreaLight::getAllLightInformation(const Vec3& P) const
{
    // A uniform point on the square: pdf 1 / area with respect to area.
    const double u = uniform01(), v = uniform01();  // named: argument order is unspecified
    const Vec3 lightPoint = square.pointAt(u, v);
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
// >>>

}  // namespace caustic
