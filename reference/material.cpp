#include "material.h"

#include "lights.h"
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
        // One call, one light point: direction and shadow test belong together.
        const LightInformation info = light->getAllLightInformation(hit.position);
        const double cosSurface = glm::dot(normal, info.direction);
        if (cosSurface > 0.0) irradianceLike += info.attenuation * cosSurface;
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
    if (uniform01() < reflectance)
        return spawnRay(hit.position, hit.normal, reflectDirection(ray.direction, normal));
    return spawnRay(hit.position, hit.normal, *refracted);
}

}  // namespace

Radiance Material::shade(const RayTracer& tracer, const Ray& ray, const Hit& hit,
                         const PathState& path) const
{
    Radiance radiance(0.0);
    // Emission is counted only when no direct-lighting estimate already covered it.
    if (path.countsEmission && hit.frontFace) radiance += ke;
    if (diffuseProbability > 0.0) radiance += directLighting(tracer, hit);

    // Russian roulette over the coefficients: reflect, transmit, diffuse, or absorb.
    const double u = uniform01();
    if (u < reflectProbability) {
        const Ray reflected =
            spawnRay(hit.position, hit.normal, reflectDirection(ray.direction, hit.facingNormal()));
        return radiance + kr / reflectProbability * tracer.traceRay(reflected, path.afterSpecularBounce());
    }
    if (u < reflectProbability + transmitProbability) {
        const Ray scattered = scatterDielectric(*this, ray, hit);
        return radiance + kt / transmitProbability * tracer.traceRay(scattered, path.afterSpecularBounce());
    }
    if (u < reflectProbability + transmitProbability + diffuseProbability) {
        const Vec3 normal = hit.facingNormal();
        const double u1 = uniform01(), u2 = uniform01();
        const Ray bounced = spawnRay(hit.position, hit.normal, sampleCosineHemisphere(normal, u1, u2));
        // BRDF * cos / pdf = (kd / pi) * cos / (cos / pi) = kd, then / probability.
        return radiance + kd / diffuseProbability * tracer.traceRay(bounced, path.afterDiffuseBounce());
    }
    return radiance;  // absorbed
}

}  // namespace caustic
