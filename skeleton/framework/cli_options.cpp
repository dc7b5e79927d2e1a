#include "cli_options.h"

#include "terminal_text.h"

#include <boost/program_options.hpp>

#include <cmath>
#include <iostream>
#include <thread>
#include <vector>

namespace caustic {

namespace po = boost::program_options;

const char* const kExitCodeHelp =
    "Exit status:\n"
    "  0  the image and its preview were written (a preview that could not be written is a warning)\n"
    "  1  the scene or the render failed, or it would not fit in memory: nothing was written\n"
    "  2  a usage error (the message says which option): nothing was written\n"
    "  3  the image could not be written to -o and was saved elsewhere (the message says where)\n"
    "  4  interrupted (Ctrl-C, SIGTERM): what was done was written, marked interrupted = 1\n"
    "  5  the image could not be written anywhere: the render is lost (the message says why)\n"
    "  a second Ctrl-C or SIGTERM stops at once, by that signal (the shell shows 130 or 143)\n";

namespace {

// The seed is read as text: Boost would turn "-1" into 2^64 - 1 without a word.
std::uint64_t parseSeed(const std::string& text)
{
    const bool digitsOnly = !text.empty() && text.find_first_not_of("0123456789") == std::string::npos;
    const auto tooLarge = [&] { return text.size() > 20 || (text.size() == 20 && text > "18446744073709551615"); };
    if (!digitsOnly || tooLarge())
        throw po::error("--seed must be a whole number from 0 to 18446744073709551615, found '" + text + "'");
    return std::stoull(text);
}

// Counts are read as long long so that "--width 2147483648" gets a message about the size,
// not "invalid argument"; each is then checked against its own range.
int checkedCount(const char* name, long long value, long long largest, const std::string& why)
{
    if (value <= 0) throw po::error(std::string("--") + name + " must be positive, found " + std::to_string(value));
    if (value > largest)
        throw po::error(std::string("--") + name + " " + std::to_string(value) + " is more than " +
                        std::to_string(largest) + why);
    return static_cast<int>(value);
}

}  // namespace

std::optional<CommandLine> parseCommandLine(int argc, const char* const argv[], const std::string& programName,
                                            int& exitCode)
{
    CommandLine line;
    long long width = 0, height = 0, passes = 0, spp = 0, threads = 0;
    std::string seed = std::to_string(line.seed);
    std::vector<std::string> scenes;
    po::options_description visible("Options");
    visible.add_options()("help,h", "show this help")("output,o", po::value(&line.outputPath),
                                                      "output OpenEXR file (a PNG preview is written beside it)")(
        "method,m", po::value(&line.method)->default_value(line.method),
        "light transport: path | photon | path-no-nee (no light sampling)")(
        "spp,s", po::value(&spp), "camera samples per pixel, per pass (default: path 64, photon 4)")(
        "passes,p", po::value(&passes), "independent passes (photon: default 8; path: default 1)")(
        "seed", po::value(&seed)->default_value(seed), "random seed; the same seed gives the same image")(
        "threads,t", po::value(&threads)->default_value(0), "worker threads (0: all cores)")(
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
        "final-gathering rays per first diffuse hit")(
        "view", po::value(&line.view)->default_value(line.view),
        "with --method photon, a debug view instead of the image: emitted-photons | global-photons | "
        "caustic-photons | radiance-estimate | direct | caustics | gather (handouts/assignment.md, A2)")(
        "info", po::value(&line.infoPath)->value_name("FILE.exr"),
        "print an image's size, channels and header (spp, badSamples, ...), and render nothing");
    po::options_description hidden;
    hidden.add_options()("scene", po::value(&scenes), "scene file");
    po::options_description all;
    all.add(visible).add(hidden);
    po::positional_options_description positional;
    positional.add("scene", -1);  // all of them, to say "one scene at a time" ourselves

    auto usage = [&](std::ostream& out) {
        out << "usage: " << programName << " SCENE.ray -o OUT.exr [options]\n"
            << "       " << programName << " --info FILE.exr\n\n"
            << visible << '\n'
            << kExitCodeHelp;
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
        if (!line.infoPath.empty()) {
            if (!scenes.empty() || values.count("output"))
                throw po::error("--info reads an image and renders nothing: give it alone, as --info FILE.exr");
            return line;
        }
        if (scenes.empty()) throw po::error("no scene file given");
        if (scenes.size() > 1)
            throw po::error("one scene file at a time; found '" + scenes[0] + "' and '" + scenes[1] + "'" +
                            (scenes.size() > 2 ? " and more" : ""));
        line.scenePath = scenes[0];
        if (!values.count("output")) throw po::error("no output file given: add -o OUT.exr");
        line.seed = parseSeed(seed);
        const std::string sideLimit = ", the largest image side caustic renders";
        if (values.count("width")) line.width = checkedCount("width", width, kMaxImageSide, sideLimit);
        if (values.count("height")) line.height = checkedCount("height", height, kMaxImageSide, sideLimit);
        // Independent estimates per pixel are counted in 32 bits (film.h).
        const std::string countLimit = ", more samples than a pixel can count";
        if (values.count("passes")) line.passes = checkedCount("passes", passes, 1 << 30, countLimit);
        if (values.count("spp")) line.spp = checkedCount("spp", spp, 1 << 30, countLimit);
        if (threads < 0)
            throw po::error("--threads must be 0 (all cores) or positive, found " + std::to_string(threads));
        if (threads > 0)
            line.threads = checkedCount("threads", threads, kMaxThreads,
                                        " (this machine has " + std::to_string(std::thread::hardware_concurrency()) +
                                            " cores; --threads 0 uses all of them)");
        auto requirePositive = [](const char* name, long long value) {
            if (value <= 0)
                throw po::error(std::string("--") + name + " must be positive, found " + std::to_string(value));
        };
        requirePositive("global-photons", line.globalPhotons);
        requirePositive("caustic-photons", line.causticPhotons);
        requirePositive("k-nearest", line.nearestPhotons);
        requirePositive("gather-rays", line.gatherRays);
        if (!(line.maxRadius > 0.0 && std::isfinite(line.maxRadius)))
            throw po::error("--max-radius must be a positive number of metres");
        if (line.method != "path" && line.method != "path-no-nee" && line.method != "photon")
            throw po::error("--method must be 'path', 'path-no-nee' or 'photon', not '" + line.method + "'");
    } catch (const po::error& error) {
        // The message, and a pointer to --help: the whole list would bury the message.
        std::cerr << printableMessage(programName + ": " + error.what()) << "\n"
                  << "usage: " << printableText(programName) << " SCENE.ray -o OUT.exr [options]   ("
                  << printableText(programName) << " --help lists them)\n";
        exitCode = 2;
        return std::nullopt;
    }
    return line;
}

}  // namespace caustic
