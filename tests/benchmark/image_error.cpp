// image-error TEST.exr REFERENCE.exr: prints the relative mean squared error of TEST
// against REFERENCE, mean over pixels and channels of (x - ref)^2 / (ref^2 + 0.01), and
// each image's header numbers. The error measure of the speed-accuracy benchmarks.
#include "image_io.h"

#include <cstdio>
#include <iostream>

using namespace caustic;

int main(int argc, char** argv)
{
    if (argc != 3) {
        std::cerr << "usage: image-error TEST.exr REFERENCE.exr\n";
        return 2;
    }
    try {
        const ChannelImage test = readExr(argv[1]), reference = readExr(argv[2]);
        if (test.width != reference.width || test.height != reference.height) {
            std::cerr << "image-error: " << argv[1] << " is " << test.width << "x" << test.height << " but " << argv[2]
                      << " is " << reference.width << "x" << reference.height << "\n";
            return 2;
        }
        double sum = 0.0;
        long long n = 0;
        for (const char* name : {"R", "G", "B"}) {
            const auto& x = test.channel(name, argv[1]);
            const auto& r = reference.channel(name, argv[2]);
            for (std::size_t i = 0; i < x.size(); ++i, ++n) {
                const double d = double(x[i]) - r[i];
                sum += d * d / (double(r[i]) * r[i] + 0.01);
            }
        }
        std::printf("relMSE %.6g\n", sum / n);
        for (const auto& [name, value] : test.metadata.numbers) std::printf("  %s %g\n", name.c_str(), value);
    } catch (const std::exception& error) {
        std::cerr << "image-error: " << error.what() << '\n';
        return 2;
    }
    return 0;
}
