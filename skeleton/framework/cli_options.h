// The trace programs' command line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace caustic {

struct CommandLine {
    std::string scenePath;
    std::string outputPath;  // .exr; the PNG preview goes beside it
    std::string method = "path";
    std::optional<int> spp;  // camera samples per pixel, per pass (default: path 64, photon 4)
    std::optional<int> passes;  // independent passes (photon mapping's unit of independence)
    std::uint64_t seed = 1;
    int threads = 0;  // 0: all cores
    std::optional<int> width, height;
    bool quiet = false;

    // Photon mapping (used by --method photon).
    // Defaults chosen on cornell-spheres for the least time to relMSE 0.01 (handouts/performance.md).
    long long globalPhotons = 25000;
    long long causticPhotons = 200000;
    int nearestPhotons = 50;  // k of the k-nearest-neighbour density estimate
    double maxRadius = 0.1;  // metres: the search never looks further
    int gatherRays = 4;  // final-gathering rays per first diffuse hit
};

// Parses argv. Returns nothing and sets exitCode when the program should stop (after
// --help: 0; on a usage error: 2, with the message on stderr).
std::optional<CommandLine> parseCommandLine(int argc, const char* const argv[], const std::string& programName,
                                            int& exitCode);

}  // namespace caustic
