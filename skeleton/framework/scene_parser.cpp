// A recursive-descent parser for the .ray subset in handouts/scene-format.md.
//
// Tokens come from scene_lexer.h, typed values from scene_reader.h, the accepted names from
// scene_vocabulary.h and the contents of camera, point_light and material blocks from
// scene_blocks.h; this file holds the structure of a scene: items, transforms and shapes.
#include "scene_parser.h"

#include "scene_blocks.h"
#include "scene_reader.h"
#include "terminal_text.h"

#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <fstream>
#include <sstream>
#include <system_error>

namespace caustic {

namespace {

constexpr int kMaxNesting = 256;  // deeper nesting is a mistake; also bounds the recursion
constexpr double kSingularTolerance = 1e-10;
const std::string kSceneItemList =
    "a scene item (camera, point_light, sphere, square, translate, scale, rotate, transform)";
const std::string kChildList = "a shape (sphere, square) or a transform (translate, scale, rotate, transform)";

std::string formatLocation(const SourceLocation& where)
{
    if (where.line <= 0) return where.file;
    return where.file + ":" + std::to_string(where.line) + ":" + std::to_string(where.column);
}

bool allFinite(const glm::dmat4& m)
{
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(m[c][r])) return false;
        }
    }
    return true;
}

// The determinant of the rows scaled to unit length (Hadamard's ratio) is +-1 for a rotation
// or any scale and 0 for a flattening matrix, so one tolerance fits every size of scene.
bool nearlySingular(const glm::dmat4& m)
{
    glm::dvec3 rows[3];
    for (int r = 0; r < 3; ++r) {
        const glm::dvec3 row(m[0][r], m[1][r], m[2][r]);
        if (isZero(row)) return true;
        rows[r] = safeNormalize(row);
    }
    return !(std::abs(glm::dot(rows[0], glm::cross(rows[1], rows[2]))) > kSingularTolerance);
}

// The renderer inverts objectToWorld (rays to object space, normals by the inverse
// transpose); an extreme scale can make that overflow even when the matrix is fine.
bool invertible(const glm::dmat4& m)
{
    const double det = glm::determinant(m);
    return std::isnormal(det) && allFinite(glm::inverse(m));
}

class Parser {
public:
    Parser(std::string_view text, const std::string& fileLabel) : reader_(text, fileLabel) { scene_.file = fileLabel; }

    SceneDescription parse()
    {
        reader_.readHeader();
        while (reader_.peek().kind != TokenKind::End) parseItem();
        return std::move(scene_);
    }

private:
    void parseItem()
    {
        const Token word = reader_.next();
        // A stray ')' at the top level is the commonest slip in nested transforms.
        if (word.kind == TokenKind::Symbol && word.text == ")")
            reader_.fail(word, "unexpected ')': this line closes more parentheses than were opened; remove one");
        if (word.kind != TokenKind::Identifier) reader_.failExpected(word, kSceneItemList);
        const auto item = canonicalWord(sceneItemWords(), word.text);
        if (!item) reader_.fail(word, rejectionMessage(sceneItemWords(), word.text));
        if (*item == "camera") {
            if (scene_.cameraGiven) {
                reader_.fail(word, "a scene has at most one camera; the first is at " + positionText(firstCamera_));
            }
            scene_.camera = readCameraBlock(reader_, word);
            scene_.cameraGiven = true;
            firstCamera_ = word;
        } else if (*item == "point_light") {
            scene_.pointLights.push_back(readPointLightBlock(reader_, word));
        } else {
            parseNode(word, glm::dmat4(1.0), 0);
        }
        if (isSymbol(reader_.peek(), ';')) reader_.next();
    }

    // A shape or a transform whose keyword has been read; toWorld is what encloses it.
    void parseNode(const Token& word, const glm::dmat4& toWorld, int depth)
    {
        if (word.text == "sphere") {
            parseShape(word, ShapeKind::Sphere, toWorld);
        } else if (word.text == "square") {
            parseShape(word, ShapeKind::Square, toWorld);
        } else {
            parseTransform(word, toWorld, depth);
        }
    }

    double parseScaleFactor(const std::string& what)
    {
        const Token start = reader_.peek();
        const double factor = reader_.readNumber(what);
        if (factor == 0.0) reader_.fail(start, "scale factor 0 flattens the shape; not supported");
        if (factor < 0.0) {
            reader_.fail(start, "negative scale factor " + formatNumber(factor) + " mirrors the shape; not supported");
        }
        return factor;
    }

    double parseArgument(const Token& keyword, const std::string& what)
    {
        const std::string described = "the " + what + " of '" + keyword.text + "'";
        const double value = reader_.readNumber(described);
        reader_.expectSymbol(',', "after " + described);
        return value;
    }

    void parseTransform(const Token& keyword, const glm::dmat4& toWorld, int depth)
    {
        if (depth >= kMaxNesting) {
            reader_.fail(keyword, "transforms are nested more than " + std::to_string(kMaxNesting) + " deep");
        }
        reader_.expectSymbol('(', "after '" + keyword.text + "'");
        glm::dmat4 local(1.0);
        if (keyword.text == "translate") {
            const double x = parseArgument(keyword, "x offset");
            const double y = parseArgument(keyword, "y offset");
            const double z = parseArgument(keyword, "z offset");
            local = glm::translate(glm::dmat4(1.0), glm::dvec3(x, y, z));
        } else if (keyword.text == "scale") {
            glm::dvec3 factors(parseScaleFactor("the scale factor of 'scale'"));
            reader_.expectSymbol(',', "after the scale factor of 'scale'");
            // scale(s, child) or scale(sx, sy, sz, child): a second number means per axis.
            if (reader_.peek().kind == TokenKind::Number || isNonFiniteWord(reader_.peek())) {
                factors.y = parseScaleFactor("the y scale factor of 'scale'");
                reader_.expectSymbol(',', "after the y scale factor of 'scale'");
                factors.z = parseScaleFactor("the z scale factor of 'scale'");
                reader_.expectSymbol(',', "after the z scale factor of 'scale'");
            }
            local = glm::scale(glm::dmat4(1.0), factors);
        } else if (keyword.text == "rotate") {
            const Token axisStart = reader_.peek();
            glm::dvec3 axis;
            axis.x = parseArgument(keyword, "axis x");
            axis.y = parseArgument(keyword, "axis y");
            axis.z = parseArgument(keyword, "axis z");
            if (isZero(axis)) reader_.fail(axisStart, "the rotation axis must not be (0, 0, 0)");
            const double angle = parseArgument(keyword, "angle (radians)");
            local = glm::rotate(glm::dmat4(1.0), angle, safeNormalize(axis));
        } else {
            local = parseMatrixRows(keyword);
        }

        const glm::dmat4 composed = toWorld * local;  // outside-in: world = T_outer * T_inner
        if (!allFinite(composed)) {
            reader_.fail(keyword, "the accumulated transform overflows (a number is too large)");
        }
        if (nearlySingular(composed)) {
            reader_.fail(keyword, "the accumulated transform is singular: it flattens the shape");
        }
        if (!invertible(composed)) {
            reader_.fail(keyword,
                         "the accumulated transform cannot be inverted in double "
                         "precision (a scale is too small or too large)");
        }

        const Token child = reader_.next();
        if (child.kind != TokenKind::Identifier) {
            reader_.failExpected(child, kChildList + " inside '" + keyword.text + "'");
        }
        if (!canonicalWord(childWords(), child.text)) {
            reader_.fail(child, rejectionMessage(childWords(), child.text));
        }
        parseNode(child, composed, depth + 1);

        const Token close = reader_.next();
        const std::string expected = "')' to close '" + keyword.text + "' opened at " + positionText(keyword);
        if (isSymbol(close, ',')) {
            reader_.fail(close, "expected " + expected + ", found ','; a transform wraps exactly one child");
        }
        if (!isSymbol(close, ')')) reader_.failExpected(close, expected);
    }

    // transform((r0), (r1), (r2), (r3), child): the four tuples are the matrix ROWS.
    glm::dmat4 parseMatrixRows(const Token& keyword)
    {
        std::array<std::array<double, 4>, 4> rows{};
        Token lastRowStart;
        for (int r = 0; r < 4; ++r) {
            const std::string what = "row " + std::to_string(r + 1) + " of 'transform'";
            rows[r] = reader_.readRow(what, lastRowStart);
            reader_.expectSymbol(',', "after " + what);
        }
        if (rows[3] != std::array<double, 4>{0.0, 0.0, 0.0, 1.0}) {
            reader_.fail(lastRowStart,
                         "the last row of a 'transform' matrix must be (0, 0, 0, 1); "
                         "projective transforms are not supported");
        }
        glm::dmat4 m(1.0);
        for (int r = 0; r < 4; ++r) {
            for (int c = 0; c < 4; ++c) m[c][r] = rows[r][c];  // glm: m[column][row]
        }
        if (nearlySingular(m)) {
            reader_.fail(keyword,
                         "the 'transform' matrix is singular (or nearly so): it "
                         "flattens the shape");
        }
        if (glm::determinant(glm::dmat3(m)) < 0.0) {
            reader_.fail(keyword,
                         "the 'transform' matrix has a negative determinant: it mirrors "
                         "the shape; not supported");
        }
        return m;
    }

    void parseShape(const Token& keyword, ShapeKind kind, const glm::dmat4& toWorld)
    {
        ShapeDescription shape;
        shape.kind = kind;
        shape.objectToWorld = toWorld;
        shape.where = reader_.locationOf(keyword);
        reader_.readBlock(keyword, "after '" + keyword.text + "'", shapeKeys(),
                          [&](const std::string&, const Token& key) {
                              shape.material = readMaterialBlock(reader_, key, kind);
                              return false;
                          });
        scene_.shapes.push_back(shape);
    }

    SceneReader reader_;
    SceneDescription scene_;
    Token firstCamera_;  // for the "at most one camera" message
};

}  // namespace

SceneParseError::SceneParseError(const SourceLocation& where, const std::string& message)
    : std::runtime_error(formatLocation(where) + ": " + message), where_(where)
{
}

SceneDescription parseSceneText(std::string_view text, const std::string& fileLabel)
{
    // Editors on Windows start UTF-8 files with a byte-order mark: skipped, so that line 1
    // reads as it looks (columns count from after it).
    constexpr std::string_view kUtf8Bom = "\xEF\xBB\xBF";
    if (text.substr(0, kUtf8Bom.size()) == kUtf8Bom) text.remove_prefix(kUtf8Bom.size());
    if (text.substr(0, 2) == "\xFF\xFE" || text.substr(0, 2) == "\xFE\xFF")
        throw SceneParseError(SourceLocation{fileLabel, 1, 1},
                              "this file is UTF-16 text (it starts with a UTF-16 byte-order mark); save it as "
                              "UTF-8 or plain ASCII");
    return Parser(text, fileLabel).parse();
}

SceneDescription parseSceneFile(const std::filesystem::path& path)
{
    // Messages show the name with control characters escaped (terminal_text.h).
    const std::string label = printableText(path.string());
    auto cannotOpen = [&](const std::string& reason) {
        return SceneParseError(SourceLocation{label, 0, 0}, "cannot open scene file: " + reason);
    };
    std::error_code error;
    const auto status = std::filesystem::status(path, error);
    if (status.type() == std::filesystem::file_type::not_found) throw cannotOpen("no such file");
    if (error) throw cannotOpen(error.message());
    if (std::filesystem::is_directory(status)) throw cannotOpen("it is a directory");

    errno = 0;
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        throw cannotOpen(errno != 0 ? std::generic_category().message(errno) : "it could not be opened for reading");
    }
    std::ostringstream contents;
    contents << in.rdbuf();
    if (in.bad()) throw cannotOpen("reading it failed");
    return parseSceneText(contents.str(), label);
}

}  // namespace caustic
