// stability-report: renders every scene of the stability suite with every method setting
// over several seeds and writes what the instructor notes' table is made from:
//   OUT/stability-runs.csv     one row per scene x setting x seed: error, largest pixel,
//                              bad samples, truncated paths, seconds
//   OUT/stability-regions.csv  one row per scene x setting x seed x region: its mean
// tests/benchmark/make_figures.py draws the table and the chart from them.
//
//   stability-report OUT_DIR [--seeds N] [--size PIXELS] [--threads T] [--scale X]
// --scale multiplies every setting's effort (spp, or photons) for a slower, finer table.
#include "stability_cases.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

using namespace caustic;
using namespace caustic::stability;

int main(int argc, char** argv)
{
    if (argc < 2) {
        std::cerr << "usage: stability-report OUT_DIR [--seeds N] [--size PIXELS] [--threads T] [--scale X]\n";
        return 2;
    }
    const std::filesystem::path outDir = argv[1];
    int seeds = 8, size = 32, threads = 1;
    double scale = 1.0;
    for (int i = 2; i + 1 < argc; i += 2) {
        const std::string option = argv[i];
        if (option == "--seeds")
            seeds = std::stoi(argv[i + 1]);
        else if (option == "--size")
            size = std::stoi(argv[i + 1]);
        else if (option == "--threads")
            threads = std::stoi(argv[i + 1]);
        else if (option == "--scale")
            scale = std::stod(argv[i + 1]);
        else {
            std::cerr << "stability-report: unknown option " << option << '\n';
            return 2;
        }
    }
    try {
        std::filesystem::create_directories(outDir);
        std::ofstream runs(outDir / "stability-runs.csv"), regions(outDir / "stability-regions.csv");
        runs << "scene,method,kind,seed,size,spp,photons,relMSE,maxPixel,badSamples,nonFinitePixels,negativePixels,"
                "truncatedPaths,seconds\n";
        regions << "scene,method,kind,seed,region,pixels,mean\n";
        for (const StabilityCase& stabilityCase : stabilityCases()) {
            const auto scene = loadStabilityScene(stabilityCase.name);
            const auto pixels = regionPixels(*scene, stabilityCase.regions, size);
            const auto referenceScene = loadStabilityScene(stabilityCase.referenceScene);
            const RenderResult reference = renderWith(*referenceScene, stabilityCase.reference, size, 900001, threads);
            std::cerr << stabilityCase.name << ": reference (" << stabilityCase.reference.label << ") in "
                      << reference.report.seconds << " s\n";
            for (MethodSetting setting : suiteSettings()) {
                setting.spp =
                    std::max(1, int(std::lround(setting.method == "photon" ? setting.spp : setting.spp * scale)));
                if (setting.method == "photon") {
                    setting.globalPhotons = std::llround(setting.globalPhotons * scale);
                    setting.causticPhotons = std::llround(setting.causticPhotons * scale);
                }
                for (int s = 0; s < seeds; ++s) {
                    const std::uint64_t seed = 1000 + s;
                    const RenderResult result = renderWith(*scene, setting, size, seed, threads);
                    const Metrics m = measure(result, &reference.film, pixels);
                    char row[512];
                    std::snprintf(row, sizeof row, "%s,%s,%s,%llu,%d,%d,%lld,%.6g,%.6g,%llu,%llu,%llu,%llu,%.4f\n",
                                  stabilityCase.name.c_str(), setting.label.c_str(), setting.method.c_str(),
                                  (unsigned long long)seed, size, setting.spp,
                                  setting.method == "photon" ? setting.globalPhotons + setting.causticPhotons : 0,
                                  m.relMSE, m.maxPixel, (unsigned long long)m.badSamples,
                                  (unsigned long long)m.nonFinitePixels, (unsigned long long)m.negativePixels,
                                  (unsigned long long)m.truncatedPaths, m.seconds);
                    runs << row;
                    for (const auto& [name, mean] : m.regionMean)
                        regions << stabilityCase.name << ',' << setting.label << ',' << setting.method << ',' << seed
                                << ",\"" << name << "\"," << pixels.at(name).size() << ',' << mean << '\n';
                }
                std::cerr << "  " << setting.label << " done\n";
            }
        }
    } catch (const std::exception& error) {
        std::cerr << "stability-report: " << error.what() << '\n';
        return 1;
    }
    return 0;
}
