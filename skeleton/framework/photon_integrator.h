// --method photon: traces fresh photon maps before every pass, then renders the pass with
// the student's photonMappedRadiance.
#pragma once

#include "integrator.h"
#include "photon_tasks.h"
#include "scene.h"

#include <string>

namespace caustic {

// What --method photon draws (--view, handouts/assignment.md §A2). `Render` is the image;
// the others are debug views, one per task, each at the first surface a camera ray meets
// (they do not follow it through mirrors and glass: that is A2.6's work).
enum class PhotonView {
    Render,  // photonMappedRadiance (A2.6): the image the grader reads
    EmittedPhotons,  // A2.1: where each emitted photon first lands, as dots over the scene
    GlobalPhotons,  // A2.2: the global map's photons, as dots
    CausticPhotons,  // A2.3: the caustic map's photons, as dots
    RadianceEstimate,  // A2.4: the global map's radiance estimate (plus emission)
    Direct,  // A1.3: emission plus direct lighting, the first term of the split
    Caustics,  // A2.4 on the caustic map, the second term
    Gather,  // A2.5: final gathering, the third term
};

// The view's name on the command line ("render", "emitted-photons", ...); and back, which
// throws std::invalid_argument listing the names for an unknown one.
const char* photonViewName(PhotonView view);
PhotonView photonViewNamed(const std::string& name);

struct PhotonSettings {
    long long globalPhotons = 25000;  // emitted per pass for the global map
    long long causticPhotons = 200000;  // emitted per pass for the caustic map
    PhotonLookup lookup{50, 0.1};
    int gatherRays = 4;
    int precomputeStride = 4;  // precompute the global radiance at every 4th photon (2 or more)
    std::uint64_t seed = 1;
    PhotonView view = PhotonView::Render;
};

class PhotonIntegrator final : public Integrator {
public:
    // Throws std::runtime_error when the scene has a light photon mapping cannot emit from.
    PhotonIntegrator(const Scene& scene, const PhotonSettings& settings);

    void beginPass(int pass, int threads) override;
    Radiance cameraRadiance(const Ray& cameraRay) const override;
    std::map<std::string, double> parameters() const override;

    const PhotonMap& globalMap() const { return globalMap_; }
    const PhotonMap& causticMap() const { return causticMap_; }

private:
    Radiance viewRadiance(const PhotonContext& context, const Ray& cameraRay) const;

    const Scene& scene_;
    PhotonSettings settings_;
    RayTracer tracer_;
    PhotonMap globalMap_, causticMap_;
    PrecomputedRadiance globalRadiance_;
    double photonSeconds_ = 0.0;  // photon tracing and map building, all passes
};

// Traces `count` photons (streams keyed by seed, stream, photon index), in parallel and
// deterministically: the photons come out in emission order whatever the thread count.
std::vector<Photon> tracePhotons(const Scene& scene, long long count, bool causticMap, std::uint64_t seed,
                                 std::uint64_t stream, int threads);

// The global map's reflected radiance at every stride-th photon (stride 2 or more), by the
// student's estimateReflectedRadiance on the photons between those points: what final
// gathering reads (PhotonContext::globalRadianceAt).
PrecomputedRadiance precomputeGlobalRadiance(const PhotonMap& globalMap, int stride, int threads,
                                             const PhotonLookup& lookup);

}  // namespace caustic
