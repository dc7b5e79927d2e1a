#include "cli_options.h"

#include <boost/program_options.hpp>

#include <iostream>

namespace caustic {

namespace po = boost::program_options;

std::optional<CommandLine> parseCommandLine(int argc, const char* const argv[], const std::string& programName,
                                            int& exitCode)
{
    CommandLine line;
    int width = 0, height = 0, passes = 0, spp = 0;
    po::options_description visible("Options");
    visible.add_options()("help,h", "show this help")("output,o", po::value(&line.outputPath)->required(),
                                                      "output OpenEXR file (a PNG preview is written beside it)")(
        "method,m", po::value(&line.method)->default_value(line.method),
        "light transport: path | photon | path-no-nee (no light sampling)")(
        "spp,s", po::value(&spp), "camera samples per pixel, per pass (default: path 64, photon 4)")(
        "passes,p", po::value(&passes), "independent passes (photon: default 8; path: default 1)")(
        "seed", po::value(&line.seed)->default_value(line.seed), "random seed; the same seed gives the same image")(
        "threads,t", po::value(&line.threads)->default_value(0), "worker threads (0: all cores)")(
        "width,W", po::value(&width), "image width in pixels (default 256)")(
        "height,H", po::value(&height), "image height in pixels (default: width / the camera's aspect ratio)")(
        "quiet,q", po::bool_switch(&line.quiet), "no progress bar and no summary")(
        "global-photons", po::value(&line.globalPhotons)->default_value(line.globalPhotons),
        "photons emitted for the global map, per pass")(
        "caustic-photons", po::value(&line.causticPhotons)->default_value(line.causticPhotons),
        "photons emitted for the caustic map, per pass")(
        "k-nearest", po::value(&line.nearestPhotons)->default_value(line.nearestPhotons),
        "photons in each radiance estimate")("max-radius",
                                             po::value(&line.maxRadius)->default_value(line.maxRadius, "0.1"),
                                             "largest search radius of an estimate, metres")(
        "gather-rays", po::value(&line.gatherRays)->default_value(line.gatherRays),
        "final-gathering rays per first diffuse hit");
    po::options_description hidden;
    hidden.add_options()("scene", po::value(&line.scenePath)->required(), "scene file");
    po::options_description all;
    all.add(visible).add(hidden);
    po::positional_options_description positional;
    positional.add("scene", 1);

    auto usage = [&](std::ostream& out) {
        out << "usage: " << programName << " SCENE.ray -o OUT.exr [options]\n\n" << visible << '\n';
    };
    try {
        po::variables_map values;
        po::store(po::command_line_parser(argc, argv).options(all).positional(positional).run(), values);
        if (values.count("help")) {
            usage(std::cout);
            exitCode = 0;
            return std::nullopt;
        }
        po::notify(values);
        if (values.count("width")) line.width = width;
        if (values.count("height")) line.height = height;
        if (values.count("passes")) line.passes = passes;
        if (values.count("spp")) line.spp = spp;
        auto requirePositive = [](const char* name, long long value) {
            if (value <= 0) throw po::error(std::string("--") + name + " must be positive");
        };
        if (line.spp) requirePositive("spp", *line.spp);
        if (line.passes) requirePositive("passes", *line.passes);
        if (line.width) requirePositive("width", *line.width);
        if (line.height) requirePositive("height", *line.height);
        if (line.threads < 0) throw po::error("--threads must be 0 (all cores) or positive");
        requirePositive("global-photons", line.globalPhotons);
        requirePositive("caustic-photons", line.causticPhotons);
        requirePositive("k-nearest", line.nearestPhotons);
        requirePositive("gather-rays", line.gatherRays);
        if (!(line.maxRadius > 0.0)) throw po::error("--max-radius must be positive");
        if (line.method != "path" && line.method != "path-no-nee" && line.method != "photon")
            throw po::error("--method must be 'path', 'path-no-nee' or 'photon', not '" + line.method + "'");
    } catch (const po::error& error) {
        std::cerr << programName << ": " << error.what() << "\n\n";
        usage(std::cerr);
        exitCode = 2;
        return std::nullopt;
    }
    return line;
}

}  // namespace caustic
