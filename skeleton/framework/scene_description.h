// The scene exactly as the .ray file states it, before any geometry is built.
//
// The parser (scene_parser.h) produces this plain data; scene building turns it into
// intersectable primitives and lights. Keeping the two apart lets the parser be tested
// without a renderer and lets every solution (reference, skeleton, submissions) share it.
#pragma once

#include <glm/glm.hpp>

#include <string>
#include <vector>

namespace caustic {

// Where a construct appeared in a scene file; used in error messages as file:line:col.
struct SourceLocation {
    std::string file;
    int line = 0;
    int column = 0;
};

// Material coefficients, each an RGB triple in [0, 1]. Per channel,
// diffuse + reflective + transmissive <= 1 (the parser enforces it), so the Russian
// roulette of the handout is a valid probability split.
struct MaterialDescription {
    glm::dvec3 diffuse{0.0};  // kd: Lambertian reflectance (BRDF kd / pi)
    glm::dvec3 reflective{0.0};  // kr: perfect mirror
    glm::dvec3 transmissive{0.0};  // kt: dielectric (Schlick Fresnel), index below
    glm::dvec3 emissive{0.0};  // Le: emitted radiance [W / (m^2 sr)], squares only
    double index = 1.0;  // index of refraction of the inside (outside is 1)
};

// The SBT camera. fov is the *vertical* field of view in degrees; aspectRatio is
// width / height of the image plane.
struct CameraDescription {
    glm::dvec3 position{0.0, 0.0, 0.0};
    glm::dvec3 viewDirection{0.0, 0.0, -1.0};
    glm::dvec3 upDirection{0.0, 1.0, 0.0};
    double fovDegrees = 30.0;
    double aspectRatio = 1.0;
    bool aspectRatioGiven = false;  // true when the file sets aspectratio explicitly
};

// An isotropic point light. color is its radiant intensity [W / sr] per channel; the
// irradiance at distance d (normal incidence) is color / (c + l d + q d^2). The default
// c = 0, l = 0, q = 1 is the physical inverse-square law.
struct PointLightDescription {
    glm::dvec3 position{0.0};
    glm::dvec3 color{1.0};
    double constantAttenuation = 0.0;
    double linearAttenuation = 0.0;
    double quadraticAttenuation = 1.0;
    SourceLocation where;
};

enum class ShapeKind {
    Sphere,  // unit sphere (radius 1) at the object-space origin
    Square,  // unit square, x and y in [-0.5, 0.5], z = 0, normal +z (object space)
};

// One primitive with its accumulated object-to-world transform. The transforms of the
// file compose outside-in: translate(t, rotate(r, sphere)) is world = T * R * object.
struct ShapeDescription {
    ShapeKind kind = ShapeKind::Sphere;
    glm::dmat4 objectToWorld{1.0};
    MaterialDescription material;
    SourceLocation where;
};

struct SceneDescription {
    std::string file;  // the path the scene was read from (or a label for in-memory text)
    CameraDescription camera;
    bool cameraGiven = false;
    std::vector<PointLightDescription> pointLights;
    std::vector<ShapeDescription> shapes;
};

}  // namespace caustic
