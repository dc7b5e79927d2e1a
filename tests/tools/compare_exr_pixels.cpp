// compare_exr_pixels A.exr B.exr: are two caustic images bit-identical in their pixels?
//
// Compares every channel (R, G, B and the variances) value by value, bit for bit, and
// ignores the header, which records timings and the solution's name. Exit status: 0 when
// identical, 1 when not (the first differences are printed), 2 when a file cannot be read.
#include "image_io.h"

#include <cstdio>
#include <cstring>
#include <exception>

using namespace caustic;

namespace {

bool sameBits(float a, float b)
{
    return std::memcmp(&a, &b, sizeof a) == 0;
}

int compare(const ChannelImage& a, const ChannelImage& b, const char* nameA, const char* nameB)
{
    if (a.width != b.width || a.height != b.height) {
        std::printf("different sizes: %s is %dx%d, %s is %dx%d\n", nameA, a.width, a.height, nameB, b.width, b.height);
        return 1;
    }
    long long differences = 0;
    for (const auto& [channel, values] : a.channels) {
        const auto other = b.channels.find(channel);
        if (other == b.channels.end()) {
            std::printf("channel %s is in %s only\n", channel.c_str(), nameA);
            ++differences;
            continue;
        }
        for (std::size_t i = 0; i < values.size(); ++i) {
            if (sameBits(values[i], other->second[i])) continue;
            if (differences++ < 10)
                std::printf("%s at pixel (%zu, %zu): %.9g vs %.9g\n", channel.c_str(), i % std::size_t(a.width),
                            i / std::size_t(a.width), double(values[i]), double(other->second[i]));
        }
    }
    for (const auto& [channel, values] : b.channels)
        if (!a.channels.count(channel)) {
            std::printf("channel %s is in %s only\n", channel.c_str(), nameB);
            ++differences;
        }
    if (differences == 0) {
        std::printf("identical: %dx%d, %zu channels\n", a.width, a.height, a.channels.size());
        return 0;
    }
    std::printf("%lld values differ\n", differences);
    return 1;
}

}  // namespace

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::fprintf(stderr, "usage: compare_exr_pixels A.exr B.exr\n");
        return 2;
    }
    try {
        return compare(readExr(argv[1]), readExr(argv[2]), argv[1], argv[2]);
    } catch (const std::exception& error) {
        std::fprintf(stderr, "compare_exr_pixels: %s\n", error.what());
        return 2;
    }
}
