#include "scene_vocabulary.h"

#include <algorithm>
#include <cctype>

namespace caustic {

namespace {

const std::string kSubsetNote = "not supported by caustic (the supported subset is in handouts/scene-format.md)";

const std::vector<std::string> kTransforms = {"translate", "scale", "rotate", "transform"};
const std::vector<std::string> kShapes = {"sphere", "square"};

// Every SBT geometry and light caustic leaves out; named so the message can say so.
const std::vector<std::string> kUnsupportedItems = {
    "trimesh", "polymesh", "cone", "cylinder", "box", "directional_light", "ambient_light", "spot_light", "area_light"};

std::vector<std::string> concat(std::vector<std::string> a, const std::vector<std::string>& b)
{
    a.insert(a.end(), b.begin(), b.end());
    return a;
}

std::string lowercase(std::string_view word)
{
    std::string out(word);
    for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return out;
}

// Optimal string alignment distance: Levenshtein plus adjacent transpositions, so that
// "fvo" is one edit from "fov" like the typist thinks it is.
std::size_t editDistance(const std::string& a, const std::string& b)
{
    std::vector<std::vector<std::size_t>> d(a.size() + 1, std::vector<std::size_t>(b.size() + 1));
    for (std::size_t i = 0; i <= a.size(); ++i) d[i][0] = i;
    for (std::size_t j = 0; j <= b.size(); ++j) d[0][j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t cost = a[i - 1] == b[j - 1] ? 0 : 1;
            d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + cost});
            if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) {
                d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
            }
        }
    }
    return d[a.size()][b.size()];
}

std::string joined(const std::vector<std::string>& words)
{
    std::string out;
    for (const std::string& word : words) out += (out.empty() ? "" : ", ") + word;
    return out;
}

}  // namespace

const Vocabulary& sceneItemWords()
{
    static const Vocabulary words{
        "scene item",
        concat(concat({"camera", "point_light"}, kShapes), kTransforms),
        {},
        kUnsupportedItems,
        {{"material", "a top-level 'material' is " + kSubsetNote + "; put 'material = { ... };' inside the shape"}}};
    return words;
}

const Vocabulary& childWords()
{
    static const Vocabulary words{
        "shape or transform",
        concat(kShapes, kTransforms),
        {},
        kUnsupportedItems,
        {{"camera", "a camera cannot be inside a transform; put it at the top level"},
         {"point_light", "a point_light cannot be inside a transform; put it at the top level"}}};
    return words;
}

const Vocabulary& cameraKeys()
{
    static const Vocabulary words{"camera key",
                                  {"position", "viewdir", "updir", "fov", "aspectratio"},
                                  {},
                                  {"look_at", "lookat", "quaternion"},
                                  {}};
    return words;
}

const Vocabulary& pointLightKeys()
{
    static const Vocabulary words{
        "point_light key",
        {"position", "color", "constant_attenuation_coeff", "linear_attenuation_coeff", "quadratic_attenuation_coeff"},
        {{"colour", "color"}},
        {},
        {}};
    return words;
}

const Vocabulary& shapeKeys()
{
    static const std::string unitShapes =
        " is not a key: spheres and squares are unit-sized at the origin; size and place them with "
        "scale(...) and translate(...)";
    static const Vocabulary words{"shape key",
                                  {"material"},
                                  {},
                                  {"name"},
                                  {{"radius", "'radius'" + unitShapes},
                                   {"center", "'center'" + unitShapes},
                                   {"centre", "'centre'" + unitShapes},
                                   {"position", "'position'" + unitShapes}}};
    return words;
}

const Vocabulary& materialKeys()
{
    static const Vocabulary words{"material key",
                                  {"diffuse", "reflective", "transmissive", "emissive", "index"},
                                  {},
                                  {"shininess", "specular", "ambient", "name"},
                                  {}};
    return words;
}

std::optional<std::string> canonicalWord(const Vocabulary& vocabulary, std::string_view word)
{
    for (const std::string& valid : vocabulary.valid) {
        if (valid == word) return valid;
    }
    for (const auto& [alias, canonical] : vocabulary.aliases) {
        if (alias == word) return canonical;
    }
    return std::nullopt;
}

std::string closestWord(const Vocabulary& vocabulary, std::string_view word)
{
    constexpr std::size_t kLongestTypo = 64;  // longer words are not typos; skip the O(n m) work
    if (word.size() > kLongestTypo) return "";
    const std::string lowered = lowercase(word);
    // Short words tolerate one edit, longer ones two: "fov" -> "foo" is a typo, "x" -> "fov" is not.
    const std::size_t tolerance = lowered.size() <= 4 ? 1 : 2;
    std::string best;
    std::size_t bestDistance = tolerance + 1;
    for (const std::string& valid : vocabulary.valid) {
        const std::size_t distance = editDistance(lowered, valid);
        if (distance < bestDistance) {
            best = valid;
            bestDistance = distance;
        }
    }
    return best;
}

std::string rejectionMessage(const Vocabulary& vocabulary, std::string_view word)
{
    for (const auto& [hinted, message] : vocabulary.hints) {
        if (hinted == word) return message;
    }
    std::string quoted(1, '\'');  // not "'" + temporary: GCC 12 -O3 warns falsely (bug 105329)
    quoted += word.substr(0, 40);
    quoted += word.size() > 40 ? "...'" : "'";
    if (std::find(vocabulary.unsupported.begin(), vocabulary.unsupported.end(), word) != vocabulary.unsupported.end()) {
        return vocabulary.what + " " + quoted + " is " + kSubsetNote;
    }
    const std::string suggestion = closestWord(vocabulary, word);
    if (!suggestion.empty()) {
        return "unknown " + vocabulary.what + " " + quoted + "; did you mean '" + suggestion + "'?";
    }
    return "unknown " + vocabulary.what + " " + quoted + "; expected one of " + joined(vocabulary.valid);
}

}  // namespace caustic
