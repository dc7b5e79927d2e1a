// Pictures of a comparison, for a person: the two images side by side, where and how
// they differ. PNG files, small; the HTML report scales them up without smoothing.
#pragma once

#include "image_statistics.h"

#include <filesystem>

namespace caustic {

// An 8-bit preview of an image's mean radiance (clamped to [0, 1], sRGB).
void writePreviewPng(const std::filesystem::path& path, const ChannelImage& image);

// Per pixel, the signed relative difference of the luminance, (s - r) / r: red where the
// submission is brighter, blue where darker, full colour at +-`fullScale` (0.5: 50%).
void writeRelativeDifferencePng(const std::filesystem::path& path, const ChannelImage& submission,
                                const ChannelImage& reference, double fullScale = 0.5);

// Per block, its largest |z| over the channels as colour (red too bright, blue too dark,
// full colour at the critical value); rejected blocks are drawn with a yellow frame.
void writeBlockMapPng(const std::filesystem::path& path, const ReferenceStatistics& reference,
                      const Comparison& comparison);

}  // namespace caustic
