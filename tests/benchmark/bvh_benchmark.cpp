// bvh-benchmark [--csv FILE] [--quick]: the flat primitive loop that caustic's Scene uses
// against a bounding volume hierarchy, over 1 to 10,000 spheres, closest-hit queries, one
// thread, measured side by side (alternating rounds, median of 5, the thread's CPU time so
// that other work on a shared machine does not count; the machine is printed and written
// into every CSV row). The evidence behind
// "the course scenes need no BVH" (handouts/performance.md).
//
// Two series: "spheres" (N spheres in a cube, rays from outside into it) and "room" (the
// same spheres inside the closed room of the course scenes: 6 wall squares and a light
// that enclose every ray, so every ray must test them however the tree is built).
//
// The BVH lives here only, on purpose: Debian's well-kept ray tracing kernel (Embree 3,
// libembree-dev) intersects in single precision and owns the primitives, so it would not
// be the same computation as the flat double-precision loop it is compared with. This one is
// the textbook binary tree (binned surface area heuristic, slab tests, near child first),
// in double precision around the framework's own Sphere and Parallelogram tests, and every
// query's answer is checked against the flat loop's.
#include "primitives.h"
#include "random.h"

#include <algorithm>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <vector>

using namespace caustic;

namespace {

struct Box {
    Vec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
    void grow(const Vec3& p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
    void grow(const Box& b) { grow(b.lo), grow(b.hi); }
    Vec3 center() const { return 0.5 * (lo + hi); }
    // Entry distance of the ray into the box, or +infinity when it misses within (0, tMax).
    double enter(const Vec3& origin, const Vec3& inverse, double tMax) const
    {
        double tNear = 0.0, tFar = tMax;
        for (int a = 0; a < 3; ++a) {
            double t0 = (lo[a] - origin[a]) * inverse[a], t1 = (hi[a] - origin[a]) * inverse[a];
            if (t0 > t1) std::swap(t0, t1);
            tNear = t0 > tNear ? t0 : tNear;
            tFar = t1 < tFar ? t1 : tFar;
        }
        return tNear <= tFar ? tNear : Sphere::kNoHit;
    }
};

struct Primitives {
    std::vector<Sphere> spheres;
    std::vector<Parallelogram> squares;
    std::size_t size() const { return spheres.size() + squares.size(); }
    double intersect(std::size_t i, const Ray& ray, double tMax) const
    {
        return i < spheres.size() ? spheres[i].intersect(ray, 0.0, tMax)
                                  : squares[i - spheres.size()].intersect(ray, 0.0, tMax);
    }
    Box bounds(std::size_t i) const
    {
        Box box;
        if (i < spheres.size()) {
            box.grow(spheres[i].center - Vec3(spheres[i].radius));
            box.grow(spheres[i].center + Vec3(spheres[i].radius));
        } else {
            const Parallelogram& s = squares[i - spheres.size()];
            for (double u : {0.0, 1.0})
                for (double v : {0.0, 1.0}) box.grow(s.pointAt(u, v));
        }
        return box;
    }
};

// The flat loop, as Scene::intersect does it: every primitive, keeping the nearest.
int flatNearest(const Primitives& primitives, const Ray& ray, double& nearest)
{
    int found = -1;
    for (std::size_t i = 0; i < primitives.size(); ++i) {
        const double t = primitives.intersect(i, ray, nearest);
        if (t < nearest) nearest = t, found = int(i);
    }
    return found;
}

class Bvh {
public:
    explicit Bvh(const Primitives& primitives) : primitives_(primitives)
    {
        order_.resize(primitives.size());
        for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = int(i);
        boxes_.reserve(order_.size());
        for (std::size_t i = 0; i < order_.size(); ++i) boxes_.push_back(primitives.bounds(i));
        nodes_.reserve(2 * order_.size());
        nodes_.emplace_back();
        build(0, 0, int(order_.size()));
    }

    int nearest(const Ray& ray, double& nearest) const
    {
        const Vec3 inverse = 1.0 / ray.direction;  // +-infinity for axis-parallel rays: the slab test copes
        int found = -1;
        int stack[64], top = 0;
        stack[top++] = 0;
        while (top > 0) {
            const Node& node = nodes_[stack[--top]];
            if (node.box.enter(ray.origin, inverse, nearest) == Sphere::kNoHit) continue;
            if (node.count > 0) {
                for (int k = node.first; k < node.first + node.count; ++k) {
                    const double t = primitives_.intersect(order_[k], ray, nearest);
                    if (t < nearest) nearest = t, found = order_[k];
                }
                continue;
            }
            // Near child last on the stack, so it is visited first.
            const int a = node.first, b = node.first + 1;
            const double ta = nodes_[a].box.enter(ray.origin, inverse, nearest);
            const double tb = nodes_[b].box.enter(ray.origin, inverse, nearest);
            if (ta <= tb) {
                if (tb != Sphere::kNoHit) stack[top++] = b;
                if (ta != Sphere::kNoHit) stack[top++] = a;
            } else {
                if (ta != Sphere::kNoHit) stack[top++] = a;
                stack[top++] = b;
            }
        }
        return found;
    }

private:
    struct Node {
        Box box;
        int first = 0;  // leaf: first index into order_; inner: index of the left child
        int count = 0;  // primitives in a leaf, 0 for an inner node
    };

    static double area(const Box& b)
    {
        const Vec3 e = glm::max(b.hi - b.lo, Vec3(0.0));
        return 2.0 * (e.x * e.y + e.y * e.z + e.z * e.x);
    }

    // Fills the node at `index` with the primitives order_[begin, end), split where the
    // surface area heuristic (12 bins per axis) says; children are allocated next to each
    // other (left at first, right at first + 1).
    void build(int index, int begin, int end)
    {
        Box box, centroids;
        for (int k = begin; k < end; ++k) box.grow(boxes_[order_[k]]), centroids.grow(boxes_[order_[k]].center());
        nodes_[index].box = box;
        const int count = end - begin;
        constexpr int kBins = 12;
        double bestCost = count;  // a leaf: one test per primitive (a box test costs about one)
        int bestAxis = -1;
        double bestSplit = 0.0;
        for (int axis = 0; axis < 3 && count > 2; ++axis) {
            const double lo = centroids.lo[axis], width = centroids.hi[axis] - lo;
            if (!(width > 0.0)) continue;
            Box bins[kBins];
            int binCounts[kBins] = {};
            for (int k = begin; k < end; ++k) {
                const int bin = std::min(kBins - 1, int(kBins * (boxes_[order_[k]].center()[axis] - lo) / width));
                bins[bin].grow(boxes_[order_[k]]), ++binCounts[bin];
            }
            for (int split = 1; split < kBins; ++split) {
                Box left, right;
                int nLeft = 0, nRight = 0;
                for (int i = 0; i < split; ++i)
                    if (binCounts[i]) left.grow(bins[i]), nLeft += binCounts[i];
                for (int i = split; i < kBins; ++i)
                    if (binCounts[i]) right.grow(bins[i]), nRight += binCounts[i];
                if (nLeft == 0 || nRight == 0) continue;
                const double cost = 1.0 + (area(left) * nLeft + area(right) * nRight) / area(box);
                if (cost < bestCost) bestCost = cost, bestAxis = axis, bestSplit = lo + width * split / kBins;
            }
        }
        if (bestAxis < 0) {
            nodes_[index].first = begin, nodes_[index].count = count;
            return;
        }
        const int middle = int(std::partition(order_.begin() + begin, order_.begin() + end,
                                              [&](int p) { return boxes_[p].center()[bestAxis] < bestSplit; }) -
                               order_.begin());
        const int left = int(nodes_.size());
        nodes_.emplace_back(), nodes_.emplace_back();
        nodes_[index].first = left, nodes_[index].count = 0;
        build(left, begin, middle);
        build(left + 1, middle, end);
    }

    const Primitives& primitives_;
    std::vector<int> order_;
    std::vector<Box> boxes_;
    std::vector<Node> nodes_;
};

Vec3 randomUnit(RandomStream& random)
{
    const double z = 2.0 * random.nextDouble() - 1.0, phi = 2.0 * kPi * random.nextDouble();
    const double s = std::sqrt(std::max(0.0, 1.0 - z * z));
    return Vec3(s * std::cos(phi), s * std::sin(phi), z);
}

// N spheres of radius 0.3 / N^(1/3) (they fill ~10% of the cube whatever N is) in the
// cube [-0.9, 0.9]^3; for "room", inside the walls of [-1, 1]^3 and a light under the ceiling.
Primitives makeScene(int n, bool room, std::uint64_t seed)
{
    RandomStream random(seed, 5, 6);
    Primitives p;
    const double radius = 0.3 / std::cbrt(double(n));
    for (int i = 0; i < n; ++i) {
        const Vec3 c(random.nextDouble(), random.nextDouble(), random.nextDouble());
        p.spheres.push_back(Sphere{(c * 2.0 - 1.0) * (0.9 - radius), radius});
    }
    if (room) {
        const Vec3 x(2, 0, 0), y(0, 2, 0), z(0, 0, 2);
        p.squares = {Parallelogram(Vec3(-1, -1, -1), x, z, Vec3(0, 1, 0)),
                     Parallelogram(Vec3(-1, 1, -1), x, z, Vec3(0, -1, 0)),
                     Parallelogram(Vec3(-1, -1, -1), x, y, Vec3(0, 0, 1)),
                     Parallelogram(Vec3(-1, -1, 1), x, y, Vec3(0, 0, -1)),
                     Parallelogram(Vec3(-1, -1, -1), y, z, Vec3(1, 0, 0)),
                     Parallelogram(Vec3(1, -1, -1), y, z, Vec3(-1, 0, 0)),
                     Parallelogram(Vec3(-0.25, 0.98, -0.25), Vec3(0.5, 0, 0), Vec3(0, 0, 0.5), Vec3(0, -1, 0))};
    }
    return p;
}

// Rays like a path tracer's: from a point inside the room (room) or on a sphere around
// the cube (spheres), towards a random point of the cube.
std::vector<Ray> makeRays(bool room, int count, std::uint64_t seed)
{
    RandomStream random(seed, 7, 8);
    std::vector<Ray> rays;
    for (int i = 0; i < count; ++i) {
        const Vec3 origin =
            room ? 0.95 * Vec3(2 * random.nextDouble() - 1, 2 * random.nextDouble() - 1, 2 * random.nextDouble() - 1)
                 : 3.0 * randomUnit(random);
        const Vec3 target(2 * random.nextDouble() - 1, 2 * random.nextDouble() - 1, 2 * random.nextDouble() - 1);
        rays.push_back(Ray{origin, glm::normalize(target - origin)});
    }
    return rays;
}

// CPU seconds of this (single) thread: on a shared machine wall time includes the time
// other processes hold the core, CPU time does not.
template <typename F>
double secondsOf(F&& f)
{
    timespec start{}, end{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &start);
    f();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &end);
    return double(end.tv_sec - start.tv_sec) + 1e-9 * double(end.tv_nsec - start.tv_nsec);
}

// The machine, for the notes the numbers go into: the CPU model /proc/cpuinfo names (Linux)
// and the number of logical CPUs.
std::string machineName()
{
    std::ifstream cpuinfo("/proc/cpuinfo");
    std::string line, model = "unknown CPU";
    while (std::getline(cpuinfo, line))
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            model = line.substr(line.find(':') + 2);
            break;
        }
    std::replace(model.begin(), model.end(), ',', ' ');  // it goes into a CSV column
    return model + " (" + std::to_string(std::thread::hardware_concurrency()) + " logical CPUs)";
}

}  // namespace

int main(int argc, char** argv)
{
    std::string csvPath;
    bool quick = false;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--csv" && i + 1 < argc)
            csvPath = argv[++i];
        else if (a == "--quick")
            quick = true;
        else {
            std::cerr << "usage: bvh-benchmark [--csv FILE] [--quick]\n";
            return 2;
        }
    }
    std::vector<int> counts = {1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 10000};
    if (quick) counts = {1, 8, 64, 512};
    std::ofstream csv;
    if (!csvPath.empty()) {
        csv.open(csvPath);
        csv << "series,primitives,spheres,flat_ns_per_ray,bvh_ns_per_ray,flat_over_bvh,bvh_build_ms,machine\n";
    }
    const std::string machine = machineName();
    std::printf("machine: %s\n", machine.c_str());
    std::printf("closest-hit queries, 1 thread, CPU time, median of 5 alternating rounds\n");
    std::printf("%-8s %9s %14s %14s %10s\n", "series", "spheres", "flat ns/ray", "BVH ns/ray", "flat/BVH");
    for (const bool room : {false, true}) {
        const char* series = room ? "room" : "spheres";
        int crossing = -1;
        for (const int n : counts) {
            const Primitives primitives = makeScene(n, room, 11 + n);
            std::unique_ptr<Bvh> bvh;
            const double buildSeconds = secondsOf([&] { bvh = std::make_unique<Bvh>(primitives); });
            // Enough rays for ~20 ms of the flat loop per round.
            const int rayCount = std::clamp(int(4e6 / (primitives.size() + 4)), 2000, 400000);
            const std::vector<Ray> rays = makeRays(room, rayCount, 97 + n);
            std::vector<double> flat, tree;
            long long mismatches = 0;
            for (int round = 0; round < 5; ++round) {
                std::vector<int> flatHits(rays.size()), treeHits(rays.size());
                flat.push_back(secondsOf([&] {
                    for (std::size_t i = 0; i < rays.size(); ++i) {
                        double t = Sphere::kNoHit;
                        flatHits[i] = flatNearest(primitives, rays[i], t);
                    }
                }));
                tree.push_back(secondsOf([&] {
                    for (std::size_t i = 0; i < rays.size(); ++i) {
                        double t = Sphere::kNoHit;
                        treeHits[i] = bvh->nearest(rays[i], t);
                    }
                }));
                for (std::size_t i = 0; i < rays.size(); ++i) mismatches += flatHits[i] != treeHits[i];
            }
            std::sort(flat.begin(), flat.end());
            std::sort(tree.begin(), tree.end());
            const double flatNs = flat[2] / rays.size() * 1e9, treeNs = tree[2] / rays.size() * 1e9;
            if (mismatches > 0) {
                std::cerr << "bvh-benchmark: the BVH and the flat loop disagree on " << mismatches << " rays ("
                          << series << ", " << n << " spheres)\n";
                return 1;
            }
            crossing = treeNs < flatNs ? (crossing < 0 ? n : crossing) : -1;  // from here on, faster
            std::printf("%-8s %9d %14.1f %14.1f %10.2f\n", series, n, flatNs, treeNs, flatNs / treeNs);
            if (csv)
                csv << series << ',' << primitives.size() << ',' << n << ',' << flatNs << ',' << treeNs << ','
                    << flatNs / treeNs << ',' << buildSeconds * 1e3 << ',' << machine << '\n';
        }
        std::printf("  %s: the BVH is faster from %d spheres on (-1: not within the counts)\n", series, crossing);
    }
    return 0;
}
