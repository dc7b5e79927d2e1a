// Lights. This file is yours to edit: the reference adds getAllLightInformation.
#pragma once

#include "primitives.h"
#include "scene_description.h"
#include "vector_math.h"

namespace caustic {

class Scene;

// Everything about one light point as seen from a shading point P.
struct LightInformation {
    Vec3 direction{0.0};        // unit, from P towards the light point
    double distance = 0.0;      // from P to the light point; +infinity when not known
    Radiance attenuation{0.0};  // see Light::getAttenuation
};

class Light {
public:
    explicit Light(const Scene& scene) : scene_(scene) {}
    virtual ~Light() = default;

    // The unit direction from P towards (a point of) the light.
    virtual Vec3 getDirection(const Vec3& P) const = 0;

    // What arrives at P from the light, shadowing included: direct lighting at a diffuse
    // point is (kd / pi) * getAttenuation(P) * cos(angle between normal and direction).
    // For a point light this is intensity / distance falloff; for an area light it is a
    // one-sample estimate, Le * cos(theta_light) / (distance^2 * pdfArea).
    virtual Radiance getAttenuation(const Vec3& P) const = 0;

    // Direction, distance and attenuation for ONE light point. The default calls the two
    // functions above, which is right for lights with a single point (and says "distance
    // unknown"); a light that picks a random point must override it so that direction and
    // shadow test use the same point.
    virtual LightInformation getAllLightInformation(const Vec3& P) const;

protected:
    const Scene& scene_;
};

class PointLight final : public Light {
public:
    PointLight(const Scene& scene, const PointLightDescription& description);

    Vec3 getDirection(const Vec3& P) const override;
    Radiance getAttenuation(const Vec3& P) const override;

    const Vec3 position;
    const Radiance intensity;  // radiant intensity [W/sr]
    const double constantAttenuation, linearAttenuation, quadraticAttenuation;
};

// An emissive square: one-sided, emitting radiance Le along its normal.
class AreaLight final : public Light {
public:
    AreaLight(const Scene& scene, const Parallelogram& square, const Radiance& emittedRadiance);

    // Each of these two picks its own random point, so their results do not belong
    // together; they exist for the two-call interface. Use getAllLightInformation.
    Vec3 getDirection(const Vec3& P) const override;
    Radiance getAttenuation(const Vec3& P) const override;
    LightInformation getAllLightInformation(const Vec3& P) const override;

    const Parallelogram square;
    const Radiance emittedRadiance;  // Le [W / (m^2 sr)]
};

}  // namespace caustic
