// What `trace --info FILE.exr` prints: a caustic image's size, channels and whole header,
// readable by a student and by a script.
//
// The header's numbers are OpenEXR double attributes, which some tools cannot read (the
// common Python binding gives None); this needs nothing but the trace program itself.
#pragma once

#include <filesystem>
#include <string>

namespace caustic {

// The description, one fact per line:
//   file      out/cornell.exr
//   size      256 x 256
//   channel   R  min 0  mean 0.4137  max 15  (float)
//   ...
//   header    spp  double  256
// Header lines are "header NAME TYPE VALUE" (NAME has no spaces; VALUE is the rest of the
// line, with control characters written as \xNN). The NAME.text copy of each number is
// left out (the line says so once). Throws ImageError when the file cannot be read.
std::string describeExr(const std::filesystem::path& path);

}  // namespace caustic
