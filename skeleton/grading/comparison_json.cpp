#include "comparison_json.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace caustic {
namespace json = boost::json;
namespace {

json::array radianceToJson(const Radiance& value)
{
    return json::array{value.r, value.g, value.b};
}

Radiance radianceFromJson(const json::value& value)
{
    const json::array& array = value.as_array();
    if (array.size() != 3) throw std::runtime_error("an RGB value needs three numbers");
    return Radiance(array[0].to_number<double>(), array[1].to_number<double>(), array[2].to_number<double>());
}

// JSON has no infinity: an exact mismatch's z is written as a large finite number.
double finite(double value)
{
    return std::isfinite(value) ? value : std::copysign(1e300, value);
}

const char* const kChannelNames[3] = {"R", "G", "B"};

}  // namespace

ComparisonLayout layoutFromJson(const json::value& value)
{
    const json::object& object = value.as_object();
    ComparisonLayout layout;
    layout.width = int(object.at("width").to_number<std::int64_t>());
    layout.height = int(object.at("height").to_number<std::int64_t>());
    layout.blockSize = int(object.at("blockSize").to_number<std::int64_t>());
    if (const json::value* regions = object.if_contains("regions"))
        for (const json::value& entry : regions->as_array()) {
            const json::object& region = entry.as_object();
            const json::array& rect = region.at("rect").as_array();
            if (rect.size() != 4) throw std::runtime_error("a region's rect is [left, top, right, bottom]");
            layout.regions.push_back({json::value_to<std::string>(region.at("name")), rect[0].to_number<double>(),
                                      rect[1].to_number<double>(), rect[2].to_number<double>(),
                                      rect[3].to_number<double>()});
        }
    return layout;
}

json::value layoutToJson(const ComparisonLayout& layout)
{
    json::array regions;
    for (const NamedRegion& region : layout.regions)
        regions.push_back(json::object{{"name", region.name},
                                       {"rect", json::array{region.left, region.top, region.right, region.bottom}}});
    return json::object{
        {"width", layout.width}, {"height", layout.height}, {"blockSize", layout.blockSize}, {"regions", regions}};
}

json::value referenceToJson(const ReferenceStatistics& reference)
{
    json::array areas;
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        const AreaReference& value = reference.values[a];
        areas.push_back(json::object{{"name", reference.areas[a].name},
                                     {"mean", radianceToJson(value.mean)},
                                     {"unitVariance", radianceToJson(value.unitVariance)},
                                     {"units", value.units},
                                     {"degreesOfFreedom", value.degreesOfFreedom}});
    }
    return json::object{{"layout", layoutToJson(reference.layout)}, {"areas", areas}};
}

ReferenceStatistics referenceFromJson(const json::value& value)
{
    ReferenceStatistics reference;
    reference.layout = layoutFromJson(value.at("layout"));
    reference.areas = testedAreas(reference.layout);
    const json::array& areas = value.at("areas").as_array();
    if (areas.size() != reference.areas.size())
        throw std::runtime_error("the reference statistics list " + std::to_string(areas.size()) +
                                 " areas, its layout makes " + std::to_string(reference.areas.size()));
    for (std::size_t a = 0; a < areas.size(); ++a) {
        const json::object& area = areas[a].as_object();
        if (json::value_to<std::string>(area.at("name")) != reference.areas[a].name)
            throw std::runtime_error("the reference statistics do not match their layout at area " +
                                     reference.areas[a].name);
        reference.values.push_back({radianceFromJson(area.at("mean")), radianceFromJson(area.at("unitVariance")),
                                    area.at("units").to_number<double>(),
                                    area.at("degreesOfFreedom").to_number<double>()});
    }
    return reference;
}

namespace {

// One test as the verdict's files show it.
json::object testRow(const ReferenceStatistics& reference, const AreaTest& test)
{
    const TestedArea& area = reference.areas[std::size_t(test.area)];
    const double ratio = test.referenceMean != 0.0 ? test.submissionMean / test.referenceMean : 0.0;
    return json::object{{"area", area.name},
                        {"kind", area.kind},
                        {"rect", json::array{area.rect.x0, area.rect.y0, area.rect.x1, area.rect.y1}},
                        {"channel", kChannelNames[test.channel]},
                        {"submission", test.submissionMean},
                        {"reference", test.referenceMean},
                        {"ratio", ratio},
                        {"standardError", test.standardError},
                        {"z", finite(test.z)},
                        {"rejected", test.rejected}};
}

}  // namespace

json::value comparisonToJson(const ReferenceStatistics& reference, const Comparison& comparison,
                             const ComparisonSettings& settings)
{
    auto row = [&](const AreaTest& test) { return testRow(reference, test); };
    json::array rejected, worst, regions, allZ;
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
    json::array blockZ;
    for (std::size_t a = 0; a < reference.areas.size(); ++a) {
        if (reference.areas[a].kind != "block") continue;
        double z = 0.0;
        for (int c = 0; c < 3; ++c) {
            const double value = comparison.tests[a * 3 + std::size_t(c)].z;
            if (std::abs(value) > std::abs(z)) z = value;
        }
        blockZ.push_back(finite(z));
    }
    return json::object{{"passed", comparison.passed()},
                        {"tests", comparison.testCount},
                        {"rejectedCount", comparison.rejectedCount},
                        {"criticalZ", comparison.criticalZ},
                        {"familyAlpha", settings.familyAlpha},
                        {"thresholdScale", settings.thresholdScale},
                        {"submissionUnits", settings.submissionUnits},
                        {"rejected", rejected},
                        {"worst", worst},
                        {"regions", regions},
                        {"blockZ", blockZ},
                        {"z", allZ}};
}

std::vector<AreaTest> rejectedTestsFromJson(const ReferenceStatistics& reference, const json::value& value)
{
    std::vector<AreaTest> tests;
    for (const json::value& item : value.at("rejected").as_array()) {
        const json::object& row = item.as_object();
        const std::string name = json::value_to<std::string>(row.at("area"));
        const std::string channel = json::value_to<std::string>(row.at("channel"));
        AreaTest test;
        test.area = -1;
        for (std::size_t a = 0; a < reference.areas.size(); ++a)
            if (reference.areas[a].name == name) test.area = int(a);
        test.channel =
            int(std::find(std::begin(kChannelNames), std::end(kChannelNames), channel) - std::begin(kChannelNames));
        if (test.area < 0 || test.channel > 2)
            throw std::runtime_error("the first comparison rejects '" + name + "' " + channel +
                                     ", which the reference statistics do not test");
        test.z = row.at("z").to_number<double>();
        test.rejected = true;
        tests.push_back(test);
    }
    return tests;
}

json::value confirmationToJson(const ReferenceStatistics& reference, const Confirmation& confirmation)
{
    json::array rows;
    for (std::size_t i = 0; i < confirmation.tests.size(); ++i) {
        json::object row = testRow(reference, confirmation.tests[i]);
        row["firstZ"] = finite(confirmation.firstZ[i]);
        rows.push_back(row);
    }
    return json::object{{"confirmed", confirmation.confirmed()},         {"tests", int(confirmation.tests.size())},
                        {"confirmedCount", confirmation.confirmedCount}, {"criticalZ", confirmation.criticalZ},
                        {"confirmAlpha", confirmation.confirmAlpha},     {"rows", rows}};
}

json::object metadataToJson(const ImageMetadata& metadata)
{
    json::object header;
    for (const auto& [name, value] : metadata.text) header[name] = value;
    for (const auto& [name, value] : metadata.numbers) header[name] = value;
    return header;
}

json::value readJsonFile(const std::filesystem::path& path)
{
    std::ifstream in(path);
    if (!in) throw std::runtime_error(path.string() + ": cannot be read");
    std::stringstream text;
    text << in.rdbuf();
    boost::system::error_code error;
    json::value value = json::parse(text.str(), error);
    if (error) throw std::runtime_error(path.string() + ": not valid JSON: " + error.message());
    return value;
}

void writeJsonFile(const std::filesystem::path& path, const json::value& value)
{
    if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path temporary = path.string() + ".partial";
    {
        std::ofstream out(temporary);
        out << json::serialize(value) << '\n';
        if (!out) throw std::runtime_error(temporary.string() + ": cannot be written");
    }
    std::filesystem::rename(temporary, path);
}

}  // namespace caustic
