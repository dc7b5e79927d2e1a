#include "comparison_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <stdexcept>

namespace caustic {
namespace {

// An object's member, an array: with a message that names what is missing (nlohmann's own
// exceptions say only the key or the type).
const Json& member(const Json& object, const char* name)
{
    if (!object.is_object()) throw std::runtime_error(std::string("expected an object holding '") + name + "'");
    const auto found = object.find(name);
    if (found == object.end()) throw std::runtime_error(std::string("no '") + name + "' in a JSON object");
    return *found;
}

const Json& asArray(const Json& value)
{
    if (!value.is_array()) throw std::runtime_error("expected a JSON array, found " + std::string(value.type_name()));
    return value;
}

double number(const Json& value)
{
    if (!value.is_number()) throw std::runtime_error("expected a number, found " + std::string(value.type_name()));
    return value.get<double>();
}

// An integer, also when written as 64.0 (as Boost.JSON, which wrote these files before, read it).
std::int64_t integer(const Json& value)
{
    if (value.is_number_integer()) return value.get<std::int64_t>();
    if (value.is_number_float() && value.get<double>() == std::trunc(value.get<double>()) &&
        std::abs(value.get<double>()) < 9.0e15)
        return std::int64_t(value.get<double>());
    throw std::runtime_error("expected an integer, found " + value.dump());
}

std::string text(const Json& value)
{
    if (!value.is_string()) throw std::runtime_error("expected a string, found " + std::string(value.type_name()));
    return value.get<std::string>();
}

Json radianceToJson(const Radiance& value)
{
    return Json::array({value.r, value.g, value.b});
}

Radiance radianceFromJson(const Json& value)
{
    const Json& array = asArray(value);
    if (array.size() != 3) throw std::runtime_error("an RGB value needs three numbers");
    return Radiance(number(array[0]), number(array[1]), number(array[2]));
}

// JSON has no infinity: an exact mismatch's z is written as a large finite number.
double finite(double value)
{
    return std::isfinite(value) ? value : std::copysign(1e300, value);
}

const char* const kChannelNames[3] = {"R", "G", "B"};

}  // namespace

ComparisonLayout layoutFromJson(const Json& value)
{
    ComparisonLayout layout;
    layout.width = int(integer(member(value, "width")));
    layout.height = int(integer(member(value, "height")));
    layout.blockSize = int(integer(member(value, "blockSize")));
    if (value.contains("regions"))
        for (const Json& region : asArray(value["regions"])) {
            const Json& rect = asArray(member(region, "rect"));
            if (rect.size() != 4) throw std::runtime_error("a region's rect is [left, top, right, bottom]");
            layout.regions.push_back(
                {text(member(region, "name")), number(rect[0]), number(rect[1]), number(rect[2]), number(rect[3])});
        }
    return layout;
}

Json layoutToJson(const ComparisonLayout& layout)
{
    Json regions = Json::array();
    for (const NamedRegion& region : layout.regions)
        regions.push_back(Json::object(
            {{"name", region.name}, {"rect", Json::array({region.left, region.top, region.right, region.bottom})}}));
    return Json::object(
        {{"width", layout.width}, {"height", layout.height}, {"blockSize", layout.blockSize}, {"regions", regions}});
}

Json referenceToJson(const ReferenceStatistics& reference)
{
    Json areas = Json::array();
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        const AreaReference& value = reference.values[a];
        areas.push_back(Json::object({{"name", reference.areas[a].name},
                                      {"mean", radianceToJson(value.mean)},
                                      {"unitVariance", radianceToJson(value.unitVariance)},
                                      {"units", value.units},
                                      {"degreesOfFreedom", value.degreesOfFreedom}}));
    }
    return Json::object({{"layout", layoutToJson(reference.layout)}, {"areas", areas}});
}

ReferenceStatistics referenceFromJson(const Json& value)
{
    ReferenceStatistics reference;
    reference.layout = layoutFromJson(member(value, "layout"));
    reference.areas = testedAreas(reference.layout);
    const Json& areas = asArray(member(value, "areas"));
    if (areas.size() != reference.areas.size())
        throw std::runtime_error("the reference statistics list " + std::to_string(areas.size()) +
                                 " areas, its layout makes " + std::to_string(reference.areas.size()));
    for (std::size_t a = 0; a < areas.size(); ++a) {
        const Json& area = areas[a];
        if (text(member(area, "name")) != reference.areas[a].name)
            throw std::runtime_error("the reference statistics do not match their layout at area " +
                                     reference.areas[a].name);
        reference.values.push_back({radianceFromJson(member(area, "mean")),
                                    radianceFromJson(member(area, "unitVariance")), number(member(area, "units")),
                                    number(member(area, "degreesOfFreedom"))});
    }
    return reference;
}

namespace {

// One test as the verdict's files show it.
Json testRow(const ReferenceStatistics& reference, const AreaTest& test)
{
    const TestedArea& area = reference.areas[std::size_t(test.area)];
    const double ratio = test.referenceMean != 0.0 ? test.submissionMean / test.referenceMean : 0.0;
    return Json::object({{"area", area.name},
                         {"kind", area.kind},
                         {"rect", Json::array({area.rect.x0, area.rect.y0, area.rect.x1, area.rect.y1})},
                         {"channel", kChannelNames[test.channel]},
                         {"submission", test.submissionMean},
                         {"reference", test.referenceMean},
                         {"ratio", ratio},
                         {"standardError", test.standardError},
                         {"z", finite(test.z)},
                         {"rejected", test.rejected}});
}

}  // namespace

Json comparisonToJson(const ReferenceStatistics& reference, const Comparison& comparison,
                      const ComparisonSettings& settings)
{
    auto row = [&](const AreaTest& test) { return testRow(reference, test); };
    Json rejected = Json::array(), worst = Json::array(), regions = Json::array(), allZ = Json::array();
    std::vector<const AreaTest*> sorted;
    for (const AreaTest& test : comparison.tests) {
        sorted.push_back(&test);
        allZ.push_back(finite(test.z));
        if (test.rejected) rejected.push_back(row(test));
        if (reference.areas[std::size_t(test.area)].kind != "block") regions.push_back(row(test));
    }
    std::sort(sorted.begin(), sorted.end(),
              [](const AreaTest* a, const AreaTest* b) { return std::abs(a->z) > std::abs(b->z); });
    for (std::size_t i = 0; i < std::min<std::size_t>(10, sorted.size()); ++i) worst.push_back(row(*sorted[i]));
    // Every block's largest |z| (over channels), for the picture of the comparison.
    Json blockZ = Json::array();
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        if (reference.areas[a].kind != "block") continue;
        double z = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double value = comparison.tests[a * 3 + std::size_t(c)].z;
            if (std::abs(value) > std::abs(z)) z = value;
        }
        blockZ.push_back(finite(z));
    }
    return Json::object({{"passed", comparison.passed()},
                         {"tests", comparison.testCount},
                         {"rejectedCount", comparison.rejectedCount},
                         {"criticalZ", comparison.criticalZ},
                         {"familyAlpha", settings.familyAlpha},
                         {"submissionUnits", settings.submissionUnits},
                         {"meanSquaredBlockZ", comparison.meanSquaredBlockZ},
                         {"closenessTests", comparison.closenessTests},
                         {"replayFloor", settings.replayFloor},
                         {"tooClose", comparison.tooClose},
                         {"rejected", rejected},
                         {"worst", worst},
                         {"regions", regions},
                         {"blockZ", blockZ},
                         {"z", allZ}});
}

std::vector<AreaTest> rejectedTestsFromJson(const ReferenceStatistics& reference, const Json& value)
{
    std::vector<AreaTest> tests;
    for (const Json& row : asArray(member(value, "rejected"))) {
        const std::string name = text(member(row, "area"));
        const std::string channel = text(member(row, "channel"));
        AreaTest test;
        test.area = -1;
        for (std::size_t a = 0; a < reference.areas.size(); ++a)
            if (reference.areas[a].name == name) test.area = int(a);
        test.channel =
            int(std::find(std::begin(kChannelNames), std::end(kChannelNames), channel) - std::begin(kChannelNames));
        if (test.area < 0 || test.channel > 2)
            throw std::runtime_error("the first comparison rejects '" + name + "' " + channel +
                                     ", which the reference statistics do not test");
        test.z = number(member(row, "z"));
        test.rejected = true;
        tests.push_back(test);
    }
    return tests;
}

Json confirmationToJson(const ReferenceStatistics& reference, const Confirmation& confirmation)
{
    Json rows = Json::array();
    for (std::size_t i = 0; i < confirmation.tests.size(); ++i) {
        Json row = testRow(reference, confirmation.tests[i]);
        row["firstZ"] = finite(confirmation.firstZ[i]);
        rows.push_back(row);
    }
    return Json::object({{"confirmed", confirmation.confirmed()},
                         {"tests", int(confirmation.tests.size())},
                         {"confirmedCount", confirmation.confirmedCount},
                         {"criticalZ", confirmation.criticalZ},
                         {"confirmAlpha", confirmation.confirmAlpha},
                         {"rows", rows}});
}

Json metadataToJson(const ImageMetadata& metadata)
{
    Json header = Json::object();
    for (const auto& [name, value] : metadata.text) header[name] = value;
    for (const auto& [name, value] : metadata.numbers) header[name] = value;
    return header;
}

Json readJsonFile(const std::filesystem::path& path)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot be read");
    try {
        return Json::parse(in);
    } catch (const Json::parse_error& error) {
        throw std::runtime_error(path.string() + ": not valid JSON: " + error.what());
    }
}

void writeJsonFile(const std::filesystem::path& path, const Json& value)
{
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path temporary = path.string() + ".partial";
    {
        std::ofstream out(temporary);
        out << value.dump() << '\n';
        if (!out) throw std::runtime_error(temporary.string() + ": cannot be written");
    }
    std::filesystem::rename(temporary, path);
}

}  // namespace caustic
