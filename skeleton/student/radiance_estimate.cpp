// radiance_estimate.cpp: task A2.4, radiance from a photon map. This file is yours to edit.
//
// What you write: estimateReflectedRadiance, declared in the framework's photon_tasks.h:
// the density estimate that turns the photons near a point (PhotonMap::nearest, in
// photon_map.h) into the radiance a Lambertian surface reflects there. Final gathering
// (A2.5) and the caustic term of photon shading (A2.6) both call it.
//
// How it is checked: the grader's tests whose names start with "A2.4".
#include "not_implemented.h"
#include "photon_tasks.h"

namespace caustic {

Radiance estimateReflectedRadiance(const PhotonMap& map, const Hit& hit, const Vec3& kd, const PhotonLookup& lookup)
{
    // TODO(A2.4): irradiance = the flux of the nearby photons strictly inside the search disc
    // (closer than radiusSquared: not the k-th) that arrived on this side of this surface,
    // divided by the disc's area; reflected radiance = (kd / pi) * irradiance.
    // See handouts/assignment.md §A2.4 Radiance estimate.
    reportNotImplemented("A2.4", __FILE__, __LINE__);
    (void)map, (void)hit, (void)kd, (void)lookup;  // unused until you write the body
    return Radiance(0.0);  // no light
}

}  // namespace caustic
