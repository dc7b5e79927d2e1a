// The comparison's files: the layout a test case asks for, the reference's statistics, and
// the verdict, as JSON (Boost.JSON). The grader's driver and a student's self-check read
// these files; neither recomputes anything.
#pragma once

#include "image_statistics.h"

#include <boost/json.hpp>

#include <filesystem>

namespace caustic {

ComparisonLayout layoutFromJson(const boost::json::value& json);
boost::json::value layoutToJson(const ComparisonLayout& layout);

boost::json::value referenceToJson(const ReferenceStatistics& reference);
ReferenceStatistics referenceFromJson(const boost::json::value& json);

// The verdict: counts, threshold, every rejected test and the worst tests, per-region rows.
boost::json::value comparisonToJson(const ReferenceStatistics& reference, const Comparison& comparison,
                                    const ComparisonSettings& settings);

// The rejected tests of a comparison.json written by comparisonToJson (area and channel by
// name, z), for confirmRejections. Throws when a name is not one of the reference's.
std::vector<AreaTest> rejectedTestsFromJson(const ReferenceStatistics& reference, const boost::json::value& json);

// The confirmation's section of the second render's comparison.json.
boost::json::value confirmationToJson(const ReferenceStatistics& reference, const Confirmation& confirmation);

// An image's header attributes, text and numbers, as one object.
boost::json::object metadataToJson(const ImageMetadata& metadata);

boost::json::value readJsonFile(const std::filesystem::path& path);
// Written to a temporary file beside `path`, then renamed: a reader never sees half a file.
void writeJsonFile(const std::filesystem::path& path, const boost::json::value& json);

}  // namespace caustic
