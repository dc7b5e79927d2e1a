#include "integrator_factory.h"

#include "path_integrator.h"
#include "path_no_nee_integrator.h"
#include "photon_integrator.h"

#include <stdexcept>

namespace caustic {

MethodPlan planMethod(const CommandLine& line)
{
    MethodPlan plan;
    if (line.method == "photon") {
        plan.passes = line.passes.value_or(8);
        plan.samplesPerEstimate = line.spp.value_or(4);
    } else if (line.passes) {
        plan.passes = *line.passes;
        plan.samplesPerEstimate = line.spp.value_or(64);
    } else {
        plan.estimatesPerPass = line.spp.value_or(64);
    }
    return plan;
}

std::unique_ptr<Integrator> makeIntegrator(const CommandLine& line, const Scene& scene)
{
    if (line.view != "render" && line.method != "photon")
        throw std::runtime_error("--view " + line.view + " is a view of photon mapping: add --method photon");
    if (line.method == "path") return std::make_unique<PathIntegrator>(scene);
    if (line.method == "path-no-nee") return std::make_unique<PathNoNeeIntegrator>(scene);
    if (line.method == "photon") {
        PhotonSettings settings;
        settings.globalPhotons = line.globalPhotons;
        settings.causticPhotons = line.causticPhotons;
        settings.lookup.nearestPhotons = line.nearestPhotons;
        settings.lookup.maxRadius = line.maxRadius;
        settings.gatherRays = line.gatherRays;
        settings.seed = line.seed;
        settings.view = photonViewNamed(line.view);
        return std::make_unique<PhotonIntegrator>(scene, settings);
    }
    throw std::runtime_error("--method " + line.method + " is not available in this build yet");
}

}  // namespace caustic
