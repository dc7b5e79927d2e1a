#include "camera.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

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

std::string numberText(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6g", value);
    return buffer;
}

}  // namespace

void resolveImageSize(std::optional<int> width, std::optional<int> height, const CameraDescription& camera, int maxSide,
                      int& imageWidth, int& imageHeight)
{
    const double aspect = camera.aspectRatio;
    // A side computed from the other and the aspect ratio, checked before it becomes an int.
    auto computedSide = [&](double exact, const std::string& origin, const char* dimension) {
        if (!(exact <= maxSide + 0.5))
            throw std::runtime_error(origin + " and the camera's aspectratio " + numberText(aspect) +
                                     " make the image " + numberText(exact) + " pixels " + dimension + ", more than " +
                                     std::to_string(maxSide) +
                                     ", the largest side caustic renders; give a smaller size, or change "
                                     "aspectratio in the scene");
        return std::max(1, int(std::lround(exact)));
    };
    const std::string widthOrigin = width ? "--width " + std::to_string(*width) : std::string("the default width 256");
    if (width)
        imageWidth = *width;
    else if (height)
        imageWidth = computedSide(*height * aspect, "--height " + std::to_string(*height), "wide");
    else
        imageWidth = 256;
    imageHeight = height ? *height : computedSide(imageWidth / aspect, widthOrigin, "tall");
    const double ratio = double(imageWidth) / imageHeight;
    if (camera.aspectRatioGiven && std::abs(ratio - aspect) > 1.0 / std::min(imageWidth, imageHeight)) {
        const std::string size = std::to_string(imageWidth) + " x " + std::to_string(imageHeight);
        if (width && height)
            throw std::runtime_error("--width " + std::to_string(*width) + " --height " + std::to_string(*height) +
                                     " does not match the camera's aspectratio " + numberText(aspect) +
                                     "; give only one of them, or change aspectratio in the scene");
        throw std::runtime_error("the camera's aspectratio " + numberText(aspect) + " cannot be met by an image of " +
                                 size + " pixels; change aspectratio in the scene, or give a larger size");
    }
}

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
