#include "ray_tracer.h"

#include "render_counters.h"

namespace caustic {

Radiance RayTracer::traceRay(const Ray& ray, const PathState& path) const
{
    RenderCounters& counters = threadCounters();
    if (path.depth > kMaxDepth) {
        ++counters.truncatedPaths;
        return Radiance(0.0);
    }
    Hit hit;
    if (!scene_.intersect(ray, hit)) return Radiance(0.0);
    return hit.material->shade(*this, ray, hit, path);
}

}  // namespace caustic
