#include "exr_info.h"

#include "image_io.h"
#include "terminal_text.h"

#include <ImfBoxAttribute.h>
#include <ImfChannelListAttribute.h>
#include <ImfCompressionAttribute.h>
#include <ImfDoubleAttribute.h>
#include <ImfFloatAttribute.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfLineOrderAttribute.h>
#include <ImfStringAttribute.h>
#include <ImfStringVectorAttribute.h>
#include <ImfVecAttribute.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>

namespace caustic {

namespace {

std::string number(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.10g", value);
    return buffer;
}

// "(a, b)", built by appending: "(" + a temporary makes GCC 12 warn falsely (bug 105329).
std::string pair(const std::string& a, const std::string& b)
{
    std::string text(1, '(');
    text += a;
    text += ", ";
    text += b;
    text += ')';
    return text;
}

std::string compressionName(Imf::Compression compression)
{
    switch (compression) {
        case Imf::NO_COMPRESSION:
            return "none";
        case Imf::RLE_COMPRESSION:
            return "rle";
        case Imf::ZIPS_COMPRESSION:
            return "zips";
        case Imf::ZIP_COMPRESSION:
            return "zip";
        case Imf::PIZ_COMPRESSION:
            return "piz";
        case Imf::PXR24_COMPRESSION:
            return "pxr24";
        case Imf::B44_COMPRESSION:
            return "b44";
        case Imf::B44A_COMPRESSION:
            return "b44a";
        case Imf::DWAA_COMPRESSION:
            return "dwaa";
        case Imf::DWAB_COMPRESSION:
            return "dwab";
        default:
            return "other (" + std::to_string(int(compression)) + ")";
    }
}

// The value of one attribute as text, for the types a caustic image (or any scanline EXR)
// has; other types are named only.
std::string attributeValue(const Imf::Attribute& attribute)
{
    if (const auto* a = dynamic_cast<const Imf::StringAttribute*>(&attribute)) return printableText(a->value());
    if (const auto* a = dynamic_cast<const Imf::DoubleAttribute*>(&attribute)) return number(a->value());
    if (const auto* a = dynamic_cast<const Imf::FloatAttribute*>(&attribute)) return number(a->value());
    if (const auto* a = dynamic_cast<const Imf::IntAttribute*>(&attribute)) return std::to_string(a->value());
    if (const auto* a = dynamic_cast<const Imf::Box2iAttribute*>(&attribute)) {
        const Imath::Box2i& box = a->value();
        return pair(std::to_string(box.min.x), std::to_string(box.min.y)) + " - " +
               pair(std::to_string(box.max.x), std::to_string(box.max.y));
    }
    if (const auto* a = dynamic_cast<const Imf::V2fAttribute*>(&attribute))
        return pair(number(a->value().x), number(a->value().y));
    if (const auto* a = dynamic_cast<const Imf::CompressionAttribute*>(&attribute)) return compressionName(a->value());
    if (const auto* a = dynamic_cast<const Imf::LineOrderAttribute*>(&attribute))
        return a->value() == Imf::INCREASING_Y ? "increasing y" : "other";
    if (const auto* a = dynamic_cast<const Imf::ChannelListAttribute*>(&attribute)) {
        std::string names;
        for (auto channel = a->value().begin(); channel != a->value().end(); ++channel) {
            if (!names.empty()) names += ' ';
            names += printableText(channel.name());
        }
        return names;
    }
    if (const auto* a = dynamic_cast<const Imf::StringVectorAttribute*>(&attribute)) {
        std::string joined;
        for (const std::string& text : a->value()) {
            if (!joined.empty()) joined += " | ";
            joined += printableText(text);
        }
        return joined;
    }
    return "(not shown)";
}

const char* pixelTypeName(Imf::PixelType type)
{
    switch (type) {
        case Imf::UINT:
            return "uint";
        case Imf::HALF:
            return "half";
        case Imf::FLOAT:
            return "float";
        default:
            return "other";
    }
}

}  // namespace

std::string describeExr(const std::filesystem::path& path)
{
    std::ostringstream out;
    out << "file      " << printableText(path.string()) << '\n';
    Imf::Header header;
    try {
        Imf::InputFile file(path.c_str());
        header = file.header();
    } catch (const std::exception& error) {
        throw ImageError(path.string() + ": cannot read OpenEXR file: " + error.what());
    }
    const ChannelImage image = readExr(path);
    out << "size      " << image.width << " x " << image.height << '\n';
    for (auto channel = header.channels().begin(); channel != header.channels().end(); ++channel) {
        const std::vector<float>& values = image.channels.at(channel.name());
        double sum = 0.0, smallest = std::numeric_limits<double>::infinity(), largest = -smallest;
        long long nonFinite = 0;
        for (const float value : values) {
            if (!std::isfinite(value)) {
                ++nonFinite;
                continue;
            }
            sum += value;
            smallest = std::min(smallest, double(value));
            largest = std::max(largest, double(value));
        }
        const long long finite = static_cast<long long>(values.size()) - nonFinite;
        out << "channel   " << printableText(channel.name()) << "  min " << (finite ? number(smallest) : "-")
            << "  mean " << (finite ? number(sum / double(finite)) : "-") << "  max "
            << (finite ? number(largest) : "-") << "  (" << pixelTypeName(channel.channel().type) << ")";
        if (nonFinite > 0) out << "  " << nonFinite << " values NaN or infinite";
        out << '\n';
    }
    bool textCopies = false;
    for (auto attribute = header.begin(); attribute != header.end(); ++attribute) {
        const std::string name = attribute.name();
        const std::string suffix = kTextCopySuffix;
        if (name.size() > suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0 &&
            header.find(name.substr(0, name.size() - suffix.size())) != header.end()) {
            textCopies = true;
            continue;
        }
        out << "header    " << printableText(name) << "  " << printableText(attribute.attribute().typeName()) << "  "
            << attributeValue(attribute.attribute()) << '\n';
    }
    if (textCopies)
        out << "note      each number NAME above is also stored as a string attribute NAME" << kTextCopySuffix
            << ", for tools that cannot read doubles\n";
    return out.str();
}

}  // namespace caustic
