// The trace programs' command line.
#pragma once

#include <cstdint>
#include <optional>
#include <string>

namespace caustic {

// Limits that keep every size, index and count in range (see cli_options.cpp).
inline constexpr int kMaxImageSide = 65536;  // pixels; 16-pixel tiles, indices and EXR stay in int
inline constexpr int kMaxThreads = 1024;  // more is a typo; the image is the same for any number

struct CommandLine {
    std::string infoPath;  // --info FILE.exr: print that image's header instead of rendering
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
    std::string view = "render";  // --method photon's debug views (photon_integrator.h)
};

// Parses argv. Returns nothing and sets exitCode when the program should stop (after
// --help: 0; on a usage error: 2, with the message on stderr). The exit codes of the trace
// programs are listed in --help (kExitCodeHelp).
std::optional<CommandLine> parseCommandLine(int argc, const char* const argv[], const std::string& programName,
                                            int& exitCode);

// What each exit status of a trace program means; --help prints it.
extern const char* const kExitCodeHelp;

}  // namespace caustic
