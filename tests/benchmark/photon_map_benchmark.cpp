// photon-map-benchmark [SCENE]: photon tracing, map building and lookup speeds on the
// canonical scene's real photons, nanoflann (used by caustic) side by side with
// Boost.Geometry's R-tree (the other well-kept Debian option) and brute force.
#include "photon_integrator.h"
#include "random.h"
#include "scene_parser.h"

#include <boost/geometry.hpp>
#include <boost/geometry/index/rtree.hpp>

#include <chrono>
#include <cstdio>

using namespace caustic;
namespace bg = boost::geometry;
namespace bgi = boost::geometry::index;

namespace {

double secondsSince(std::chrono::steady_clock::time_point start)
{
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

using Point = bg::model::point<double, 3, bg::cs::cartesian>;
using Entry = std::pair<Point, std::uint32_t>;

}  // namespace

int main(int argc, char** argv)
{
    const std::string scenePath =
        argc > 1 ? argv[1] : CAUSTIC_SOURCE_DIR "/assignments/monte-carlo/scenes/cornell-spheres.ray";
    const auto scene = Scene::build(parseSceneFile(scenePath));
    constexpr long long kEmitted = 200000;
    constexpr int kLookups = 200000, k = 50;
    const double maxRadius = 0.1;

    auto start = std::chrono::steady_clock::now();
    std::vector<Photon> photons = tracePhotons(*scene, kEmitted, false, 1, 0, 1);
    const double traceSeconds = secondsSince(start);
    std::printf("photon tracing (1 thread): %lld emitted, %zu stored, %.2f M photons emitted/s\n", kEmitted,
                photons.size(), kEmitted / traceSeconds * 1e-6);

    // Queries: positions of stored photons (the lookups the renderer makes are on surfaces).
    std::vector<Vec3> queries;
    RandomStream random(2, 0, 0);
    for (int i = 0; i < kLookups; ++i) queries.push_back(photons[random.nextUint32() % photons.size()].position);

    start = std::chrono::steady_clock::now();
    PhotonMap map;
    map.build(photons);
    const double nanoflannBuild = secondsSince(start);
    start = std::chrono::steady_clock::now();
    double checksum = 0.0;
    for (const Vec3& q : queries) checksum += map.nearest(q, k, maxRadius).radiusSquared;
    const double nanoflannLookups = secondsSince(start);

    start = std::chrono::steady_clock::now();
    std::vector<Entry> entries;
    entries.reserve(map.size());
    for (std::uint32_t i = 0; i < map.size(); ++i) {
        const Vec3& p = map.photons()[i].position;
        entries.emplace_back(Point(p.x, p.y, p.z), i);
    }
    const bgi::rtree<Entry, bgi::rstar<16>> rtree(entries);  // bulk loading (packing)
    const double rtreeBuild = secondsSince(start);
    start = std::chrono::steady_clock::now();
    double rtreeChecksum = 0.0;
    std::vector<Entry> found;
    for (const Vec3& q : queries) {
        found.clear();
        const Point point(q.x, q.y, q.z);
        rtree.query(bgi::nearest(point, k), std::back_inserter(found));
        double farthest = 0.0;
        for (const Entry& e : found) farthest = std::max(farthest, bg::comparable_distance(e.first, point));
        rtreeChecksum += std::min(farthest, maxRadius * maxRadius);
    }
    const double rtreeLookups = secondsSince(start);

    std::printf("map of %zu photons, k = %d, %d lookups (1 thread):\n", map.size(), k, kLookups);
    std::printf("  nanoflann kd-tree     build %.3f s, %.2f M lookups/s\n", nanoflannBuild,
                kLookups / nanoflannLookups * 1e-6);
    std::printf("  Boost.Geometry rtree  build %.3f s, %.2f M lookups/s\n", rtreeBuild, kLookups / rtreeLookups * 1e-6);
    std::printf("  lookups: nanoflann is %.2fx the speed of the R-tree; build %.2fx\n", rtreeLookups / nanoflannLookups,
                rtreeBuild / nanoflannBuild);
    std::printf("  (checksums agree to %.2g)\n", std::abs(checksum - rtreeChecksum) / checksum);
    return 0;
}
