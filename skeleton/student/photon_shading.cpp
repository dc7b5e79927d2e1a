// photon_shading.cpp: task A2.6, the photon mapper's radiance along an eye ray. This file
// is yours to edit.
//
// What you write: photonMappedRadiance, declared in the framework's photon_tasks.h, whose
// top comment shows the split: emission, direct lighting (A1.3), caustics (A2.4 on the
// caustic map) and indirect light (A2.5) at the first diffuse point seen through any
// mirrors and glass. The framework calls it for every camera sample of --method photon.
//
// How it is checked: the grader's tests whose names start with "A2.6".
#include "material.h"
#include "not_implemented.h"
#include "photon_tasks.h"
#include "scene.h"

namespace caustic {

Radiance photonMappedRadiance(const PhotonContext& context, const Ray& ray, const PathState& path)
{
    // TODO(A2.6): find the hit; add emission (if path.countsEmission) and, at a diffuse
    // surface, the three diffuse terms; trace on through mirrors and glass with
    // Material::scatter. See handouts/assignment.md §A2.6 Photon shading.
    reportNotImplemented("A2.6", __FILE__, __LINE__);
    (void)context, (void)ray, (void)path;  // unused until you write the body
    return Radiance(0.0);  // black
}

}  // namespace caustic
