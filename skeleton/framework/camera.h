// The pinhole camera of the SBT format.
#pragma once

#include "ray.h"
#include "scene_description.h"

#include <optional>

namespace caustic {

// The image size from the command line's --width and --height (either may be missing) and
// the camera's aspect ratio; the default is 256 pixels wide. Throws std::runtime_error, naming
// only the options that were given, when a side would exceed maxSide or the size cannot meet
// an aspectratio the file states.
void resolveImageSize(std::optional<int> width, std::optional<int> height, const CameraDescription& camera, int maxSide,
                      int& imageWidth, int& imageHeight);

class Camera {
public:
    // The image is width x height pixels; the camera's fov is the vertical field of view.
    // The image plane's aspect ratio is width / height (the file's aspectratio is checked
    // against it by the command line, not here).
    Camera(const CameraDescription& description, int width, int height);

    // The ray through image-plane position (x, y) in pixel units: x in [0, width) from the
    // left, y in [0, height) from the TOP, so pixel (i, j) covers [i, i+1) x [j, j+1).
    Ray generateRay(double x, double y) const
    {
        const double ndcX = 2.0 * x * inverseWidth_ - 1.0;
        const double ndcY = 1.0 - 2.0 * y * inverseHeight_;
        const Vec3 direction = forward_ + ndcX * right_ + ndcY * up_;
        return Ray{position_, glm::normalize(direction)};
    }

    int width() const { return width_; }
    int height() const { return height_; }

private:
    Vec3 position_;
    Vec3 forward_;  // unit view direction
    Vec3 right_;  // half the image plane's width at distance 1, pointing right
    Vec3 up_;  // half its height, pointing up
    int width_, height_;
    double inverseWidth_, inverseHeight_;
};

}  // namespace caustic
