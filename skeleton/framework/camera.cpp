#include "camera.h"

#include <algorithm>
#include <cmath>

namespace caustic {

namespace {

// Divides by the largest component first: glm::normalize squares the components, which
// overflows above about 1e154 and underflows below about 1e-154 (the file may say
// viewdir = (0, 0, -1e200)). v is nonzero and finite (the parser checks).
Vec3 normalizeRobustly(const Vec3& v)
{
    const double largest = std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)});
    return glm::normalize(v / largest);
}

}  // namespace

Camera::Camera(const CameraDescription& description, int width, int height)
    : position_(description.position),
      width_(width),
      height_(height),
      inverseWidth_(1.0 / width),
      inverseHeight_(1.0 / height)
{
    forward_ = normalizeRobustly(description.viewDirection);
    // Gram-Schmidt: the file's updir need only be roughly up.
    const Vec3 rightUnit = glm::normalize(glm::cross(forward_, normalizeRobustly(description.upDirection)));
    const Vec3 upUnit = glm::cross(rightUnit, forward_);
    const double halfHeight = std::tan(0.5 * glm::radians(description.fovDegrees));
    const double halfWidth = halfHeight * static_cast<double>(width) / height;
    right_ = halfWidth * rightUnit;
    up_ = halfHeight * upUnit;
}

}  // namespace caustic
