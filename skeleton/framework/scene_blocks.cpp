#include "scene_blocks.h"

#include "scene_vocabulary.h"

#include <string>

namespace caustic {

namespace {

constexpr double kEnergyTolerance = 1e-9;  // kd + kr + kt may exceed 1 by rounding only
// The image stores 32-bit floats: an emitted radiance above this would be infinity in every
// pixel that sees the light, and a point light's intensity above it overflows wherever it
// lights a surface within a metre or so. Both are mistakes (the sun is about 2e7 W/(m^2 sr)).
constexpr double kLargestLight = 3.4028234663852886e38;  // FLT_MAX
constexpr double kParallelTolerance = 1e-9;
const char* const kChannels[3] = {"red", "green", "blue"};

// "diffuse + reflective + transmissive exceeds 1 in the green channel: 0.6 + 0.5 + 0 = 1.1"
std::string energyMessage(const MaterialDescription& m, int c, double sum)
{
    return "diffuse + reflective + transmissive exceeds 1 in the " + std::string(kChannels[c]) +
           " channel: " + formatNumber(m.diffuse[c]) + " + " + formatNumber(m.reflective[c]) + " + " +
           formatNumber(m.transmissive[c]) + " = " + formatNumber(sum) + " (the surface would create energy)";
}

}  // namespace

MaterialDescription readMaterialBlock(SceneReader& reader, const Token& materialKey, ShapeKind kind)
{
    MaterialDescription material;
    auto readValue = [&](const std::string& key, const Token& keyToken) {
        Token start = reader.peek();
        if (key == "index") {
            material.index = reader.readNumber("'index'");
            if (material.index < 1.0) {
                reader.fail(start, "index of refraction must be >= 1, found " + formatNumber(material.index));
            }
            return true;
        }
        const glm::dvec3 value = reader.readVector("'" + key + "'", start);
        const bool emissive = key == "emissive";
        for (int c = 0; c < 3; ++c) {
            if (value[c] < 0.0 || (!emissive && value[c] > 1.0)) {
                reader.fail(start, key + (emissive ? " must be >= 0" : " must be in [0, 1]") +
                                       " in each channel, found " + formatNumber(value[c]) + " in the " + kChannels[c] +
                                       " channel");
            }
        }
        for (int c = 0; c < 3; ++c) {
            if (emissive && value[c] > kLargestLight) {
                reader.fail(start, "emissive " + formatNumber(value[c]) + " in the " + kChannels[c] +
                                       " channel is beyond what the image's 32-bit floats can hold (3.4e38); every "
                                       "pixel that sees this light would be infinite");
            }
        }
        if (emissive && kind == ShapeKind::Sphere && !isZero(value)) {
            reader.fail(keyToken,
                        "only squares may emit light (area lights are emissive squares); "
                        "a sphere's emissive must be (0, 0, 0)");
        }
        if (key == "diffuse") material.diffuse = value;
        if (key == "reflective") material.reflective = value;
        if (key == "transmissive") material.transmissive = value;
        if (emissive) material.emissive = value;
        return true;
    };
    reader.readBlock(materialKey, "after 'material ='", materialKeys(), readValue);

    // Checked after the block: the three keys may come in any order.
    for (int c = 0; c < 3; ++c) {
        const double sum = material.diffuse[c] + material.reflective[c] + material.transmissive[c];
        if (sum > 1.0 + kEnergyTolerance) reader.fail(materialKey, energyMessage(material, c, sum));
    }
    return material;
}

CameraDescription readCameraBlock(SceneReader& reader, const Token& keyword)
{
    CameraDescription camera;
    Token viewStart, upStart;
    bool viewGiven = false, upGiven = false;
    auto readValue = [&](const std::string& key, const Token&) {
        Token start = reader.peek();
        const std::string what = "'" + key + "'";
        if (key == "position") {
            camera.position = reader.readVector(what, start);
        } else if (key == "viewdir") {
            camera.viewDirection = reader.readVector(what, viewStart);
            viewGiven = true;
            if (isZero(camera.viewDirection)) {
                reader.fail(viewStart, "viewdir must not be (0, 0, 0)");
            }
        } else if (key == "updir") {
            camera.upDirection = reader.readVector(what, upStart);
            upGiven = true;
            if (isZero(camera.upDirection)) reader.fail(upStart, "updir must not be (0, 0, 0)");
        } else if (key == "fov") {
            camera.fovDegrees = reader.readNumber(what);
            if (!(camera.fovDegrees > 0.0 && camera.fovDegrees < 180.0)) {
                reader.fail(start,
                            "fov is the vertical field of view in degrees and must be in "
                            "(0, 180), found " +
                                formatNumber(camera.fovDegrees));
            }
        } else {
            camera.aspectRatio = reader.readNumber(what);
            camera.aspectRatioGiven = true;
            if (!(camera.aspectRatio > 0.0)) {
                reader.fail(start, "aspectratio must be > 0, found " + formatNumber(camera.aspectRatio));
            }
        }
        return true;
    };
    reader.readBlock(keyword, "after 'camera'", cameraKeys(), readValue);

    // Checked after the block: viewdir and updir may come in either order, or be defaults.
    const glm::dvec3 view = safeNormalize(camera.viewDirection);
    const glm::dvec3 up = safeNormalize(camera.upDirection);
    if (glm::length(glm::cross(view, up)) < kParallelTolerance) {
        std::string message = "updir " + formatVector(camera.upDirection) + " is parallel to viewdir " +
                              formatVector(camera.viewDirection) + "; the camera's roll would be undefined";
        if (!upGiven) message += " (give an updir)";
        reader.fail(upGiven ? upStart : (viewGiven ? viewStart : keyword), message);
    }
    return camera;
}

PointLightDescription readPointLightBlock(SceneReader& reader, const Token& keyword)
{
    PointLightDescription light;
    light.where = reader.locationOf(keyword);
    auto readValue = [&](const std::string& key, const Token& keyToken) {
        Token start = reader.peek();
        const std::string what = "'" + keyToken.text + "'";  // "colour" stays "colour"
        if (key == "position") {
            light.position = reader.readVector(what, start);
        } else if (key == "color") {
            light.color = reader.readVector(what, start);
            for (int c = 0; c < 3; ++c) {
                if (light.color[c] < 0.0) {
                    reader.fail(start, keyToken.text + " must be >= 0 in each channel, found " +
                                           formatNumber(light.color[c]) + " in the " + kChannels[c] + " channel");
                }
                if (light.color[c] > kLargestLight) {
                    reader.fail(start, keyToken.text + " " + formatNumber(light.color[c]) + " in the " + kChannels[c] +
                                           " channel is beyond what the image's 32-bit floats can hold (3.4e38); "
                                           "the surfaces it lights would be infinite");
                }
            }
        } else {
            const double coefficient = reader.readNumber(what);
            if (coefficient < 0.0) {
                reader.fail(start, key + " must be >= 0, found " + formatNumber(coefficient));
            }
            if (key == "constant_attenuation_coeff") light.constantAttenuation = coefficient;
            if (key == "linear_attenuation_coeff") light.linearAttenuation = coefficient;
            if (key == "quadratic_attenuation_coeff") light.quadraticAttenuation = coefficient;
        }
        return true;
    };
    reader.readBlock(keyword, "after 'point_light'", pointLightKeys(), readValue);

    if (light.constantAttenuation == 0.0 && light.linearAttenuation == 0.0 && light.quadraticAttenuation == 0.0) {
        reader.fail(keyword,
                    "the attenuation coefficients of a point_light must not all be 0 "
                    "(the irradiance would be infinite)");
    }
    return light;
}

}  // namespace caustic
