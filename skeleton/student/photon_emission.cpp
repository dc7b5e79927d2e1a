// photon_emission.cpp: task A2.1, photons leaving the lights. This file is yours to edit.
//
// What you write: the two emitPhoton functions declared in the framework's photon_tasks.h:
// where a photon starts, in which direction it leaves, and the power of the whole light
// (the framework divides it among the photons and chooses the light). Your photon tracing
// (A2.2, A2.3) follows the photon from there.
//
// How it is checked: the grader's tests whose names start with "A2.1".
#include "lights.h"
#include "not_implemented.h"
#include "photon_tasks.h"
#include "random.h"
#include "sampling.h"

namespace caustic {

EmittedPhoton emitPhoton(const AreaLight& light)
{
    // TODO(A2.1): a uniform point of light.square, a cosine-weighted direction about its
    // normal (sampleCosineHemisphere, A1.1), and the square's whole emitted power. See
    // handouts/assignment.md §A2.1 Photon emission.
    reportNotImplemented("A2.1", __FILE__, __LINE__);
    (void)light;  // unused until you write the body
    return EmittedPhoton{};  // carries no light: zero flux
}

EmittedPhoton emitPhoton(const PointLight& light)
{
    // TODO(A2.1): a direction uniform over the sphere from light.position, and the light's
    // whole emitted power. See handouts/assignment.md §A2.1 Photon emission.
    reportNotImplemented("A2.1", __FILE__, __LINE__);
    (void)light;  // unused until you write the body
    return EmittedPhoton{};  // carries no light: zero flux
}

}  // namespace caustic
