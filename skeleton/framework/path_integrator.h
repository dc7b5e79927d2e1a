// --method path: Russian-roulette path tracing, entirely in the student's Material::shade.
#pragma once

#include "integrator.h"
#include "ray_tracer.h"

namespace caustic {

class PathIntegrator final : public Integrator {
public:
    explicit PathIntegrator(const Scene& scene) : tracer_(scene) {}

    Radiance cameraRadiance(const Ray& cameraRay) const override { return tracer_.traceRay(cameraRay, PathState{}); }

private:
    RayTracer tracer_;
};

}  // namespace caustic
