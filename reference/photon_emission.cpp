// <<< reference-only
// INSTRUCTORS: this is the reference solution. skeleton/student/photon_emission.cpp is generated
// from it by tests/tools/strip_solution.py (see the markers): edit here, then regenerate.
// >>>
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
    // <<< solution A2.1
    // A Lambertian emitter of radiance Le and area A sends out power pi * Le * A, with
    // positions uniform over the square and directions cosine-distributed about its normal.
    const double u = uniform01(), v = uniform01();  // named: argument order is unspecified
    const Vec3 origin = light.square.pointAt(u, v);
    const double u1 = uniform01(), u2 = uniform01();
    const Vec3 direction = sampleCosineHemisphere(light.square.normal, u1, u2);
    return EmittedPhoton{spawnRay(origin, light.square.normal, direction),
                         kPi * light.square.area() * light.emittedRadiance};
    // === stub
    //: // TODO(A2.1): a uniform point of light.square, a cosine-weighted direction about its
    //: // normal (sampleCosineHemisphere, A1.1), and the square's whole emitted power. See
    //: // handouts/assignment.md §A2.1 Photon emission.
    //: reportNotImplemented("A2.1", __FILE__, __LINE__);
    //: (void)light;  // unused until you write the body
    //: return EmittedPhoton{};  // carries no light: zero flux
    // >>>
}

EmittedPhoton emitPhoton(const PointLight& light)
{
    // <<< solution A2.1
    // An isotropic point light of intensity I emits power 4 pi I, uniformly over directions.
    const double z = 1.0 - 2.0 * uniform01();
    const double phi = 2.0 * kPi * uniform01();
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    return EmittedPhoton{Ray{light.position, Vec3(r * std::cos(phi), r * std::sin(phi), z)},
                         4.0 * kPi * light.intensity};
    // === stub
    //: // TODO(A2.1): a direction uniform over the sphere from light.position, and the light's
    //: // whole emitted power. See handouts/assignment.md §A2.1 Photon emission.
    //: reportNotImplemented("A2.1", __FILE__, __LINE__);
    //: (void)light;  // unused until you write the body
    //: return EmittedPhoton{};  // carries no light: zero flux
    // >>>
}

}  // namespace caustic
