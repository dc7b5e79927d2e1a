// Reads the subset of the SBT-raytracer 1.0 ".ray" format that caustic's scenes use.
// The supported subset is documented in handouts/scene-format.md.
#pragma once

#include "scene_description.h"

#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

namespace caustic {

// Thrown for anything the parser does not accept. what() is "file:line:col: message",
// where the message says what was expected and, where it helps, how to fix it.
class SceneParseError : public std::runtime_error {
public:
    SceneParseError(const SourceLocation& where, const std::string& message);
    const SourceLocation& where() const { return where_; }

private:
    SourceLocation where_;
};

// Parses a whole scene file. Throws SceneParseError (also when the file cannot be read).
SceneDescription parseSceneFile(const std::filesystem::path& path);

// Parses scene text held in memory; fileLabel names it in error messages.
SceneDescription parseSceneText(std::string_view text, const std::string& fileLabel);

}  // namespace caustic
