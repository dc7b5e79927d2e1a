#include "scene_checks.h"

#include "photon_integrator.h"
#include "photon_map.h"

#include <cmath>
#include <optional>
#include <sstream>

namespace caustic {

namespace {

std::string locationText(const SourceLocation& where)
{
    return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

std::string vectorText(const glm::dvec3& v)
{
    std::ostringstream text;
    text << '(' << v.x << ", " << v.y << ", " << v.z << ')';
    return text.str();
}

// The shape of the file behind Hit::primitive: the scene numbers its spheres first, then
// its squares, each in the order of the file (Scene::build).
const ShapeDescription* shapeOfPrimitive(const SceneDescription& description, int primitive)
{
    int spheres = 0;
    for (const ShapeDescription& shape : description.shapes) spheres += shape.kind == ShapeKind::Sphere;
    const bool sphere = primitive < spheres;
    int index = sphere ? primitive : primitive - spheres;
    for (const ShapeDescription& shape : description.shapes)
        if ((shape.kind == ShapeKind::Sphere) == sphere && index-- == 0) return &shape;
    return nullptr;
}

// Path tracing finds a point light only through light sampling: a shadow ray from a
// diffuse point to the light. If every ray leaving the light meets a surface with no
// diffuse part first (a mirror, glass), no diffuse point sees it, and its light, which
// photon mapping carries through the glass, is missing. Checked along 4096 directions
// spread evenly over the sphere (a Fibonacci lattice): a gap narrower than that could be
// missed, but then the light would be nearly enclosed anyway.
// Nothing when the light is reachable; else the text naming the first blocking shape.
std::optional<std::string> unreachablePointLight(const SceneDescription& description, const Scene& scene,
                                                 const PointLightDescription& light)
{
    constexpr int kDirections = 4096;
    const double goldenAngle = kPi * (3.0 - std::sqrt(5.0));
    const Hit* firstSpecular = nullptr;
    Hit specularHit;
    for (int i = 0; i < kDirections; ++i) {
        const double z = 1.0 - (2.0 * i + 1.0) / kDirections;
        const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
        const Vec3 direction(r * std::cos(goldenAngle * i), r * std::sin(goldenAngle * i), z);
        Hit hit;
        if (!scene.intersect(Ray{light.position, direction}, hit)) continue;
        if (!isBlack(hit.material->kd)) return std::nullopt;  // a diffuse surface sees the light
        if (!firstSpecular) {
            specularHit = hit;
            firstSpecular = &specularHit;
        }
    }
    if (!firstSpecular) return std::nullopt;  // it lights nothing at all: "no shapes" says so
    const ShapeDescription* shape = shapeOfPrimitive(description, firstSpecular->primitive);
    return shape ? " (e.g. the " + std::string(shape->kind == ShapeKind::Sphere ? "sphere" : "square") + " at " +
                       locationText(shape->where) + ")"
                 : std::string();
}

}  // namespace

void checkSceneForMethod(const SceneDescription& description, const std::string& method)
{
    if (method != "photon") return;
    for (const PointLightDescription& light : description.pointLights) {
        if (light.constantAttenuation != 0.0 || light.linearAttenuation != 0.0 || light.quadraticAttenuation != 1.0)
            throw SceneBuildError(locationText(light.where) +
                                  ": photon mapping needs physical point lights (constant and linear attenuation 0, "
                                  "quadratic 1): a photon carries power, and only the 1/d^2 falloff has a power to "
                                  "carry; remove this light's attenuation coefficients, or use --method path");
    }
}

std::vector<std::string> sceneWarnings(const SceneDescription& description, const Scene& scene,
                                       const std::string& method)
{
    std::vector<std::string> warnings;
    const std::string& file = description.file;
    if (!description.cameraGiven) {
        const CameraDescription& camera = description.camera;
        std::ostringstream text;
        text << file << ": no camera block, so the default camera renders it: position " << vectorText(camera.position)
             << ", viewdir " << vectorText(camera.viewDirection) << ", updir " << vectorText(camera.upDirection)
             << ", fov " << camera.fovDegrees << "; add a camera { } block";
        warnings.push_back(text.str());
    }
    if (description.shapes.empty())
        warnings.push_back(file + ": no shapes (no sphere or square): every ray leaves the scene, the image is black");
    if (scene.lights().empty())
        warnings.push_back(file +
                           ": no lights (no point_light, and no square with an emissive above 0): the image is black");
    if (method == "path-no-nee" && !description.pointLights.empty())
        warnings.push_back(file +
                           ": --method path-no-nee finds light only by hitting it, and no ray hits a point; "
                           "its " +
                           std::to_string(description.pointLights.size()) +
                           " point light(s) add nothing to this image");
    if (method == "path") {
        for (const PointLightDescription& light : description.pointLights) {
            const std::optional<std::string> blocker = unreachablePointLight(description, scene, light);
            if (!blocker) continue;
            warnings.push_back(
                locationText(light.where) +
                ": path tracing cannot reach this point light: every direction from it meets a mirror or glass "
                "surface first" +
                *blocker +
                ", and path tracing finds a point light only by shadow rays from diffuse surfaces, which those "
                "block; its light is missing from this image (--method photon carries it; see the FAQ)");
        }
    }
    return warnings;
}

double photonMemoryEstimate(const Scene& scene, long long globalPhotons, long long causticPhotons, std::uint64_t seed,
                            int threads)
{
    // Peak bytes per stored photon: the traced photons in chunks and joined (2 x 104 bytes),
    // the map and its tree, the photons between the precomputed points with their tree,
    // the points, and the previous pass's maps while the next are built. Measured on
    // cornell-spheres: about 500.
    constexpr double kBytesPerStoredPhoton = 500.0;
    constexpr long long kPilot = 4096;
    // A stream no render uses: the pilot does not change any image.
    constexpr std::uint64_t kPilotStream = std::uint64_t(1) << 62;
    const auto global = tracePhotons(scene, kPilot, false, seed, kPilotStream, threads);
    const auto caustic = tracePhotons(scene, kPilot, true, seed, kPilotStream + 1, threads);
    const double storedPerEmittedGlobal = double(global.size()) / kPilot;
    const double storedPerEmittedCaustic = double(caustic.size()) / kPilot;
    return kBytesPerStoredPhoton *
           (double(globalPhotons) * storedPerEmittedGlobal + double(causticPhotons) * storedPerEmittedCaustic);
}

}  // namespace caustic
