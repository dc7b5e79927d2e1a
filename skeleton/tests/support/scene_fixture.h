// Builds scenes from inline .ray text for tests, and runs camera-sample-like loops with a
// proper random stream installed.
#pragma once

#include "random.h"
#include "scene.h"
#include "scene_parser.h"

#include <memory>
#include <string>

namespace caustic::testing {

inline std::unique_ptr<Scene> sceneFromText(const std::string& text)
{
    return Scene::build(parseSceneText(text, "<test scene>"));
}

// Calls f() `count` times, each call with its own stream (seed, i), as the render loop does.
template <typename F>
void forEachSample(std::uint64_t seed, long long count, F&& f)
{
    for (long long i = 0; i < count; ++i) {
        RandomStream stream = makeStream(seed, StreamDomain::Test, 0, static_cast<std::uint64_t>(i));
        ScopedRandomStream installed(stream);
        f(i);
    }
}

// The seed of a statistical test: CAUSTIC_TEST_SEED from the environment, default 1, so
// that the false-failure rate of a test can be measured by running it with many seeds.
inline std::uint64_t testSeed()
{
    const char* value = std::getenv("CAUSTIC_TEST_SEED");
    return value ? std::strtoull(value, nullptr, 10) : 1;
}

}  // namespace caustic::testing
