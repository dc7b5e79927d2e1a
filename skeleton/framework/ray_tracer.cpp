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
    // A zero direction is what the stubs of unwritten tasks return ("no direction", see
    // not_implemented.h): it sees black rather than hitting the surface it starts on.
    if (isBlack(ray.direction)) return Radiance(0.0);
    Hit hit;
    if (!scene_.intersect(ray, hit)) return Radiance(0.0);
    return hit.material->shade(*this, ray, hit, path);
}

}  // namespace caustic
