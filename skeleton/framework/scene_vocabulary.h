// The words the .ray subset knows, and what to tell a student who writes another one.
//
// Every place that accepts a name (a scene item, a camera key, a material key, ...) has a
// Vocabulary. Words of full SBT that caustic leaves out get a "not supported" message so
// students know their file is valid SBT but outside the subset; anything else gets the
// closest valid word as a suggestion, which catches most typos.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace caustic {

struct Vocabulary {
    std::string what;  // "material key", "scene item", ...
    std::vector<std::string> valid;  // canonical words
    std::vector<std::pair<std::string, std::string>> aliases;  // alias -> canonical word
    std::vector<std::string> unsupported;  // SBT words outside the subset
    std::vector<std::pair<std::string, std::string>> hints;  // word -> whole error message
};

const Vocabulary& sceneItemWords();  // top level of the file
const Vocabulary& childWords();  // inside a transform
const Vocabulary& cameraKeys();
const Vocabulary& pointLightKeys();
const Vocabulary& shapeKeys();  // inside sphere { } and square { }
const Vocabulary& materialKeys();

// The canonical word for `word` (resolving aliases), or nothing if it is not valid.
std::optional<std::string> canonicalWord(const Vocabulary& vocabulary, std::string_view word);

// The error message for a word that canonicalWord() rejected.
std::string rejectionMessage(const Vocabulary& vocabulary, std::string_view word);

// The valid word closest to `word` if it is close enough to be a likely typo, else "".
std::string closestWord(const Vocabulary& vocabulary, std::string_view word);

}  // namespace caustic
