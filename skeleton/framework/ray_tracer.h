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

    // Glass can hold a path for long: a ray that enters a sphere at grazing incidence meets
    // the inside at nearly the critical angle, where Schlick's F is close to 1, so it stays
    // for ~1 / (1 - F) bounces; the chance that a path is longer than N falls like 1 / N^2.
    // Cut paths are counted and reported (the header's truncatedPaths).
    static constexpr int kMaxDepth = 1024;

private:
    const Scene& scene_;
};

}  // namespace caustic
