#include "image_io.h"

#include <ImfChannelList.h>
#include <ImfDoubleAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfOutputFile.h>
#include <ImfStringAttribute.h>
#include <png.h>

#include <cmath>

namespace caustic {

namespace {

const char* const kMeanChannels[3] = {"R", "G", "B"};
const char* const kVarianceChannels[3] = {"variance.R", "variance.G", "variance.B"};

std::uint8_t toSrgb8(double linear)
{
    const double clamped = std::clamp(linear, 0.0, 1.0);
    const double encoded = clamped <= 0.0031308 ? 12.92 * clamped : 1.055 * std::pow(clamped, 1.0 / 2.4) - 0.055;
    return static_cast<std::uint8_t>(std::lround(255.0 * encoded));
}

}  // namespace

const std::vector<float>& ChannelImage::channel(const std::string& name, const std::string& file) const
{
    const auto found = channels.find(name);
    if (found == channels.end())
        throw ImageError(file + ": has no channel '" + name +
                         "' (caustic images need R, G, B and variance.R, variance.G, variance.B; "
                         "render it again with a caustic trace program)");
    return found->second;
}

void writeFilmExr(const std::filesystem::path& path, const Film& film, const ImageMetadata& metadata)
{
    const int w = film.width(), h = film.height();
    std::vector<float> planes[6];
    for (auto& plane : planes) plane.resize(std::size_t(w) * h);
    for (int y = 0; y < h; ++y) {
        for (int x = 0; x < w; ++x) {
            const PixelStatistics& pixel = film.pixel(x, y);
            const Radiance mean = pixel.mean(), variance = pixel.varianceOfMean();
            for (int c = 0; c < 3; ++c) {
                planes[c][std::size_t(y) * w + x] = static_cast<float>(mean[c]);
                planes[3 + c][std::size_t(y) * w + x] = static_cast<float>(variance[c]);
            }
        }
    }
    try {
        Imf::Header header(w, h);
        for (const auto& [name, value] : metadata.text) header.insert(name, Imf::StringAttribute(value));
        for (const auto& [name, value] : metadata.numbers) header.insert(name, Imf::DoubleAttribute(value));
        Imf::FrameBuffer frameBuffer;
        for (int c = 0; c < 6; ++c) {
            const char* name = c < 3 ? kMeanChannels[c] : kVarianceChannels[c - 3];
            header.channels().insert(name, Imf::Channel(Imf::FLOAT));
            frameBuffer.insert(name, Imf::Slice(Imf::FLOAT, reinterpret_cast<char*>(planes[c].data()), sizeof(float),
                                                sizeof(float) * w));
        }
        Imf::OutputFile file(path.c_str(), header);
        file.setFrameBuffer(frameBuffer);
        file.writePixels(h);
    } catch (const std::exception& error) {
        throw ImageError(path.string() + ": cannot write OpenEXR file: " + error.what());
    }
}

ChannelImage readExr(const std::filesystem::path& path)
{
    ChannelImage image;
    try {
        Imf::InputFile file(path.c_str());
        const Imath::Box2i window = file.header().dataWindow();
        image.width = window.max.x - window.min.x + 1;
        image.height = window.max.y - window.min.y + 1;
        Imf::FrameBuffer frameBuffer;
        for (auto channel = file.header().channels().begin(); channel != file.header().channels().end(); ++channel) {
            std::vector<float>& plane = image.channels[channel.name()];
            plane.resize(std::size_t(image.width) * image.height);
            char* base = reinterpret_cast<char*>(plane.data()) -
                         (std::ptrdiff_t(window.min.x) + std::ptrdiff_t(window.min.y) * image.width) * sizeof(float);
            frameBuffer.insert(channel.name(),
                               Imf::Slice(Imf::FLOAT, base, sizeof(float), sizeof(float) * image.width));
        }
        file.setFrameBuffer(frameBuffer);
        file.readPixels(window.min.y, window.max.y);
        for (auto attribute = file.header().begin(); attribute != file.header().end(); ++attribute) {
            if (const auto* text = dynamic_cast<const Imf::StringAttribute*>(&attribute.attribute()))
                image.metadata.text[attribute.name()] = text->value();
            else if (const auto* number = dynamic_cast<const Imf::DoubleAttribute*>(&attribute.attribute()))
                image.metadata.numbers[attribute.name()] = number->value();
        }
    } catch (const std::exception& error) {
        throw ImageError(path.string() + ": cannot read OpenEXR file: " + error.what());
    }
    return image;
}

void writePng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb)
{
    std::vector<std::uint8_t> bytes(rgb.size());
    for (std::size_t i = 0; i < rgb.size(); ++i) bytes[i] = toSrgb8(rgb[i]);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    image.width = static_cast<png_uint_32>(width);
    image.height = static_cast<png_uint_32>(height);
    image.format = PNG_FORMAT_RGB;
    if (!png_image_write_to_file(&image, path.c_str(), 0, bytes.data(), 0, nullptr))
        throw ImageError(path.string() + ": cannot write PNG: " + image.message);
}

void writePngPreview(const std::filesystem::path& path, const Film& film)
{
    std::vector<float> rgb(std::size_t(film.width()) * film.height() * 3);
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const Radiance mean = film.pixel(x, y).mean();
            for (int c = 0; c < 3; ++c) rgb[(std::size_t(y) * film.width() + x) * 3 + c] = float(mean[c]);
        }
    writePng(path, film.width(), film.height(), rgb);
}

}  // namespace caustic
