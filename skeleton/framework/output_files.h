// Where a render's result goes: the -o path checked before the render starts, and the
// EXR and its PNG preview written so that the result is never lost or half-written.
#pragma once

#include "film.h"
#include "image_io.h"

#include <filesystem>
#include <stdexcept>
#include <string>

namespace caustic {

// Why `output` cannot take the result of rendering `scene`, or "" when it can: it must name
// a new or regular file ending in .exr (any case) that is neither the scene nor has its
// PNG preview land on the scene.
std::string outputPathProblem(const std::string& output, const std::string& scene);

// The PNG preview's path beside an EXR path: out/cornell.exr -> out/cornell.png.
std::filesystem::path previewPathFor(const std::filesystem::path& exr);

// Thrown when the result could be written neither to -o nor to the rescue file; what()
// gives both causes.
class ResultLostError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

struct WrittenResult {
    std::filesystem::path exr;  // where the EXR went: the -o path, or the rescue file
    bool rescued = false;  // true when -o could not be written
    std::string outputError;  // why -o could not be written (when rescued)
    std::filesystem::path png;
    std::string pngError;  // why the preview could not be written, or ""
};

// Writes the EXR to `output` (creating its directory); if that fails, to a rescue file in
// the temporary directory. Then the preview beside whichever was written. Throws
// ResultLostError when neither EXR could be written. Prints nothing: the caller reports
// what happened, once it has happened.
WrittenResult writeResult(const std::filesystem::path& output, const Film& film, const ImageMetadata& metadata,
                          bool withEstimateCounts);

}  // namespace caustic
