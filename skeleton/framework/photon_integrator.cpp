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

}  // namespace

std::vector<Photon> tracePhotons(const Scene& scene, long long count, bool causticMap, std::uint64_t seed,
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
                if (causticMap)
                    traceCausticPhoton(scene, photon, out);
                else
                    traceGlobalPhoton(scene, photon, out);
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
    // Two streams per pass, one per map: the maps of a pass are independent of each other
    // and of every other pass.
    globalMap_.build(
        tracePhotons(scene_, settings_.globalPhotons, false, settings_.seed, 2 * std::uint64_t(pass), threads));
    causticMap_.build(
        tracePhotons(scene_, settings_.causticPhotons, true, settings_.seed, 2 * std::uint64_t(pass) + 1, threads));
    globalRadiance_ = precomputeGlobalRadiance(globalMap_, settings_.precomputeStride, threads, settings_.lookup);
    photonSeconds_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Radiance PhotonIntegrator::cameraRadiance(const Ray& cameraRay) const
{
    const PhotonContext context{tracer_,         globalMap_,       causticMap_,
                                globalRadiance_, settings_.lookup, settings_.gatherRays};
    return photonMappedRadiance(context, cameraRay, PathState{});
}

std::map<std::string, double> PhotonIntegrator::parameters() const
{
    return {{"globalPhotons", double(settings_.globalPhotons)},
            {"causticPhotons", double(settings_.causticPhotons)},
            {"nearestPhotons", double(settings_.lookup.nearestPhotons)},
            {"maxRadius", settings_.lookup.maxRadius},
            {"gatherRays", double(settings_.gatherRays)},
            {"storedGlobalPhotonsLastPass", double(globalMap_.size())},
            {"storedCausticPhotonsLastPass", double(causticMap_.size())},
            {"photonSeconds", photonSeconds_}};
}

}  // namespace caustic
