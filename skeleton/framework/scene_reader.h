// Reads typed values (numbers, vectors, key blocks) from the token stream, with the
// error messages every part of the .ray grammar shares.
//
// scene_parser.cpp says *what* comes where in a scene; this layer says how one number, one
// "(x, y, z)" or one "{ key = value; ... }" is read, so the messages for a missing ',' or
// ';' read the same everywhere and always point at the offending token.
#pragma once

#include "scene_lexer.h"
#include "scene_vocabulary.h"

#include <glm/glm.hpp>

#include <array>
#include <functional>
#include <string>
#include <string_view>

namespace caustic {

bool isSymbol(const Token& token, char symbol);
bool isNonFiniteWord(const Token& token);  // nan, inf, infinity in any case
std::string positionText(const Token& token);  // "line:col", for "opened at ..." notes
std::string formatNumber(double value);  // enough digits to tell 1 from 1 + 1e-9
std::string formatVector(const glm::dvec3& v);
bool isZero(const glm::dvec3& v);
glm::dvec3 safeNormalize(const glm::dvec3& v);  // v nonzero and finite; cannot overflow

class SceneReader {
public:
    // handleValue(canonicalKey, keyToken) reads one value after "key =" and returns whether
    // a ';' must follow it.
    using ValueHandler = std::function<bool(const std::string& key, const Token& keyToken)>;

    SceneReader(std::string_view text, std::string fileLabel) : lexer_(text, std::move(fileLabel)) {}

    void readHeader() { lexer_.readHeader(); }
    const Token& peek() { return lexer_.peek(); }
    Token next() { return lexer_.next(); }
    SourceLocation locationOf(const Token& token) const { return lexer_.locationOf(token); }

    [[noreturn]] void fail(const Token& token, const std::string& message) const;
    // "expected X, found Y", or "unexpected end of file; expected X" at the end.
    [[noreturn]] void failExpected(const Token& found, const std::string& expected) const;

    Token expectSymbol(char symbol, const std::string& context);  // context: "after ..."
    double readNumber(const std::string& what);
    // "(x, y, z)"; start receives the '(' so that range errors can point at the vector.
    glm::dvec3 readVector(const std::string& what, Token& start);
    std::array<double, 4> readRow(const std::string& what, Token& start);  // "(a, b, c, d)"

    // "{ key = value; ... }" with the keys of `keys`, each at most once. A value for which
    // handleValue returns false (a nested block) may be followed by an optional ';'.
    void readBlock(const Token& owner, const std::string& openContext, const Vocabulary& keys,
                   const ValueHandler& handleValue);

private:
    template <std::size_t N>
    std::array<double, N> readTuple(const std::string& what, Token& start);

    SceneLexer lexer_;
};

}  // namespace caustic
