#include "photon_integrator.h"

#include "lights.h"
#include "random.h"

#include "material.h"

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace caustic {

namespace {

constexpr long long kPhotonsPerChunk = 4096;

// The lights photons are emitted from; each is chosen with probability 1 / count.
struct EmitterList {
    std::vector<const AreaLight*> areaLights;
    std::vector<const PointLight*> pointLights;
    std::size_t count() const { return areaLights.size() + pointLights.size(); }

    EmittedPhoton emit(std::size_t i) const
    {
        return i < areaLights.size() ? emitPhoton(*areaLights[i]) : emitPhoton(*pointLights[i - areaLights.size()]);
    }
};

EmitterList findEmitters(const Scene& scene)
{
    EmitterList emitters;
    for (const auto& light : scene.lights()) {
        if (const auto* area = dynamic_cast<const AreaLight*>(light.get())) {
            emitters.areaLights.push_back(area);
        } else if (const auto* point = dynamic_cast<const PointLight*>(light.get())) {
            // A photon carries power; only the physical 1/d^2 falloff has a power to carry.
            if (point->constantAttenuation != 0.0 || point->linearAttenuation != 0.0 ||
                point->quadraticAttenuation != 1.0)
                throw std::runtime_error(scene.file() +
                                         ": photon mapping needs physical point lights (constant and linear "
                                         "attenuation 0, quadratic 1); remove the attenuation coefficients or use "
                                         "--method path");
            emitters.pointLights.push_back(point);
        } else {
            throw std::runtime_error("photon mapping cannot emit photons from this kind of light");
        }
    }
    return emitters;
}

// What a traced photon leaves behind: the student's global or caustic map, or (for
// --view emitted-photons) just the first surface it meets, traced by the framework.
enum class PhotonStore { Global, Caustic, FirstLanding };

void storeFirstLanding(const Scene& scene, const EmittedPhoton& photon, std::vector<Photon>& out)
{
    Hit hit;
    if (scene.intersect(photon.ray, hit)) out.push_back(makePhoton(photon.ray, hit, photon.flux));
}

std::vector<Photon> tracePhotonsInto(const Scene& scene, long long count, PhotonStore store, std::uint64_t seed,
                                     std::uint64_t stream, int threads)
{
    const EmitterList emitters = findEmitters(scene);
    if (emitters.count() == 0 || count <= 0) return {};
    const long long chunks = (count + kPhotonsPerChunk - 1) / kPhotonsPerChunk;
    std::vector<std::vector<Photon>> stored(static_cast<std::size_t>(chunks));
    std::atomic<long long> nextChunk{0};
    const double fluxScale = double(emitters.count()) / double(count);

    auto worker = [&]() {
        for (long long chunk = nextChunk++; chunk < chunks; chunk = nextChunk++) {
            std::vector<Photon>& out = stored[std::size_t(chunk)];
            const long long end = std::min(count, (chunk + 1) * kPhotonsPerChunk);
            for (long long i = chunk * kPhotonsPerChunk; i < end; ++i) {
                RandomStream random = makeStream(seed, StreamDomain::Photon, stream, std::uint64_t(i));
                ScopedRandomStream installed(random);
                const std::size_t light =
                    std::min(emitters.count() - 1, std::size_t(random.nextDouble() * double(emitters.count())));
                EmittedPhoton photon = emitters.emit(light);
                photon.flux *= fluxScale;
                if (store == PhotonStore::Caustic)
                    traceCausticPhoton(scene, photon, out);
                else if (store == PhotonStore::Global)
                    traceGlobalPhoton(scene, photon, out);
                else
                    storeFirstLanding(scene, photon, out);
            }
        }
    };
    std::vector<std::jthread> workers;
    for (int t = 1; t < std::max(1, threads); ++t) workers.emplace_back(worker);
    worker();
    workers.clear();

    std::size_t total = 0;
    for (const auto& chunk : stored) total += chunk.size();
    std::vector<Photon> photons;
    photons.reserve(total);
    for (const auto& chunk : stored) photons.insert(photons.end(), chunk.begin(), chunk.end());
    return photons;
}

}  // namespace

std::vector<Photon> tracePhotons(const Scene& scene, long long count, bool causticMap, std::uint64_t seed,
                                 std::uint64_t stream, int threads)
{
    return tracePhotonsInto(scene, count, causticMap ? PhotonStore::Caustic : PhotonStore::Global, seed, stream,
                            threads);
}

PrecomputedRadiance precomputeGlobalRadiance(const PhotonMap& globalMap, int stride, int threads,
                                             const PhotonLookup& lookup)
{
    // The radiance at the points (every stride-th global photon) is estimated from the other
    // photons, not from the whole map: a gathering ray reads the point nearest to where it
    // ends, which favours points with few photons around them, and a point's own photon
    // would count itself. Both bias the mean (-2% and +2% at k = 50, not cancelling at other
    // k); from photons independent of the points, the lookup keeps the estimate's mean
    // (handouts/derivations.md (g)).
    PhotonMap others;
    others.build(photonsBetweenPoints(globalMap, stride));
    PrecomputedRadiance radiance;
    radiance.build(globalMap, stride, threads, [&](const Photon& photon) {
        Hit hit;
        hit.position = photon.position;
        hit.normal = photon.normal;  // already on the side the photon arrived from
        hit.frontFace = true;
        hit.material = photon.material;
        return estimateReflectedRadiance(others, hit, photon.material->kd, lookup);
    });
    return radiance;
}

PhotonIntegrator::PhotonIntegrator(const Scene& scene, const PhotonSettings& settings)
    : scene_(scene), settings_(settings), tracer_(scene)
{
    findEmitters(scene);  // reports unsupported lights before any work is done
    if (settings.precomputeStride < 2)
        throw std::invalid_argument(
            "PhotonSettings::precomputeStride must be 2 or more: the radiance at the points "
            "is estimated from the photons between them");
}

void PhotonIntegrator::beginPass(int pass, int threads)
{
    const auto start = std::chrono::steady_clock::now();
    const PhotonView view = settings_.view;
    // A debug view builds only what it shows, so that it needs only the tasks it shows.
    const bool global = view == PhotonView::Render || view == PhotonView::GlobalPhotons ||
                        view == PhotonView::RadianceEstimate || view == PhotonView::Gather;
    const bool caustic =
        view == PhotonView::Render || view == PhotonView::CausticPhotons || view == PhotonView::Caustics;
    // Two streams per pass, one per map: the maps of a pass are independent of each other
    // and of every other pass.
    if (global)
        globalMap_.build(
            tracePhotons(scene_, settings_.globalPhotons, false, settings_.seed, 2 * std::uint64_t(pass), threads));
    if (view == PhotonView::EmittedPhotons)
        globalMap_.build(tracePhotonsInto(scene_, settings_.globalPhotons, PhotonStore::FirstLanding, settings_.seed,
                                          2 * std::uint64_t(pass), threads));
    if (caustic)
        causticMap_.build(
            tracePhotons(scene_, settings_.causticPhotons, true, settings_.seed, 2 * std::uint64_t(pass) + 1, threads));
    if (view == PhotonView::Render || view == PhotonView::Gather)
        globalRadiance_ = precomputeGlobalRadiance(globalMap_, settings_.precomputeStride, threads, settings_.lookup);
    photonSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Radiance PhotonIntegrator::cameraRadiance(const Ray& cameraRay) const
{
    const PhotonContext context{tracer_,         globalMap_,       causticMap_,
                                globalRadiance_, settings_.lookup, settings_.gatherRays};
    if (settings_.view != PhotonView::Render) return viewRadiance(context, cameraRay);
    return photonMappedRadiance(context, cameraRay, PathState{});
}

namespace {

// The dots of the photon views have this angular radius seen from the camera: about a
// pixel across at 256 x 256 with a 40 degree field of view.
constexpr double kDotAngle = 0.0015;

double largestChannel(const Radiance& value)
{
    return std::max({value.x, value.y, value.z});
}

// The photon views: a dim picture of the surface (a tenth of its reflectance, shaded by the
// cosine to the eye; a light's front face at half brightness), with a dot in the colour of
// the nearest photon of `map` on this side of the surface where one lies within the dot.
Radiance photonDots(const PhotonMap& map, const Ray& ray, const Hit& hit)
{
    const Material& material = *hit.material;
    const Vec3 normal = hit.facingNormal();
    Radiance radiance = 0.1 * std::abs(glm::dot(normal, ray.direction)) * (material.kd + material.kr + material.kt);
    if (hit.frontFace && largestChannel(material.ke) > 0.0) radiance += 0.5 * material.ke / largestChannel(material.ke);
    const NearbyPhotons nearby = map.nearest(hit.position, 1, kDotAngle * hit.t);
    if (!nearby.photons.empty() && glm::dot(nearby.photons[0]->normal, normal) > 0.9) {
        const Radiance& flux = nearby.photons[0]->flux;
        if (largestChannel(flux) > 0.0) radiance = flux / largestChannel(flux);
    }
    return radiance;
}

}  // namespace

Radiance PhotonIntegrator::viewRadiance(const PhotonContext& context, const Ray& cameraRay) const
{
    Hit hit;
    if (!scene_.intersect(cameraRay, hit)) return Radiance(0.0);
    const Material& material = *hit.material;
    const bool diffuse = material.diffuseProbability > 0.0;
    const Radiance emission = hit.frontFace ? material.ke : Radiance(0.0);
    switch (settings_.view) {
        case PhotonView::EmittedPhotons:
        case PhotonView::GlobalPhotons:
            return photonDots(globalMap_, cameraRay, hit);
        case PhotonView::CausticPhotons:
            return photonDots(causticMap_, cameraRay, hit);
        case PhotonView::RadianceEstimate:
            return emission + (diffuse ? estimateReflectedRadiance(globalMap_, hit, material.kd, settings_.lookup)
                                       : Radiance(0.0));
        case PhotonView::Direct:
            return emission + (diffuse ? material.directLighting(tracer_, hit) : Radiance(0.0));
        case PhotonView::Caustics:
            return diffuse ? estimateReflectedRadiance(causticMap_, hit, material.kd, settings_.lookup) : Radiance(0.0);
        case PhotonView::Gather:
            return diffuse ? finalGather(context, hit, material.kd) : Radiance(0.0);
        case PhotonView::Render:
            break;
    }
    return photonMappedRadiance(context, cameraRay, PathState{});
}

std::map<std::string, double> PhotonIntegrator::parameters() const
{
    std::map<std::string, double> parameters = {{"globalPhotons", double(settings_.globalPhotons)},
                                                {"causticPhotons", double(settings_.causticPhotons)},
                                                {"nearestPhotons", double(settings_.lookup.nearestPhotons)},
                                                {"maxRadius", settings_.lookup.maxRadius},
                                                {"gatherRays", double(settings_.gatherRays)},
                                                {"storedGlobalPhotonsLastPass", double(globalMap_.size())},
                                                {"storedCausticPhotonsLastPass", double(causticMap_.size())},
                                                {"photonSeconds", photonSeconds_}};
    // A debug view is not an image to grade: its header says which view it is (the number
    // of the PhotonView, 1 = emitted-photons, ...); the image itself has no such entry.
    if (settings_.view != PhotonView::Render) parameters["debugView"] = double(int(settings_.view));
    return parameters;
}

namespace {
constexpr std::pair<PhotonView, const char*> kViewNames[] = {
    {PhotonView::Render, "render"},
    {PhotonView::EmittedPhotons, "emitted-photons"},
    {PhotonView::GlobalPhotons, "global-photons"},
    {PhotonView::CausticPhotons, "caustic-photons"},
    {PhotonView::RadianceEstimate, "radiance-estimate"},
    {PhotonView::Direct, "direct"},
    {PhotonView::Caustics, "caustics"},
    {PhotonView::Gather, "gather"},
};
}  // namespace

const char* photonViewName(PhotonView view)
{
    for (const auto& [value, name] : kViewNames)
        if (value == view) return name;
    return "unknown";
}

PhotonView photonViewNamed(const std::string& name)
{
    std::string names;
    for (const auto& [value, known] : kViewNames) {
        if (name == known) return value;
        names += std::string(names.empty() ? "" : " | ") + known;
    }
    throw std::invalid_argument("--view " + name + " is not a view; the views are " + names);
}

}  // namespace caustic
