// Vector types and small helpers shared by the whole renderer.
//
// Conventions used everywhere in caustic:
//  - world space is right-handed, +y up, units are metres;
//  - directions are unit vectors unless a name says otherwise (e.g. `toLightUnnormalised`);
//  - Radiance is linear RGB, one double per channel.
#pragma once

#include <glm/glm.hpp>

#include <algorithm>
#include <cmath>

namespace caustic {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Radiance = glm::dvec3;  // also used for other RGB radiometric quantities (flux, irradiance)

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kInvPi = 1.0 / kPi;

inline double maxComponent(const Vec3& v)
{
    return std::max(v.x, std::max(v.y, v.z));
}
inline bool isBlack(const Vec3& v)
{
    return v.x == 0.0 && v.y == 0.0 && v.z == 0.0;
}

// Mirror reflection of an incident direction (pointing *towards* the surface) about n.
inline Vec3 reflectDirection(const Vec3& incident, const Vec3& normal)
{
    return incident - 2.0 * glm::dot(incident, normal) * normal;
}

// An orthonormal basis (tangent, bitangent, n) around a unit normal n, without branches
// on special directions (Duff et al., "Building an Orthonormal Basis, Revisited", 2017).
struct OrthonormalBasis {
    Vec3 tangent, bitangent, normal;

    explicit OrthonormalBasis(const Vec3& n) : normal(n)
    {
        const double sign = std::copysign(1.0, n.z);
        const double a = -1.0 / (sign + n.z);
        const double b = n.x * n.y * a;
        tangent = Vec3(1.0 + sign * n.x * n.x * a, sign * b, -sign * n.x);
        bitangent = Vec3(b, sign + n.y * n.y * a, -n.y);
    }

    // Local coordinates (x along tangent, y along bitangent, z along the normal) to world.
    Vec3 toWorld(const Vec3& local) const { return local.x * tangent + local.y * bitangent + local.z * normal; }
};

}  // namespace caustic
