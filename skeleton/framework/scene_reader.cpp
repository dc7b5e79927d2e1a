#include "scene_reader.h"

#include "scene_parser.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

namespace caustic {

bool isSymbol(const Token& token, char symbol)
{
    return token.kind == TokenKind::Symbol && token.text.size() == 1 && token.text[0] == symbol;
}

bool isNonFiniteWord(const Token& token)
{
    if (token.kind != TokenKind::Identifier || token.text.size() > 8) return false;
    std::string word = token.text;
    for (char& c : word) c = static_cast<char>(c | 0x20);  // ASCII lowercase; identifiers are ASCII
    return word == "nan" || word == "inf" || word == "infinity";
}

std::string positionText(const Token& token)
{
    return std::to_string(token.line) + ":" + std::to_string(token.column);
}

std::string formatNumber(double value)
{
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.12g", value);
    return buffer;
}

std::string formatVector(const glm::dvec3& v)
{
    std::string text(1, '(');  // not "(" + temporary: GCC 12 -O3 warns falsely (bug 105329)
    text += formatNumber(v.x) + ", " + formatNumber(v.y) + ", " + formatNumber(v.z) + ")";
    return text;
}

bool isZero(const glm::dvec3& v)
{
    return v.x == 0.0 && v.y == 0.0 && v.z == 0.0;
}

// Divides by the largest component first so that squaring cannot overflow or underflow.
glm::dvec3 safeNormalize(const glm::dvec3& v)
{
    const double largest = std::max(std::abs(v.x), std::max(std::abs(v.y), std::abs(v.z)));
    return glm::normalize(v / largest);
}

void SceneReader::fail(const Token& token, const std::string& message) const
{
    throw SceneParseError(lexer_.locationOf(token), message);
}

void SceneReader::failExpected(const Token& found, const std::string& expected) const
{
    if (found.kind == TokenKind::End) fail(found, "unexpected end of file; expected " + expected);
    fail(found, "expected " + expected + ", found " + describeToken(found));
}

Token SceneReader::expectSymbol(char symbol, const std::string& context)
{
    Token token = lexer_.next();
    if (!isSymbol(token, symbol)) {
        const char quoted[] = {'\'', symbol, '\'', ' ', '\0'};
        failExpected(token, quoted + context);
    }
    return token;
}

double SceneReader::readNumber(const std::string& what)
{
    const Token token = lexer_.next();
    if (token.kind == TokenKind::Number) return token.number;
    // The lexer never produces a non-finite Number, so "nan", "inf" and "-inf" end up here.
    const bool sign = isSymbol(token, '-') || isSymbol(token, '+');
    if (isNonFiniteWord(token) || (sign && isNonFiniteWord(lexer_.peek()))) {
        fail(token, "expected a number for " + what + ", found " + describeToken(token) +
                        ": NaN and infinity are not allowed");
    }
    failExpected(token, "a number for " + what);
}

template <std::size_t N>
std::array<double, N> SceneReader::readTuple(const std::string& what, Token& start)
{
    start = expectSymbol('(', "to start " + what);
    std::array<double, N> values{};
    for (std::size_t i = 0; i < N; ++i) {
        const std::string component = "component " + std::to_string(i + 1) + " of " + what;
        values[i] = readNumber(component);
        if (i + 1 < N) expectSymbol(',', "after " + component);
    }
    expectSymbol(')', "after the last component of " + what + " (it has exactly " + std::to_string(N) + ")");
    return values;
}

glm::dvec3 SceneReader::readVector(const std::string& what, Token& start)
{
    const auto v = readTuple<3>(what, start);
    return {v[0], v[1], v[2]};
}

std::array<double, 4> SceneReader::readRow(const std::string& what, Token& start)
{
    return readTuple<4>(what, start);
}

void SceneReader::readBlock(const Token& owner, const std::string& openContext, const Vocabulary& keys,
                            const ValueHandler& handleValue)
{
    expectSymbol('{', openContext);
    std::set<std::string> seen;
    for (;;) {
        const Token key = lexer_.next();
        if (isSymbol(key, '}')) return;
        const std::string closing = "'}' to close '" + owner.text + "' opened at " + positionText(owner);
        if (key.kind != TokenKind::Identifier) {
            failExpected(key, "a " + keys.what + " or " + closing);
        }
        // A scene item here almost always means the '}' was forgotten, not a misspelt key.
        if (!canonicalWord(keys, key.text) && canonicalWord(sceneItemWords(), key.text)) {
            failExpected(key, closing);
        }
        const auto canonical = canonicalWord(keys, key.text);
        if (!canonical) fail(key, rejectionMessage(keys, key.text));
        if (!seen.insert(*canonical).second) {
            fail(key, "duplicate " + keys.what + " '" + key.text + "' in '" + owner.text +
                          "'; each key may appear at most once");
        }
        expectSymbol('=', "after '" + key.text + "'");
        if (handleValue(*canonical, key)) {
            expectSymbol(';', "after the value of '" + key.text + "'");
        } else if (isSymbol(lexer_.peek(), ';')) {
            lexer_.next();
        }
    }
}

}  // namespace caustic
