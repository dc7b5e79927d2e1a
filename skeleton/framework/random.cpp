#include "random.h"

#include <cstdio>
#include <cstdlib>

namespace caustic {

namespace {

// SplitMix64's finaliser: a bijective mix, so distinct keys give distinct states.
std::uint64_t mix64(std::uint64_t x)
{
    x += 0x9e3779b97f4a7c15ULL;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
    return x ^ (x >> 31);
}

thread_local RandomStream* currentStream = nullptr;

}  // namespace

RandomStream::RandomStream(std::uint64_t key0, std::uint64_t key1, std::uint64_t key2)
{
    const std::uint64_t h0 = mix64(key0);
    const std::uint64_t h1 = mix64(h0 ^ key1);
    const std::uint64_t h2 = mix64(h1 ^ key2);
    // PCG's seeding procedure: the increment must be odd; advance once after adding.
    increment_ = (mix64(h2 ^ 0x5851f42d4c957f2dULL) << 1u) | 1u;
    state_ = 0;
    nextUint32();
    state_ += h2;
    nextUint32();
}

ScopedRandomStream::ScopedRandomStream(RandomStream& stream) : previous_(currentStream)
{
    currentStream = &stream;
}

ScopedRandomStream::~ScopedRandomStream()
{
    currentStream = previous_;
}

double uniform01()
{
    if (currentStream == nullptr) {
        std::fputs(
            "caustic: uniform01() called with no random stream installed "
            "(framework bug: wrap the call in a ScopedRandomStream)\n",
            stderr);
        std::abort();
    }
    return currentStream->nextDouble();
}

RandomStream makeStream(std::uint64_t seed, StreamDomain domain, std::uint64_t index0, std::uint64_t index1)
{
    return RandomStream(seed ^ (static_cast<std::uint64_t>(domain) << 56), index0, index1);
}

}  // namespace caustic
