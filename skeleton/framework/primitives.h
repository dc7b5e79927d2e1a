// The two shapes caustic's scenes need: spheres and parallelograms (transformed unit
// squares). Both are stored in world space, so no matrix is applied per ray.
//
// No BVH: the assignment's scenes hold fewer than a dozen primitives, and testing them all
// in a flat loop costs less than walking a tree would (handouts/performance.md measures it).
#pragma once

#include "ray.h"

#include <limits>

namespace caustic {

struct Sphere {
    Vec3 center{0.0};
    double radius = 1.0;

    // Smallest t in (tMin, tMax) where the ray meets the sphere, or +infinity. Works from
    // inside too (then the far root is the hit).
    double intersect(const Ray& ray, double tMin, double tMax) const
    {
        // The discriminant is computed from the ray's closest approach (Ray Tracing Gems,
        // ch. 7) to keep precision for small spheres seen from far away.
        const Vec3 toOrigin = ray.origin - center;
        const double b = glm::dot(toOrigin, ray.direction);
        const Vec3 closest = toOrigin - b * ray.direction;
        const double discriminant = radius * radius - glm::dot(closest, closest);
        if (discriminant < 0.0) return kNoHit;
        const double root = std::sqrt(discriminant);
        // c / q form for the near root avoids cancellation when b ~ root.
        const double c = glm::dot(toOrigin, toOrigin) - radius * radius;
        const double q = b > 0.0 ? -b - root : -b + root;
        double t0 = q != 0.0 ? c / q : -b - root;
        double t1 = q;
        if (t0 > t1) std::swap(t0, t1);
        if (t0 > tMin && t0 < tMax) return t0;
        if (t1 > tMin && t1 < tMax) return t1;
        return kNoHit;
    }

    // Normalised explicitly: a hit point is off the surface by rounding, and dividing by the
    // radius would give a normal slightly off unit length. Inside glass, where a ray may be
    // reflected hundreds of times, that error grows by a factor ~4 per reflection until the
    // ray is trapped (found by the exact furnace test).
    Vec3 normalAt(const Vec3& position) const { return glm::normalize(position - center); }

    static constexpr double kNoHit = std::numeric_limits<double>::infinity();
};

// corner + u * edgeU + v * edgeV for u, v in [0, 1]: the image of the unit square under an
// affine map (a shear gives a non-rectangular parallelogram, which is still exact).
struct Parallelogram {
    Vec3 corner{0.0};
    Vec3 edgeU{1.0, 0.0, 0.0};
    Vec3 edgeV{0.0, 1.0, 0.0};
    Vec3 normal{0.0, 0.0, 1.0};  // unit; the transformed +z of the unit square

    Parallelogram() = default;
    Parallelogram(const Vec3& cornerPoint, const Vec3& u, const Vec3& v, const Vec3& n)
        : corner(cornerPoint), edgeU(u), edgeV(v), normal(n)
    {
        area_ = glm::length(glm::cross(edgeU, edgeV));
        // Dual axes: for a point p in the plane, u = dot(p - corner, axisU_) and
        // v = dot(p - corner, axisV_), exactly, for any parallelogram (two dot products
        // per test instead of two cross products).
        const Vec3 perpendicularToV = glm::cross(edgeV, normal);
        const Vec3 perpendicularToU = glm::cross(normal, edgeU);
        axisU_ = perpendicularToV / glm::dot(edgeU, perpendicularToV);
        axisV_ = perpendicularToU / glm::dot(edgeV, perpendicularToU);
        planeOffset_ = glm::dot(normal, corner);
    }

    double area() const { return area_; }
    Vec3 pointAt(double u, double v) const { return corner + u * edgeU + v * edgeV; }

    double intersect(const Ray& ray, double tMin, double tMax) const
    {
        const double denominator = glm::dot(normal, ray.direction);
        if (denominator == 0.0) return Sphere::kNoHit;  // parallel: grazing rays miss
        const double t = (planeOffset_ - glm::dot(normal, ray.origin)) / denominator;
        if (!(t > tMin && t < tMax)) return Sphere::kNoHit;
        const Vec3 local = ray.at(t) - corner;
        const double u = glm::dot(local, axisU_);
        const double v = glm::dot(local, axisV_);
        if (u < 0.0 || u > 1.0 || v < 0.0 || v > 1.0) return Sphere::kNoHit;
        return t;
    }

private:
    double area_ = 1.0;
    Vec3 axisU_{1.0, 0.0, 0.0};
    Vec3 axisV_{0.0, 1.0, 0.0};
    double planeOffset_ = 0.0;
};

}  // namespace caustic
