// --method path-no-nee: path tracing WITHOUT light sampling, the baseline that shows what
// direct lighting (A1.3) buys. Emission is found only when a bounce happens to hit an
// emitting square; point lights, which no ray can hit, contribute nothing at all.
//
// It is framework code, not a task: it reuses the student's Material::scatter (A1.5) for
// every bounce and never calls Material::shade or directLighting, so `--method path`
// renders exactly as before. Unbiased for area lights; used by the speed-accuracy charts
// and the stability suite (tests/benchmark/, tests/stability/).
#pragma once

#include "integrator.h"
#include "ray_tracer.h"
#include "render_counters.h"
#include "scene.h"

namespace caustic {

class PathNoNeeIntegrator final : public Integrator {
public:
    explicit PathNoNeeIntegrator(const Scene& scene) : scene_(scene) {}

    Radiance cameraRadiance(const Ray& cameraRay) const override
    {
        Radiance radiance(0.0);
        Vec3 throughput(1.0);  // product of the roulette weights so far
        Ray ray = cameraRay;
        // depth counts bounces before the current hit, as PathState::depth does, and the
        // same cap applies (RayTracer::kMaxDepth, counted as a truncated path).
        for (int depth = 0;; ++depth) {
            if (depth > RayTracer::kMaxDepth) {
                ++threadCounters().truncatedPaths;
                break;
            }
            Hit hit;
            if (!scene_.intersect(ray, hit)) break;
            // Every hit counts emission: no light-sampling estimate covered it.
            if (hit.frontFace) radiance += throughput * hit.material->ke;
            const Scatter next = hit.material->scatter(ray, hit);
            if (next.kind == Scatter::Kind::Absorbed) break;
            throughput *= next.weight;
            ray = next.ray;
        }
        return radiance;
    }

private:
    const Scene& scene_;
};

}  // namespace caustic
