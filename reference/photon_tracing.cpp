// <<< reference-only
// INSTRUCTORS: this is the reference solution. skeleton/student/photon_tracing.cpp is generated
// from it by tests/tools/strip_solution.py (see the markers): edit here, then regenerate.
// >>>
// photon_tracing.cpp: tasks A2.2 and A2.3, following photons into the two photon maps.
// This file is yours to edit.
//
// What you write: traceGlobalPhoton (A2.2) and traceCausticPhoton (A2.3), declared in the
// framework's photon_tasks.h. Each follows one emitted photon through the scene, bouncing
// it with your Material::scatter (A1.5), and appends a Photon (photon_map.h) wherever the
// map in question wants one. The framework builds the kd-trees from what you store.
//
// How it is checked: the grader's tests whose names start with "A2.2" and "A2.3".
#include "not_implemented.h"
#include "photon_tasks.h"
#include "scene.h"

namespace caustic {

namespace {

// Stops photon paths that Russian roulette has not ended (it ends almost all long before).
constexpr int kMaxPhotonBounces = 256;

}  // namespace

void traceGlobalPhoton(const Scene& scene, const EmittedPhoton& photon, std::vector<Photon>& globalMap)
{
    // <<< solution A2.2
    Ray ray = photon.ray;
    Radiance flux = photon.flux;
    for (int bounce = 0; bounce < kMaxPhotonBounces; ++bounce) {
        Hit hit;
        if (!scene.intersect(ray, hit)) return;
        const Material& material = *hit.material;
        // Every diffuse landing, direct or not: the global map describes all light reflected
        // diffusely, and is only ever looked up at the end of a final-gathering ray.
        if (material.diffuseProbability > 0.0) globalMap.push_back(makePhoton(ray, hit, flux));
        const Scatter next = material.scatter(ray, hit);
        if (next.kind == Scatter::Kind::Absorbed) return;
        flux *= next.weight;
        ray = next.ray;
    }
    // === stub
    //: // TODO(A2.2): follow the photon (Scene::intersect, Material::scatter, its weight on the
    //: // flux) until it is absorbed or leaves, storing it at every surface with a diffuse part.
    //: // See handouts/assignment.md §A2.2 Global photon map.
    //: reportNotImplemented("A2.2", __FILE__, __LINE__);
    //: (void)scene, (void)photon, (void)globalMap;  // unused until you write the body
    //: // Stores nothing: the global map stays empty.
    // >>>
}

void traceCausticPhoton(const Scene& scene, const EmittedPhoton& photon, std::vector<Photon>& causticMap)
{
    // <<< solution A2.3
    Ray ray = photon.ray;
    Radiance flux = photon.flux;
    for (int bounce = 0; bounce < kMaxPhotonBounces; ++bounce) {
        Hit hit;
        if (!scene.intersect(ray, hit)) return;
        const Material& material = *hit.material;
        // Light -> one or more specular bounces -> this diffuse surface: a caustic.
        if (bounce > 0 && material.diffuseProbability > 0.0) causticMap.push_back(makePhoton(ray, hit, flux));
        const Scatter next = material.scatter(ray, hit);
        // Only purely specular chains make caustics; after a diffuse bounce the light is
        // the global map's (and direct lighting's) business.
        if (!next.isSpecular()) return;
        flux *= next.weight;
        ray = next.ray;
    }
    // === stub
    //: // TODO(A2.3): follow the photon as in A2.2, but store it only where it reaches a diffuse
    //: // surface after one or more specular bounces and nothing else; a diffuse bounce ends
    //: // it. See handouts/assignment.md §A2.3 Caustic photon map.
    //: reportNotImplemented("A2.3", __FILE__, __LINE__);
    //: (void)scene, (void)photon, (void)causticMap;  // unused until you write the body
    //: // Stores nothing: the caustic map stays empty.
    // >>>
}

}  // namespace caustic
