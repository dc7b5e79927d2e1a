#include "scene_lexer.h"

#include "scene_parser.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

namespace caustic {

namespace {

bool isDigit(char c)
{
    return c >= '0' && c <= '9';
}
bool isIdentifierStart(char c)
{
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
}
bool isIdentifierChar(char c)
{
    return isIdentifierStart(c) || isDigit(c);
}
bool isSpace(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}
bool isPunctuation(char c)
{
    return c == '{' || c == '}' || c == '(' || c == ')' || c == ';' || c == '=' || c == ',';
}

// Long tokens are cut in messages so one error stays one readable line.
std::string shorten(const std::string& text)
{
    constexpr std::size_t kMaxShown = 40;
    return text.size() <= kMaxShown ? text : text.substr(0, kMaxShown) + "...";
}

// Control characters and non-ASCII bytes are shown as \xNN: printing them raw could
// garble the terminal or hide what the offending character actually was.
std::string printable(const std::string& text)
{
    std::string out;
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte >= 0x20 && byte < 0x7f) {
            out += c;
        } else {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\x%02X", static_cast<unsigned>(byte));
            out += buffer;
        }
    }
    return out;
}

bool isNonAscii(char c)
{
    return static_cast<unsigned char>(c) >= 0x80;
}

// "bytes \xC2\xA0 (U+00A0)": the character at text[0], which is not ASCII. Shown as bytes
// (a terminal may draw a no-break space or a typographic quote like the real thing), with
// its code point when the bytes are UTF-8.
std::string describeNonAscii(std::string_view text)
{
    const auto lead = static_cast<unsigned char>(text[0]);
    const std::size_t length = lead >= 0xF0 ? 4 : lead >= 0xE0 ? 3 : lead >= 0xC0 ? 2 : 1;
    unsigned codePoint = length == 1 ? 0 : lead & (0x7Fu >> length);
    bool utf8 = length > 1 && length <= text.size();
    for (std::size_t k = 1; utf8 && k < length; ++k) {
        const auto byte = static_cast<unsigned char>(text[k]);
        utf8 = (byte & 0xC0u) == 0x80u;
        codePoint = (codePoint << 6) | (byte & 0x3Fu);
    }
    std::string description = "bytes " + printable(std::string(text.substr(0, utf8 ? length : 1)));
    if (utf8) {
        char buffer[16];
        std::snprintf(buffer, sizeof buffer, " (U+%04X)", codePoint);
        description += buffer;
    }
    return description;
}

}  // namespace

std::string describeToken(const Token& token)
{
    if (token.kind == TokenKind::End) return "end of file";
    if (token.kind == TokenKind::String) return printable(shorten(token.text));
    std::string quoted(1, '\'');  // not "'" + temporary: GCC 12 -O3 warns falsely (bug 105329)
    quoted += printable(shorten(token.text));
    quoted += '\'';
    return quoted;
}

SceneLexer::SceneLexer(std::string_view text, std::string fileLabel) : text_(text), file_(std::move(fileLabel)) {}

char SceneLexer::lookAhead(std::size_t n) const
{
    return pos_ + n < text_.size() ? text_[pos_ + n] : '\0';
}

void SceneLexer::advance()
{
    if (pos_ >= text_.size()) return;
    if (text_[pos_] == '\n') {
        ++line_;
        column_ = 1;
    } else {
        ++column_;
    }
    ++pos_;
}

void SceneLexer::fail(int line, int column, const std::string& message) const
{
    throw SceneParseError(SourceLocation{file_, line, column}, message);
}

SourceLocation SceneLexer::locationOf(const Token& token) const
{
    return SourceLocation{file_, token.line, token.column};
}

void SceneLexer::skipWhitespaceAndComments()
{
    for (;;) {
        if (pos_ >= text_.size()) return;
        const char c = current();
        if (isSpace(c)) {
            advance();
        } else if (c == '/' && lookAhead(1) == '/') {
            while (pos_ < text_.size() && current() != '\n') advance();
        } else if (c == '/' && lookAhead(1) == '*') {
            const int line = line_, column = column_;
            advance();
            advance();
            while (pos_ < text_.size() && !(current() == '*' && lookAhead(1) == '/')) advance();
            if (pos_ >= text_.size()) {
                fail(line, column, "unterminated /* comment: no closing */ before the end of file");
            }
            advance();
            advance();
        } else {
            return;
        }
    }
}

std::string SceneLexer::readWord()
{
    std::string word;
    while (pos_ < text_.size() && !isSpace(current()) && !isPunctuation(current())) {
        word += current();
        advance();
    }
    if (word.empty() && pos_ < text_.size()) {  // a lone punctuation character
        word += current();
        advance();
    }
    return word;
}

void SceneLexer::readHeader()
{
    skipWhitespaceAndComments();
    int line = line_, column = column_;
    if (pos_ >= text_.size()) {
        fail(line, column, "expected the header 'SBT-raytracer 1.0', found an empty file");
    }
    const std::string magic = readWord();
    if (magic != "SBT-raytracer") {
        fail(line, column,
             "expected the header 'SBT-raytracer 1.0' at the start of the file, found '" + printable(shorten(magic)) +
                 "'");
    }
    skipWhitespaceAndComments();
    line = line_;
    column = column_;
    if (pos_ >= text_.size()) {
        fail(line, column, "unexpected end of file: expected '1.0' after 'SBT-raytracer'");
    }
    const std::string version = readWord();
    if (version != "1.0") {
        fail(line, column, "expected version '1.0' after 'SBT-raytracer', found '" + printable(shorten(version)) + "'");
    }
}

const Token& SceneLexer::peek()
{
    if (!hasLookahead_) {
        lookahead_ = lexToken();
        hasLookahead_ = true;
    }
    return lookahead_;
}

Token SceneLexer::next()
{
    peek();
    hasLookahead_ = false;
    return std::move(lookahead_);
}

Token SceneLexer::lexToken()
{
    skipWhitespaceAndComments();
    Token token;
    token.line = line_;
    token.column = column_;
    if (pos_ >= text_.size()) return token;  // End

    const char c = current();
    const bool signedNumber =
        (c == '-' || c == '+') && (isDigit(lookAhead(1)) || (lookAhead(1) == '.' && isDigit(lookAhead(2))));
    if (isDigit(c) || (c == '.' && isDigit(lookAhead(1))) || signedNumber) {
        return lexNumber(token.line, token.column);
    }

    if (isIdentifierStart(c)) {
        token.kind = TokenKind::Identifier;
        while (pos_ < text_.size() && isIdentifierChar(current())) {
            token.text += current();
            advance();
        }
        // "caméra" must not read as the unknown word "cam" followed by junk.
        if (isNonAscii(current())) {
            const int line = line_, column = column_;
            const std::string_view rest = text_.substr(pos_);
            std::string word = token.text;
            while (pos_ < text_.size() && (isIdentifierChar(current()) || isNonAscii(current()))) {
                word += current();
                advance();
            }
            fail(line, column,
                 "the name '" + printable(shorten(word)) + "' has a non-ASCII character here (" +
                     describeNonAscii(rest) + "): names in a .ray file are ASCII letters, digits and '_'");
        }
        return token;
    }

    if (c == '"') {
        token.kind = TokenKind::String;
        token.text += c;
        advance();
        while (pos_ < text_.size() && current() != '"' && current() != '\n') {
            token.text += current();
            advance();
        }
        if (current() != '"') {
            fail(token.line, token.column, "unterminated string: no closing '\"' on this line");
        }
        token.text += current();
        advance();
        return token;
    }

    if (isNonAscii(c)) {
        fail(token.line, token.column,
             "a non-ASCII character (" + describeNonAscii(text_.substr(pos_)) +
                 ") outside a comment: a .ray file is ASCII outside comments; retype this character (text pasted "
                 "from a web page or a word processor often brings typographic quotes, dashes or no-break spaces)");
    }
    // Punctuation, and any other single character: the parser names it in its message.
    token.kind = TokenKind::Symbol;
    token.text = std::string(1, c);
    advance();
    return token;
}

Token SceneLexer::lexNumber(int line, int column)
{
    const std::size_t start = pos_;
    if (current() == '-' || current() == '+') advance();
    while (isDigit(current())) advance();
    if (current() == '.') {
        advance();
        while (isDigit(current())) advance();
    }
    if ((current() == 'e' || current() == 'E') &&
        (isDigit(lookAhead(1)) || ((lookAhead(1) == '-' || lookAhead(1) == '+') && isDigit(lookAhead(2))))) {
        advance();
        if (current() == '-' || current() == '+') advance();
        while (isDigit(current())) advance();
    }
    // "1.0.0", "2x" or "1e" are typos, not a number followed by something else.
    if (isIdentifierChar(current()) || current() == '.') {
        while (isIdentifierChar(current()) || current() == '.') advance();
        fail(line, column,
             "malformed number '" + printable(shorten(std::string(text_.substr(start, pos_ - start)))) + "'");
    }

    Token token;
    token.kind = TokenKind::Number;
    token.line = line;
    token.column = column;
    token.text = std::string(text_.substr(start, pos_ - start));
    // from_chars does not accept a leading '+'; the sign is applied by hand instead.
    const char* first = token.text.data();
    const char* last = first + token.text.size();
    const bool negative = *first == '-';
    if (*first == '-' || *first == '+') ++first;
    double value = 0.0;
    const auto [end, error] = std::from_chars(first, last, value);
    if (error != std::errc() || end != last || !std::isfinite(value)) {
        fail(line, column,
             "number '" + shorten(token.text) + "' is out of the range of a double (too large or too small)");
    }
    token.number = negative ? -value : value;
    return token;
}

}  // namespace caustic
