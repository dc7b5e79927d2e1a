// Photons and the photon map: a kd-tree over photon positions (nanoflann), queried for the
// k nearest photons around a point.
//
// nanoflann (Debian's libnanoflann-dev) is a well-kept header-only kd-tree; a test
// compares its answers with brute force (tests/framework/test_photon_map.cpp).
#pragma once

#include "vector_math.h"

#include <functional>
#include <memory>
#include <vector>

namespace caustic {

class Material;

// A kd-tree over photon positions (nanoflann's, defined in photon_map.cpp); shared by the
// photon map and the precomputed radiance, whose destructors live where it is complete.
struct PhotonPositionTree;

// A photon stored where it landed on a diffuse surface.
struct Photon {
    Vec3 position{0.0};
    Vec3 direction{0.0};  // unit direction of travel (towards the surface)
    Vec3 normal{0.0};  // the surface's normal on the side the photon arrived from
    Radiance flux{0.0};  // power carried [W], per channel
    const Material* material = nullptr;  // the surface it landed on
};

// The photons found around a query point, nearest first.
struct NearbyPhotons {
    std::vector<const Photon*> photons;
    std::vector<double> distancesSquared;  // to the query point, same order
    double radiusSquared = 0.0;  // the search disc: min(k-th distance, maxRadius)^2
};

class PhotonMap {
public:
    PhotonMap();
    ~PhotonMap();
    PhotonMap(PhotonMap&&) noexcept;
    PhotonMap& operator=(PhotonMap&&) noexcept;

    // Takes the photons and builds the tree. The photons' order is kept, so the same
    // photons give the same tree and the same answers.
    void build(std::vector<Photon> photons);

    // The k nearest photons within maxRadius of `point`. radiusSquared is the squared
    // distance of the k-th nearest photon, or maxRadius^2 when fewer than k lie within it.
    NearbyPhotons nearest(const Vec3& point, int k, double maxRadius) const;

    const std::vector<Photon>& photons() const { return photons_; }
    std::size_t size() const { return photons_.size(); }

private:
    std::vector<Photon> photons_;
    std::unique_ptr<PhotonPositionTree> tree_;
};

// The global map's reflected radiance, estimated once at every `stride`-th photon
// (Christensen 1999, "Faster photon map global illumination"). Final gathering looks up
// the nearest such point instead of running a k-nearest estimate per gathering ray: the
// estimate is as smooth as before (gathering averages it anyway) and a lookup costs about
// a twentieth as much.
class PrecomputedRadiance {
public:
    PrecomputedRadiance();
    ~PrecomputedRadiance();
    PrecomputedRadiance(PrecomputedRadiance&&) noexcept;
    PrecomputedRadiance& operator=(PrecomputedRadiance&&) noexcept;

    // `estimate(photon)` gives the radiance reflected where `photon` landed; it is called
    // from `threads` threads at once, for the photons 0, stride, 2 stride, ...
    template <typename Estimate>
    void build(const PhotonMap& map, int stride, int threads, Estimate&& estimate);

    // The precomputed radiance nearest to `position` on a surface facing `normal`, within
    // maxRadius; black when there is none.
    Radiance at(const Vec3& position, const Vec3& normal, double maxRadius) const;

    std::size_t size() const { return points_.size(); }

private:
    void buildTree();
    std::vector<Photon> points_;  // position, normal, and the radiance in `flux`
    std::unique_ptr<PhotonPositionTree> tree_;
};

// The photons of `map` that PrecomputedRadiance::build with this stride does not take as
// points (all but 0, stride, 2 stride, ...), each with its flux times stride / (stride - 1),
// so that together they carry the whole map's power (none when stride is 1). The framework
// estimates the radiance at the points from these: the photons around a point are then
// independent of where the points are, which the nearest-point lookup needs to keep the
// estimate's mean (handouts/derivations.md (g)).
std::vector<Photon> photonsBetweenPoints(const PhotonMap& map, int stride);

// Runs f(i) for i in [0, count) on `threads` threads.
void parallelFor(long long count, int threads, const std::function<void(long long)>& f);

template <typename Estimate>
void PrecomputedRadiance::build(const PhotonMap& map, int stride, int threads, Estimate&& estimate)
{
    const std::vector<Photon>& photons = map.photons();
    const long long count = (static_cast<long long>(photons.size()) + stride - 1) / stride;
    points_.assign(static_cast<std::size_t>(count), Photon{});
    parallelFor(count, threads, [&](long long i) {
        Photon point = photons[static_cast<std::size_t>(i * stride)];
        point.flux = estimate(point);
        points_[static_cast<std::size_t>(i)] = point;
    });
    buildTree();
}

}  // namespace caustic
