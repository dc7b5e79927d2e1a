// <<< reference-only
// INSTRUCTORS: this is the reference solution. skeleton/student/final_gather.cpp is generated
// from it by tests/tools/strip_solution.py (see the markers): edit here, then regenerate.
// >>>
// final_gather.cpp: task A2.5, indirect light by final gathering. This file is yours to edit.
//
// What you write: finalGather, declared in the framework's photon_tasks.h: from a diffuse
// point, rays in cosine-weighted directions (A1.1), each followed through mirrors and
// glass to the next diffuse surface, where the global photon map (A2.4) says what
// radiance comes back. Photon shading (A2.6) calls it at the first diffuse point.
//
// How it is checked: the grader's tests whose names start with "A2.5".
#include "not_implemented.h"
#include "photon_tasks.h"
#include "random.h"
#include "sampling.h"
#include "scene.h"

namespace caustic {

// <<< solution A2.5 (a helper of finalGather)
namespace {

// Follows a gathering ray through mirrors and glass to the next diffuse surface and returns
// the global map's estimate of the radiance it reflects back along the ray.
Radiance gatheredRadiance(const PhotonContext& context, const Ray& ray, int depth)
{
    Hit hit;
    if (!context.tracer.scene().intersect(ray, hit)) return Radiance(0.0);
    const Material& material = *hit.material;
    // Emission reached here is not counted: straight from a light it is direct lighting,
    // through mirrors and glass it is a caustic (the caustic map has it).
    Radiance radiance(0.0);
    if (material.diffuseProbability > 0.0) radiance = context.globalRadianceAt(hit);
    // A diffuse surface ends the gathering ray; mirrors and glass pass it on.
    if (material.reflectProbability + material.transmitProbability == 0.0 || depth >= RayTracer::kMaxDepth)
        return radiance;
    const Scatter next = material.scatter(ray, hit);
    if (!next.isSpecular()) return radiance;
    return radiance + next.weight * gatheredRadiance(context, next.ray, depth + 1);
}

}  // namespace

// >>>
Radiance finalGather(const PhotonContext& context, const Hit& hit, const Vec3& kd)
{
    // <<< solution A2.5
    const Vec3 normal = hit.facingNormal();
    Radiance sum(0.0);
    for (int i = 0; i < context.gatherRays; ++i) {
        const double u1 = uniform01(), u2 = uniform01();
        const Ray ray = spawnRay(hit.position, hit.normal, sampleCosineHemisphere(normal, u1, u2));
        sum += gatheredRadiance(context, ray, 0);
    }
    // With cosine-weighted directions, BRDF * cos / pdf = (kd / pi) * cos / (cos / pi) = kd:
    // the pi of the pdf cancels the 1/pi of the BRDF (handouts/derivations.md).
    return kd * sum / double(context.gatherRays);
    // === stub
    //: // TODO(A2.5): the average over context.gatherRays cosine-weighted rays from `hit` of the
    //: // radiance the global map gives where each ray, passed on by mirrors and glass, meets a
    //: // diffuse surface; times kd. See handouts/assignment.md §A2.5 Final gathering.
    //: reportNotImplemented("A2.5", __FILE__, __LINE__);
    //: (void)context, (void)hit, (void)kd;  // unused until you write the body
    //: return Radiance(0.0);  // no indirect light
    // >>>
}

}  // namespace caustic
