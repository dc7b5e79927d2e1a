// Maps --method and its options to an integrator and to how the film counts estimates.
#pragma once

#include "cli_options.h"
#include "integrator.h"

#include <memory>

namespace caustic {

class Scene;

struct MethodPlan {
    int passes = 1;
    int estimatesPerPass = 1;
    int samplesPerEstimate = 1;
};

// path (and path-no-nee): one pass, every camera sample an independent estimate (or, with --passes K, K
// passes of spp samples each). photon: K passes (default 8), each pass's pixel mean over
// its spp samples (default 4) one estimate, since samples within a pass share the photon maps.
MethodPlan planMethod(const CommandLine& line);

std::unique_ptr<Integrator> makeIntegrator(const CommandLine& line, const Scene& scene);

}  // namespace caustic
