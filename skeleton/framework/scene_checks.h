// What the trace program says about a scene before it renders it: the scenes a method
// cannot render (errors, with file:line:col) and scenes that would render, but probably not
// as meant (warnings: no camera, no lights, a point light that path tracing cannot reach).
//
// Compiled once per solution (it traces rays through the solution's Scene).
#pragma once

#include "scene.h"
#include "scene_description.h"

#include <cstdint>
#include <string>
#include <vector>

namespace caustic {

// Throws SceneBuildError naming the offending item when `method` cannot render the scene:
// photon mapping needs physical point lights (no constant or linear attenuation).
void checkSceneForMethod(const SceneDescription& description, const std::string& method);

// One line each, "file[:line:col]: what is wrong; what it means".
std::vector<std::string> sceneWarnings(const SceneDescription& description, const Scene& scene,
                                       const std::string& method);

// About how many bytes the photon maps of one pass need at their peak, from a pilot run of
// a few thousand photons (so it knows how many land per photon emitted in this scene).
double photonMemoryEstimate(const Scene& scene, long long globalPhotons, long long causticPhotons, std::uint64_t seed,
                            int threads);

}  // namespace caustic
