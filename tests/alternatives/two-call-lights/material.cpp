// An alternative correct solution: the reference material.cpp with directLighting written
// for fix (a) of A1.2 (the two-call interface; see lights.h beside it). Everything else must
// stay as in reference/material.cpp (tests/tools/check_alternative_copies.py checks it).
#include "material.h"

#include "lights.h"
#include "not_implemented.h"
#include "optics.h"
#include "random.h"
#include "ray_tracer.h"
#include "sampling.h"

namespace caustic {

Radiance Material::directLighting(const RayTracer& tracer, const Hit& hit) const
{
    const Vec3 normal = hit.facingNormal();
    Radiance irradianceLike(0.0);
    for (const auto& light : tracer.scene().lights()) {
        // Fix (a): the direction first (it picks the light point), then the attenuation.
        const Vec3 direction = light->getDirection(hit.position);
        const double cosSurface = glm::dot(normal, direction);
        if (cosSurface > 0.0) irradianceLike += light->getAttenuation(hit.position) * cosSurface;
    }
    return kd * kInvPi * irradianceLike;
}

namespace {

// The glass: Schlick's Fresnel chooses between mirror reflection and refraction. Both
// carry weight 1 (the n^2 radiance factors cancel for a closed object in air).
Ray scatterDielectric(const Material& material, const Ray& ray, const Hit& hit)
{
    const Vec3 normal = hit.facingNormal();
    const bool entering = hit.frontFace;
    const double etaRatio = entering ? 1.0 / material.index : material.index;
    const std::optional<Vec3> refracted = refractDirection(ray.direction, normal, etaRatio);
    double reflectance = 1.0;  // total internal reflection
    if (refracted) {
        // The angle on the air side: of incidence when entering, of refraction when leaving.
        const double cosAir = entering ? -glm::dot(ray.direction, normal) : -glm::dot(*refracted, normal);
        reflectance = schlickReflectance(cosAir, material.index);
    }
    if (uniform01() < reflectance) return spawnRay(hit.position, hit.normal, reflectDirection(ray.direction, normal));
    return spawnRay(hit.position, hit.normal, *refracted);
}

}  // namespace

Scatter Material::scatter(const Ray& ray, const Hit& hit) const
{
    // Russian roulette over the coefficients: reflect, transmit, diffuse, or absorb.
    const double u = uniform01();
    if (u < reflectProbability) {
        const Vec3 mirrored = reflectDirection(ray.direction, hit.facingNormal());
        return Scatter{Scatter::Kind::Mirror, spawnRay(hit.position, hit.normal, mirrored), kr / reflectProbability};
    }
    if (u < reflectProbability + transmitProbability)
        return Scatter{Scatter::Kind::Dielectric, scatterDielectric(*this, ray, hit), kt / transmitProbability};
    if (u < reflectProbability + transmitProbability + diffuseProbability) {
        const double u1 = uniform01(), u2 = uniform01();
        const Vec3 bounced = sampleCosineHemisphere(hit.facingNormal(), u1, u2);
        // BRDF * cos / pdf = (kd / pi) * cos / (cos / pi) = kd, then / probability.
        return Scatter{Scatter::Kind::Diffuse, spawnRay(hit.position, hit.normal, bounced), kd / diffuseProbability};
    }
    return Scatter{};  // absorbed
}

Radiance Material::shade(const RayTracer& tracer, const Ray& ray, const Hit& hit, const PathState& path) const
{
    Radiance radiance(0.0);
    // Emission is counted only when no direct-lighting estimate already covered it.
    if (path.countsEmission && hit.frontFace) radiance += ke;
    if (diffuseProbability > 0.0) radiance += directLighting(tracer, hit);

    const Scatter next = scatter(ray, hit);
    if (next.kind == Scatter::Kind::Absorbed) return radiance;
    const PathState nextPath = next.isSpecular() ? path.afterSpecularBounce() : path.afterDiffuseBounce();
    return radiance + next.weight * tracer.traceRay(next.ray, nextPath);
}

}  // namespace caustic
