// Random numbers that make every render reproducible, whatever the thread count.
//
// Each camera sample (seed, pixel, sample index) and each photon (seed, pass, photon
// index) owns a private stream: its state is a hash of those numbers, so the value a
// sample draws never depends on which thread ran it or what ran before. Student code
// simply calls uniform01(); the framework installs the right stream before it calls
// into student code.
#pragma once

#include <cstdint>

namespace caustic {

// PCG32 (O'Neill 2014, "PCG: A Family of Simple Fast Space-Efficient Statistically Good
// Algorithms for Random Number Generation"): 64-bit state, 32-bit output. Small enough to
// create one per sample; Boost.Random and <random> offer no counter-seeded generator this
// cheap to set up (std::mt19937 has 2.5 KB of state to seed per sample).
class RandomStream {
public:
    RandomStream() = default;
    // A stream identified by up to three integers; different keys give unrelated streams.
    RandomStream(std::uint64_t key0, std::uint64_t key1, std::uint64_t key2);

    std::uint32_t nextUint32()
    {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ULL + increment_;
        const auto xorShifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rotation = static_cast<std::uint32_t>(old >> 59u);
        return (xorShifted >> rotation) | (xorShifted << ((32u - rotation) & 31u));
    }

    // Uniform in [0, 1) on a grid of 2^-32: never exactly 1, and one PCG step per number
    // (finer than any pixel, light or direction a renderer resolves).
    double nextDouble() { return static_cast<double>(nextUint32()) * (1.0 / 4294967296.0); }

private:
    std::uint64_t state_ = 0x853c49e6748fea9bULL;
    std::uint64_t increment_ = 0xda3e39cb94b95bdbULL;
};

// Domains keep the streams of different uses apart even for equal indices.
enum class StreamDomain : std::uint64_t { CameraSample = 1, Photon = 2, Test = 3 };

// Installs `stream` as this thread's current stream for the lifetime of the guard.
class ScopedRandomStream {
public:
    explicit ScopedRandomStream(RandomStream& stream);
    ~ScopedRandomStream();
    ScopedRandomStream(const ScopedRandomStream&) = delete;
    ScopedRandomStream& operator=(const ScopedRandomStream&) = delete;

private:
    RandomStream* previous_;
};

// A uniform number in [0, 1) from this thread's current stream. This is the only random
// source student code needs. Calling it with no stream installed is a framework bug and
// aborts with a message.
double uniform01();

// Makes a stream key from a domain and two indices (e.g. pixel and sample).
RandomStream makeStream(std::uint64_t seed, StreamDomain domain, std::uint64_t index0, std::uint64_t index1);

}  // namespace caustic
