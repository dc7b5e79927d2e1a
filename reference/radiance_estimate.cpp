// <<< reference-only
// INSTRUCTORS: this is the reference solution. skeleton/student/radiance_estimate.cpp is generated
// from it by tests/tools/strip_solution.py (see the markers): edit here, then regenerate.
// >>>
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
    // <<< solution A2.4
    const NearbyPhotons nearby = map.nearest(hit.position, lookup.nearestPhotons, lookup.maxRadius);
    const Vec3 normal = hit.facingNormal();
    Radiance flux(0.0);
    for (std::size_t i = 0; i < nearby.photons.size(); ++i) {
        const Photon& photon = *nearby.photons[i];
        // Only the photons strictly inside the disc: when k were found, the k-th lies on its
        // edge, and counting it would make the estimate k / (k - 1) too bright on average
        // (derivations.md (g)); with fewer than k, all of them lie inside.
        if (nearby.distancesSquared[i] >= nearby.radiusSquared) continue;
        // Only photons that arrived on this side of this surface: a photon on the other
        // face of a wall, or on the neighbouring wall at a corner, is not light reaching here.
        if (glm::dot(photon.normal, normal) > 0.9 && glm::dot(photon.direction, normal) < 0.0) flux += photon.flux;
    }
    // Irradiance = flux / area of the disc (no filter); a Lambertian surface reflects
    // radiance (kd / pi) * irradiance in every direction.
    const Radiance irradiance = flux / (kPi * nearby.radiusSquared);
    return kd * kInvPi * irradiance;
    // === stub
    //: // TODO(A2.4): irradiance = the flux of the nearby photons strictly inside the search disc
    //: // (closer than radiusSquared: not the k-th) that arrived on this side of this surface,
    //: // divided by the disc's area; reflected radiance = (kd / pi) * irradiance.
    //: // See handouts/assignment.md §A2.4 Radiance estimate.
    //: reportNotImplemented("A2.4", __FILE__, __LINE__);
    //: (void)map, (void)hit, (void)kd, (void)lookup;  // unused until you write the body
    //: return Radiance(0.0);  // no light
    // >>>
}

}  // namespace caustic
