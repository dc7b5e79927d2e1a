// The recursive ray tracer that drives the student's Material::shade.
#pragma once

#include "material.h"
#include "scene.h"

namespace caustic {

class RayTracer {
public:
    explicit RayTracer(const Scene& scene) : scene_(scene) {}

    // Radiance arriving at ray.origin from direction -ray.direction. Rays that leave the
    // scene see black. A path deeper than kMaxDepth bounces returns black and is counted
    // (Russian roulette ends paths long before; the cap only guards the stack).
    Radiance traceRay(const Ray& ray, const PathState& path) const;

    const Scene& scene() const { return scene_; }

    static constexpr int kMaxDepth = 256;

private:
    const Scene& scene_;
};

}  // namespace caustic
