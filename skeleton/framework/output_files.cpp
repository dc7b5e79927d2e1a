#include "output_files.h"

#include <unistd.h>
#include <algorithm>
#include <cctype>

namespace caustic {

namespace {

bool endsWithExr(const std::string& path)
{
    if (path.size() < 4) return false;
    std::string extension = path.substr(path.size() - 4);
    std::transform(extension.begin(), extension.end(), extension.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return extension == ".exr";
}

bool sameFile(const std::filesystem::path& a, const std::filesystem::path& b)
{
    std::error_code error;
    if (std::filesystem::exists(a, error) && std::filesystem::exists(b, error))
        return std::filesystem::equivalent(a, b, error);
    return std::filesystem::weakly_canonical(a, error) == std::filesystem::weakly_canonical(b, error);
}

}  // namespace

std::filesystem::path previewPathFor(const std::filesystem::path& exr)
{
    std::filesystem::path png = exr;
    png.replace_extension(".png");
    return png;
}

std::string outputPathProblem(const std::string& output, const std::string& scene)
{
    if (output.empty()) return "-o needs a file name ending in .exr, e.g. -o out/cornell.exr";
    const std::filesystem::path path(output);
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (std::filesystem::is_directory(status) || output.back() == '/')
        return "-o " + output + " is a directory; give a file name ending in .exr, e.g. -o " +
               (path / "image.exr").lexically_normal().string();
    if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status))
        return "-o " + output +
               " is not a regular file (a device, a pipe or a socket); the result is written as a new file "
               "ending in .exr, with a PNG preview beside it";
    if (sameFile(path, scene)) return "-o " + output + " is the scene file itself: writing would overwrite the scene";
    if (sameFile(previewPathFor(path), scene))
        return "-o " + output + ": its PNG preview, " + previewPathFor(path).string() +
               ", would overwrite the scene file";
    if (!endsWithExr(output)) {
        std::string message = "-o " + output +
                              ": the result is an OpenEXR file, and its name must end in .exr (the PNG "
                              "preview is written beside it, with .png)";
        if (path.has_extension() && path.extension() != ".")
            message += "; did you mean -o " + std::filesystem::path(path).replace_extension(".exr").string() + "?";
        return message;
    }
    return "";
}

WrittenResult writeResult(const std::filesystem::path& output, const Film& film, const ImageMetadata& metadata,
                          bool withEstimateCounts)
{
    WrittenResult result;
    try {
        if (output.has_parent_path()) {
            std::error_code error;
            std::filesystem::create_directories(output.parent_path(), error);
            if (error)
                throw std::runtime_error(output.string() + ": cannot create its directory " +
                                         output.parent_path().string() + ": " + error.message());
        }
        writeFilmExr(output, film, metadata, withEstimateCounts);
        result.exr = output;
    } catch (const std::exception& outputError) {
        result.rescued = true;
        result.outputError = outputError.what();
        std::filesystem::path rescue = "caustic-rescued-" + std::to_string(getpid()) + ".exr";
        try {
            rescue = std::filesystem::temp_directory_path() / rescue;
            writeFilmExr(rescue, film, metadata, withEstimateCounts);
            result.exr = rescue;
        } catch (const std::exception& rescueError) {
            throw ResultLostError(std::string("the render could not be saved, so it is lost: ") + outputError.what() +
                                  "; and saving it as " + rescue.string() +
                                  " instead failed too: " + rescueError.what());
        }
    }
    result.png = previewPathFor(result.exr);
    try {
        writePngPreview(result.png, film);
    } catch (const std::exception& pngError) {
        result.pngError = pngError.what();
    }
    return result;
}

}  // namespace caustic
