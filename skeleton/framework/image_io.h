// Reading and writing caustic's images.
//
// The OpenEXR file is the result the grader trusts: channels R, G, B hold each pixel's
// mean linear radiance; variance.R, variance.G, variance.B hold the variance of that mean
// (estimated from the pixel's independent estimates). The header records how the image was
// made (scene, spp, seed, method, build id, seconds, ...). The PNG is only a preview.
#pragma once

#include "film.h"

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace caustic {

class ImageError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Header attributes beyond the channels. Numbers are stored as OpenEXR double attributes.
struct ImageMetadata {
    std::map<std::string, std::string> text;
    std::map<std::string, double> numbers;
};

// A decoded EXR: named float channels of width * height values, row-major, top row first.
struct ChannelImage {
    int width = 0;
    int height = 0;
    std::map<std::string, std::vector<float>> channels;
    ImageMetadata metadata;

    const std::vector<float>& channel(const std::string& name, const std::string& file) const;
};

void writeFilmExr(const std::filesystem::path& path, const Film& film, const ImageMetadata& metadata);
ChannelImage readExr(const std::filesystem::path& path);

// Writes an 8-bit sRGB PNG of the mean, clamped to [0, 1] (a preview, not data).
void writePngPreview(const std::filesystem::path& path, const Film& film);

// The same from interleaved linear RGB values, width * height * 3 of them.
void writePng(const std::filesystem::path& path, int width, int height, const std::vector<float>& rgb);

}  // namespace caustic
