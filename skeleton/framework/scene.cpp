// Scene building and intersection. This file includes the solution's lights.h, so it is
// compiled once per solution (see cmake/caustic_solution.cmake).
#include "scene.h"

#include "lights.h"
#include "render_counters.h"

#include <cmath>
#include <sstream>

namespace caustic {

namespace {

std::string locationText(const SourceLocation& where)
{
    std::ostringstream text;
    text << where.file << ':' << where.line << ':' << where.column;
    return text.str();
}

Vec3 transformPoint(const glm::dmat4& m, const Vec3& p)
{
    return Vec3(m * glm::dvec4(p, 1.0));
}
Vec3 transformVector(const glm::dmat4& m, const Vec3& v)
{
    return Vec3(m * glm::dvec4(v, 0.0));
}

// A sphere stays a sphere only under a similarity transform (rotation, uniform scale,
// translation). Anything else is an ellipsoid, which caustic does not render.
Sphere worldSphere(const ShapeDescription& shape)
{
    const glm::dmat3 linear(shape.objectToWorld);
    const double sx = glm::length(linear[0]), sy = glm::length(linear[1]), sz = glm::length(linear[2]);
    const double tolerance = 1e-9 * std::max({sx, sy, sz});
    const bool orthogonal = std::abs(glm::dot(linear[0], linear[1])) <= tolerance * sx &&
                            std::abs(glm::dot(linear[0], linear[2])) <= tolerance * sx &&
                            std::abs(glm::dot(linear[1], linear[2])) <= tolerance * sy;
    if (!orthogonal || std::abs(sx - sy) > tolerance || std::abs(sx - sz) > tolerance) {
        throw SceneBuildError(locationText(shape.where) +
                              ": this sphere's transform is not a uniform scale and rotation, "
                              "so it would be an ellipsoid, which caustic does not render; "
                              "use scale(s, ...) with a single factor for spheres");
    }
    return Sphere{transformPoint(shape.objectToWorld, Vec3(0.0)), sx};
}

Parallelogram worldSquare(const ShapeDescription& shape)
{
    const glm::dmat4& m = shape.objectToWorld;
    const Vec3 corner = transformPoint(m, Vec3(-0.5, -0.5, 0.0));
    const Vec3 edgeU = transformVector(m, Vec3(1.0, 0.0, 0.0));
    const Vec3 edgeV = transformVector(m, Vec3(0.0, 1.0, 0.0));
    // Normals transform by the inverse transpose; this keeps "+z of the unit square" the
    // emitting side even under a mirroring transform.
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(m)));
    const Vec3 normal = glm::normalize(normalMatrix * Vec3(0.0, 0.0, 1.0));
    return Parallelogram(corner, edgeU, edgeV, normal);
}

// An emissive square must have an area that double precision holds: below about 1e-150 m^2
// its area() (a length of a cross product, which squares) underflows to 0 and the light
// would silently be black in every method; and its power, pi * Le * area, must be finite,
// or photon emission would carry infinite flux.
void checkAreaLight(const ShapeDescription& shape, const Parallelogram& square)
{
    const Vec3 cross = glm::cross(square.edgeU, square.edgeV);
    const double largest = maxComponent(glm::abs(cross));
    const double area = largest > 0.0 ? largest * glm::length(cross / largest) : 0.0;  // cannot underflow
    const double power = kPi * maxComponent(shape.material.emissive) * area;
    std::ostringstream text;
    text << locationText(shape.where) << ": this emissive square ";
    if (!(square.area() > 0.0) || std::abs(square.area() - area) > 1e-9 * area) {
        text << "is too small for double precision (area about " << area << " m^2, computed as " << square.area()
             << "); it would emit nothing; make it larger or remove its emissive";
        throw SceneBuildError(text.str());
    }
    if (!std::isfinite(power)) {
        text << "emits more power than a double holds (pi * emissive * area = pi * "
             << maxComponent(shape.material.emissive) << " * " << area << " W); make it smaller or dimmer";
        throw SceneBuildError(text.str());
    }
}

}  // namespace

Scene::~Scene() = default;

std::unique_ptr<Scene> Scene::build(const SceneDescription& description)
{
    std::unique_ptr<Scene> scene(new Scene());
    scene->file_ = description.file;
    scene->cameraDescription_ = description.camera;
    scene->materials_.reserve(description.shapes.size());
    for (const ShapeDescription& shape : description.shapes) {
        const int materialIndex = static_cast<int>(scene->materials_.size());
        scene->materials_.emplace_back(shape.material);
        if (shape.kind == ShapeKind::Sphere) {
            const Sphere sphere = worldSphere(shape);
            scene->spheres_.push_back(sphere);
            scene->sphereMaterials_.push_back(materialIndex);
        } else {
            const Parallelogram square = worldSquare(shape);
            if (scene->materials_.back().isEmissive()) checkAreaLight(shape, square);
            scene->squares_.push_back(square);
            scene->squareMaterials_.push_back(materialIndex);
        }
    }

    for (const PointLightDescription& light : description.pointLights)
        scene->lights_.push_back(std::make_unique<PointLight>(*scene, light));
    for (std::size_t i = 0; i < scene->squares_.size(); ++i) {
        const Material& material = scene->squareMaterial(i);
        if (material.isEmissive())
            scene->lights_.push_back(std::make_unique<AreaLight>(*scene, scene->squares_[i], material.ke));
    }
    return scene;
}

bool Scene::intersect(const Ray& ray, double tMin, double tMax, Hit& hit) const
{
    ++threadCounters().rays;
    // A zero direction is what the stubs of unwritten tasks return ("no direction", see
    // not_implemented.h): it hits nothing, for every caller (eye paths, photons, gathering),
    // rather than the surface it starts on.
    if (isBlack(ray.direction)) return false;
    int nearestSphere = -1, nearestSquare = -1;
    double nearest = tMax;
    for (std::size_t i = 0; i < spheres_.size(); ++i) {
        const double t = spheres_[i].intersect(ray, tMin, nearest);
        if (t < nearest) {
            nearest = t;
            nearestSphere = static_cast<int>(i);
        }
    }
    for (std::size_t i = 0; i < squares_.size(); ++i) {
        const double t = squares_[i].intersect(ray, tMin, nearest);
        if (t < nearest) {
            nearest = t;
            nearestSquare = static_cast<int>(i);
        }
    }
    if (nearestSphere < 0 && nearestSquare < 0) return false;

    hit.t = nearest;
    hit.position = ray.at(nearest);
    if (nearestSquare >= 0) {
        hit.normal = squares_[nearestSquare].normal;
        hit.material = &squareMaterial(nearestSquare);
        hit.primitive = static_cast<int>(spheres_.size()) + nearestSquare;
    } else {
        hit.normal = spheres_[nearestSphere].normalAt(hit.position);
        hit.material = &sphereMaterial(nearestSphere);
        hit.primitive = nearestSphere;
    }
    hit.frontFace = glm::dot(ray.direction, hit.normal) < 0.0;
    return true;
}

bool Scene::occluded(const Vec3& from, const Vec3& to) const
{
    ++threadCounters().rays;
    const Vec3 offset = to - from;
    const double distance = glm::length(offset);
    if (distance == 0.0) return false;
    const Ray ray{from, offset / distance};
    const double magnitude = std::max({1.0, maxComponent(glm::abs(from)), maxComponent(glm::abs(to))});
    const double tMin = 1e-7 * magnitude, tMax = distance - 1e-7 * magnitude;
    for (const Sphere& sphere : spheres_)
        if (sphere.intersect(ray, tMin, tMax) < tMax) return true;
    for (const Parallelogram& square : squares_)
        if (square.intersect(ray, tMin, tMax) < tMax) return true;
    return false;
}

}  // namespace caustic
