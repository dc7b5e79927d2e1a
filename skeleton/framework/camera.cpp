#include "camera.h"

namespace caustic {

Camera::Camera(const CameraDescription& description, int width, int height)
    : position_(description.position),
      width_(width),
      height_(height),
      inverseWidth_(1.0 / width),
      inverseHeight_(1.0 / height)
{
    forward_ = glm::normalize(description.viewDirection);
    // Gram-Schmidt: the file's updir need only be roughly up.
    const Vec3 rightUnit = glm::normalize(glm::cross(forward_, description.upDirection));
    const Vec3 upUnit = glm::cross(rightUnit, forward_);
    const double halfHeight = std::tan(0.5 * glm::radians(description.fovDegrees));
    const double halfWidth = halfHeight * static_cast<double>(width) / height;
    right_ = halfWidth * rightUnit;
    up_ = halfHeight * upUnit;
}

}  // namespace caustic
