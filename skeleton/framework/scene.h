// The renderable scene: world-space primitives, their materials, the lights, the camera.
#pragma once

#include "camera.h"
#include "material.h"
#include "primitives.h"
#include "scene_description.h"

#include <memory>
#include <stdexcept>
#include <vector>

namespace caustic {

class Light;  // declared in the student's lights.h

// Thrown when a parsed scene cannot be built (e.g. an ellipsoid); what() names file:line:col.
class SceneBuildError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

class Scene {
public:
    // Builds the scene. Throws SceneBuildError for shapes caustic cannot render exactly.
    static std::unique_ptr<Scene> build(const SceneDescription& description);
    ~Scene();
    Scene(const Scene&) = delete;
    Scene& operator=(const Scene&) = delete;

    // Nearest hit with t in (tMin, tMax); false if none.
    bool intersect(const Ray& ray, double tMin, double tMax, Hit& hit) const;
    bool intersect(const Ray& ray, Hit& hit) const { return intersect(ray, 0.0, Sphere::kNoHit, hit); }

    // True when something blocks the open segment between two points. `from` may lie on a
    // surface: hits within a small distance of either end are ignored.
    bool occluded(const Vec3& from, const Vec3& to) const;

    const std::vector<std::unique_ptr<Light>>& lights() const { return lights_; }
    const CameraDescription& cameraDescription() const { return cameraDescription_; }
    const std::string& file() const { return file_; }

    const std::vector<Sphere>& spheres() const { return spheres_; }
    const std::vector<Parallelogram>& squares() const { return squares_; }
    const Material& sphereMaterial(std::size_t i) const { return materials_[sphereMaterials_[i]]; }
    const Material& squareMaterial(std::size_t i) const { return materials_[squareMaterials_[i]]; }

private:
    Scene() = default;

    std::string file_;
    CameraDescription cameraDescription_;
    std::vector<Material> materials_;
    std::vector<Sphere> spheres_;
    std::vector<int> sphereMaterials_;
    std::vector<Parallelogram> squares_;
    std::vector<int> squareMaterials_;
    std::vector<std::unique_ptr<Light>> lights_;
};

}  // namespace caustic
