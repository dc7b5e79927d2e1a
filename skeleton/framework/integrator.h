// A light-transport method, as chosen by --method: it answers "what radiance arrives
// along this camera ray?" for the render loop.
#pragma once

#include "ray.h"

#include <map>
#include <string>

namespace caustic {

class Integrator {
public:
    virtual ~Integrator() = default;

    // Prepares pass `pass` (photon mapping traces its maps here). Called with no camera
    // sample running; it may use up to `threads` threads of its own.
    virtual void beginPass(int pass, int threads) { (void)pass, (void)threads; }

    // Radiance along a camera ray. Called concurrently from many threads, each with its
    // own random stream installed.
    virtual Radiance cameraRadiance(const Ray& cameraRay) const = 0;

    // Settings to record in the output's header (e.g. photon counts), name -> value.
    virtual std::map<std::string, double> parameters() const { return {}; }
};

}  // namespace caustic
