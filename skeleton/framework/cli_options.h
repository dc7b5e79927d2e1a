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
    int spp = 64;            // camera samples per pixel (path: each one an independent estimate)
    std::optional<int> passes;  // independent passes (photon mapping's unit of independence)
    std::uint64_t seed = 1;
    int threads = 0;         // 0: all cores
    std::optional<int> width, height;
    bool quiet = false;

    // Photon mapping (used by --method photon).
    long long globalPhotons = 100000;
    long long causticPhotons = 100000;
    int nearestPhotons = 100;        // k of the k-nearest-neighbour density estimate
    double maxRadius = 0.1;          // metres: the search never looks further
    int gatherRays = 16;             // final-gathering rays per first diffuse hit
};

// Parses argv. Returns nothing and sets exitCode when the program should stop (after
// --help: 0; on a usage error: 2, with the message on stderr).
std::optional<CommandLine> parseCommandLine(int argc, const char* const argv[], const std::string& programName,
                                            int& exitCode);

}  // namespace caustic
