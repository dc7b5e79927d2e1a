// Splits .ray scene text into tokens for scene_parser.cpp.
//
// The lexer only knows the shape of words, numbers and punctuation; what they mean is the
// parser's business. It never reads past the end of the text and reports every character
// it cannot make sense of as a SceneParseError, so no input can make it misbehave.
#pragma once

#include "scene_description.h"

#include <string>
#include <string_view>

namespace caustic {

enum class TokenKind {
    Identifier,  // [A-Za-z_][A-Za-z0-9_]*
    Number,  // optional sign, digits, optional fraction and exponent; always finite
    String,  // "..." on one line; never valid in the subset, kept for clear messages
    Symbol,  // one punctuation character: { } ( ) ; = , or anything else unexpected
    End,  // end of the text
};

struct Token {
    TokenKind kind = TokenKind::End;
    std::string text;  // as written (strings keep their quotes)
    double number = 0.0;  // the value of a Number token
    int line = 0;  // 1-based
    int column = 0;  // 1-based, in bytes
};

// How a token is named in error messages: 'camera', "abc", end of file.
std::string describeToken(const Token& token);

class SceneLexer {
public:
    SceneLexer(std::string_view text, std::string fileLabel);

    // Checks the "SBT-raytracer 1.0" header; call once, before the first peek()/next().
    void readHeader();

    const Token& peek();  // the next token, without consuming it
    Token next();  // the next token, consumed

    SourceLocation locationOf(const Token& token) const;
    const std::string& fileLabel() const { return file_; }

private:
    void skipWhitespaceAndComments();
    Token lexToken();
    Token lexNumber(int line, int column);
    std::string readWord();  // a run of characters up to whitespace or punctuation
    char current() const { return pos_ < text_.size() ? text_[pos_] : '\0'; }
    char lookAhead(std::size_t n) const;
    void advance();  // one character, keeping line and column up to date
    [[noreturn]] void fail(int line, int column, const std::string& message) const;

    std::string_view text_;
    std::string file_;
    std::size_t pos_ = 0;
    int line_ = 1;
    int column_ = 1;
    Token lookahead_;
    bool hasLookahead_ = false;
};

}  // namespace caustic
