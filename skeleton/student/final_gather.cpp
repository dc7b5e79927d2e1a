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

Radiance finalGather(const PhotonContext& context, const Hit& hit, const Vec3& kd)
{
    // TODO(A2.5): the average over context.gatherRays cosine-weighted rays from `hit` of the
    // radiance the global map gives where each ray, passed on by mirrors and glass, meets a
    // diffuse surface; times kd. See handouts/assignment.md §A2.5 Final gathering.
    reportNotImplemented("A2.5", __FILE__, __LINE__);
    (void)context, (void)hit, (void)kd;  // unused until you write the body
    return Radiance(0.0);  // no indirect light
}

}  // namespace caustic
