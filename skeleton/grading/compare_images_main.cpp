// compare-images: the statistics of the grader, as a program of the student's copy.
//
//   compare-images reference --layout L.json --units N --out REF.json [--mean-out REF.exr] IMAGE.exr...
//       The reference's block and region statistics from one image (path tracing: its
//       per-pixel variances) or from several independent images (photon passes).
//   compare-images test --reference REF.json --units N --image SUB.exr --out DIR --alpha A
//                       [--reference-image REF.exr] [--replay-floor F]
//       Tests a render of N units against the reference: DIR/comparison.json (the verdict)
//       and pictures. Exit 0 when the comparison was made, whatever it found. With
//       --replay-floor F (the manifest's replayFloor), an image whose block tests' mean z^2 is
//       below F is "too close": a copy of the reference's mean image, not a render.
//       With --confirm FIRST.json [--confirm-alpha A]: SUB.exr is a second, independent
//       render of a case whose first comparison (FIRST.json) rejected; comparison.json gets
//       a "confirmation" section: the first's rejected tests, tested again one-sided on this
//       render (image_statistics.h, confirmRejections).
//   compare-images diff A.exr B.exr [--block 16] [--alpha 0.01] [--out DIR]
//       Two renders of one scene (say yours and a shipped reference), block by block, with
//       the noise measured on the image of more samples. A quick look (handouts/faq.md).
//   Exit status: 0 when the comparison was made (whatever it found), 2 usage, 4 unreadable input.
#include "comparison_json.h"
#include "comparison_pictures.h"
#include "film.h"

#include <boost/program_options.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>

namespace caustic {
namespace {

namespace po = boost::program_options;

po::variables_map parse(int argc, char** argv, const po::options_description& options,
                        const po::positional_options_description& positional)
{
    po::variables_map values;
    po::store(po::command_line_parser(argc, argv).options(options).positional(positional).run(), values);
    po::notify(values);
    return values;
}

// The images' own mean and spread, as a film: what a photon reference's passes add up to.
void writeMeanExr(const std::filesystem::path& path, const std::vector<ChannelImage>& images)
{
    Film film(images[0].width, images[0].height);
    for (const ChannelImage& image : images)
        for (int y = 0; y < image.height; ++y)
            for (int x = 0; x < image.width; ++x) {
                const std::size_t i = std::size_t(y) * image.width + x;
                film.pixel(x, y).add(Radiance(image.channel("R", "image")[i], image.channel("G", "image")[i],
                                              image.channel("B", "image")[i]));
            }
    ImageMetadata metadata;
    metadata.numbers["replicates"] = double(images.size());
    writeFilmExr(path, film, metadata);
}

int reference(int argc, char** argv)
{
    std::string layoutPath, outPath, meanOut;
    double units = 0;
    std::vector<std::string> imagePaths;
    po::options_description options;
    options.add_options()("layout", po::value(&layoutPath)->required())("units", po::value(&units)->required())(
        "out", po::value(&outPath)->required())("mean-out", po::value(&meanOut))("images",
                                                                                 po::value(&imagePaths)->required());
    po::positional_options_description positional;
    positional.add("images", -1);
    parse(argc, argv, options, positional);
    if (!(units >= 1)) throw std::runtime_error("--units must be at least 1");

    const ComparisonLayout layout = layoutFromJson(readJsonFile(layoutPath));
    std::vector<ChannelImage> images;
    for (const std::string& path : imagePaths) {
        images.push_back(readExr(path, ExpectedImageSize{layout.width, layout.height}));
        if (const auto problems = imageProblems(images.back(), path, layout.width, layout.height); !problems.empty())
            throw std::runtime_error(problems.front());
    }
    writeJsonFile(outPath, referenceToJson(referenceStatistics(layout, images, units)));
    if (!meanOut.empty()) writeMeanExr(meanOut, images);
    return 0;
}

int test(int argc, char** argv)
{
    std::string referencePath, imagePath, outDir, referenceImagePath, confirmPath;
    double confirmAlpha = 0;  // both alphas come from the manifest (familyAlpha, confirmAlpha): no default here
    ComparisonSettings settings;
    po::options_description options;
    options.add_options()("reference", po::value(&referencePath)->required())(
        "units", po::value(&settings.submissionUnits)->required())("image", po::value(&imagePath)->required())(
        "out", po::value(&outDir)->required())("alpha", po::value(&settings.familyAlpha)->required())(
        "reference-image", po::value(&referenceImagePath))("confirm", po::value(&confirmPath))(
        "confirm-alpha", po::value(&confirmAlpha))("replay-floor", po::value(&settings.replayFloor));
    parse(argc, argv, options, {});
    if (!(settings.familyAlpha > 0 && settings.familyAlpha < 1)) throw std::runtime_error("--alpha must be in (0, 1)");
    if (!confirmPath.empty() && !(confirmAlpha > 0 && confirmAlpha < 1))
        throw std::runtime_error("--confirm needs --confirm-alpha in (0, 1)");
    if (!(settings.submissionUnits >= 1)) throw std::runtime_error("--units must be at least 1");
    if (!(settings.replayFloor >= 0 && settings.replayFloor < 1))
        throw std::runtime_error("--replay-floor must be in [0, 1)");

    const ReferenceStatistics referenceStats = referenceFromJson(readJsonFile(referencePath));
    const std::filesystem::path out(outDir);
    std::filesystem::create_directories(out);
    ChannelImage submission;
    std::vector<std::string> problems;
    try {
        // The size is checked on the header: a hostile header cannot make this allocate.
        submission = readExr(imagePath, ExpectedImageSize{referenceStats.layout.width, referenceStats.layout.height});
        problems = imageProblems(submission, std::filesystem::path(imagePath).filename().string(),
                                 referenceStats.layout.width, referenceStats.layout.height);
    } catch (const std::exception& error) {
        problems.push_back(error.what());
    }
    if (!problems.empty()) {
        writeJsonFile(out / "comparison.json", Json::object({{"passed", false},
                                                             {"imageProblems", problems},
                                                             {"header", metadataToJson(submission.metadata)}}));
        std::printf("image refused: %s\n", problems.front().c_str());
        return 0;
    }
    const Comparison comparison = compareWithReference(referenceStats, submission, settings);
    Json verdict = comparisonToJson(referenceStats, comparison, settings);
    // The render's own account of itself (stubs reached, bad samples, sample count): for the
    // grader to read as data, never as a verdict.
    verdict["header"] = metadataToJson(submission.metadata);
    if (!confirmPath.empty()) {
        const Confirmation confirmation =
            confirmRejections(rejectedTestsFromJson(referenceStats, readJsonFile(confirmPath)), comparison,
                              confirmAlpha, fewestDegreesOfFreedom(referenceStats));
        verdict["confirmation"] = confirmationToJson(referenceStats, confirmation);
        std::printf(
            "confirmation: %d of the %zu tests the first render rejected are rejected again (one-sided, "
            "beyond %.2f)\n",
            confirmation.confirmedCount, confirmation.tests.size(), confirmation.criticalZ);
    }
    writePreviewPng(out / "submission.png", submission);
    writeBlockMapPng(out / "blocks.png", referenceStats, comparison);
    if (!referenceImagePath.empty()) {
        const ChannelImage referenceImage = readExr(referenceImagePath);
        writePreviewPng(out / "reference.png", referenceImage);
        writeRelativeDifferencePng(out / "difference.png", submission, referenceImage);
    }
    writeJsonFile(out / "comparison.json", verdict);
    std::printf("%s: %d of %d tests rejected at |z| > %.2f\n", comparison.passed() ? "passed" : "FAILED",
                comparison.rejectedCount, comparison.testCount, comparison.criticalZ);
    if (comparison.tooClose)
        std::printf(
            "too close: mean z^2 over %d block tests is %.3g, below %.3g: a copy of the reference, not a "
            "render\n",
            comparison.closenessTests, comparison.meanSquaredBlockZ, settings.replayFloor);
    return 0;
}

// The student's quick comparison of two images, block by block.
int diff(int argc, char** argv)
{
    std::string first, second, outDir;
    int block = 16;
    double alpha = 0.01;
    po::options_description options;
    options.add_options()("a", po::value(&first)->required())("b", po::value(&second)->required())(
        "block", po::value(&block))("alpha", po::value(&alpha))("out", po::value(&outDir));
    po::positional_options_description positional;
    positional.add("a", 1).add("b", 1);
    parse(argc, argv, options, positional);

    const ChannelImage a = readExr(first), b = readExr(second);
    if (const auto problems = imageProblems(a, first, b.width, b.height); !problems.empty())
        throw std::runtime_error(problems.front());
    // The noise: one unit's variance from whichever image has more independent units (the
    // better measured; usually the reference), as the grader does. Each image's own variance
    // would understate the noise where rare bright paths were not drawn, and a correct
    // 64-spp render would "differ" from a converged reference in caustic blocks.
    auto unitsOf = [](const ChannelImage& image) {
        for (const char* key : {"independentEstimates", "spp"})
            if (auto found = image.metadata.numbers.find(key); found != image.metadata.numbers.end())
                return std::max(1.0, found->second);
        return 1.0;
    };
    const double unitsA = unitsOf(a), unitsB = unitsOf(b);
    const ComparisonLayout layout{b.width, b.height, block, {}};
    ReferenceStatistics combined = referenceStatistics(layout, {b}, unitsB);  // B's means and units
    if (unitsA > unitsB) {
        const ReferenceStatistics fromA = referenceStatistics(layout, {a}, unitsA);
        for (std::size_t i = 0; i < combined.values.size(); ++i)
            combined.values[i].unitVariance = fromA.values[i].unitVariance;
    }
    ComparisonSettings settings;
    settings.familyAlpha = alpha;
    settings.submissionUnits = unitsA;
    const Comparison comparison = compareWithReference(combined, a, settings);
    std::printf("%s vs %s: %dx%d, blocks of %d, Sidak-corrected alpha %.3g -> |z| > %.2f\n", first.c_str(),
                second.c_str(), a.width, a.height, block, alpha, comparison.criticalZ);
    std::vector<const AreaTest*> sorted;
    for (const AreaTest& t : comparison.tests) sorted.push_back(&t);
    std::sort(sorted.begin(), sorted.end(),
              [](const AreaTest* x, const AreaTest* y) { return std::abs(x->z) > std::abs(y->z); });
    std::printf("  worst areas:  %-16s %-3s %12s %12s %8s %8s\n", "area", "ch", "first", "second", "ratio", "z");
    const char* channels[3] = {"R", "G", "B"};
    for (std::size_t i = 0; i < std::min<std::size_t>(8, sorted.size()); ++i) {
        const AreaTest& t = *sorted[i];
        std::printf("                %-16s %-3s %12.5g %12.5g %8.4f %8.2f%s\n",
                    combined.areas[std::size_t(t.area)].name.c_str(), channels[t.channel], t.submissionMean,
                    t.referenceMean, t.referenceMean != 0 ? t.submissionMean / t.referenceMean : 0.0, t.z,
                    t.rejected ? "  rejected" : "");
    }
    std::printf("%s: %d of %d tests rejected\n", comparison.passed() ? "agree" : "DIFFER", comparison.rejectedCount,
                comparison.testCount);
    if (!a.metadata.text.count("method") || a.metadata.text.at("method") == "photon")
        std::printf(
            "note: photon-mapped pixels of one pass share a photon map, so their own variances understate the\n"
            "      block variance; for photon images this comparison rejects too often (use the public tests)\n");
    if (!outDir.empty()) {
        const std::filesystem::path out(outDir);
        std::filesystem::create_directories(out);
        writeRelativeDifferencePng(out / "difference.png", a, b);
        writeBlockMapPng(out / "blocks.png", combined, comparison);
        std::printf("wrote %s and %s\n", (out / "difference.png").c_str(), (out / "blocks.png").c_str());
    }
    return 0;  // the comparison was made; its verdict is printed (and a script reads "agree"/"DIFFER")
}

}  // namespace
}  // namespace caustic

int main(int argc, char** argv)
{
    const std::string usage =
        "usage: compare-images reference --layout L.json --units N --out REF.json [--mean-out M.exr] IMAGE.exr...\n"
        "       compare-images test --reference REF.json --units N --image SUB.exr --out DIR --alpha A\n"
        "                           [--reference-image REF.exr] [--replay-floor F]\n"
        "                           [--confirm FIRST.json --confirm-alpha A]\n"
        "       compare-images diff A.exr B.exr [--block 16] [--alpha 0.01] [--out DIR]\n";
    if (argc < 2 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
        std::cout << usage;
        return argc < 2 ? 2 : 0;
    }
    const std::string command = argv[1];
    try {
        if (command == "reference") return caustic::reference(argc - 1, argv + 1);
        if (command == "test") return caustic::test(argc - 1, argv + 1);
        if (command == "diff") return caustic::diff(argc - 1, argv + 1);
        std::cerr << "compare-images: unknown command '" << command << "'\n" << usage;
        return 2;
    } catch (const boost::program_options::error& error) {
        std::cerr << "compare-images " << command << ": " << error.what() << "\n" << usage;
        return 2;
    } catch (const std::exception& error) {
        std::cerr << "compare-images " << command << ": " << error.what() << '\n';
        return 4;
    }
}
