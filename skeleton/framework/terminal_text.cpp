#include "terminal_text.h"

#include <cstdio>

namespace caustic {

namespace {

void appendEscaped(std::string& out, unsigned char byte)
{
    char buffer[8];
    std::snprintf(buffer, sizeof buffer, "\\x%02X", unsigned(byte));
    out += buffer;
}

// The length of the valid UTF-8 sequence starting at text[i] that encodes a printable code
// point (U+00A0 and above, so no C1 control), or 0 when there is none.
std::size_t printableUtf8Length(std::string_view text, std::size_t i)
{
    const auto byte = [&](std::size_t k) { return static_cast<unsigned char>(text[k]); };
    const unsigned char lead = byte(i);
    std::size_t length = 0;
    unsigned codePoint = 0;
    if (lead >= 0xC2 && lead <= 0xDF) {
        length = 2, codePoint = lead & 0x1Fu;
    } else if (lead >= 0xE0 && lead <= 0xEF) {
        length = 3, codePoint = lead & 0x0Fu;
    } else if (lead >= 0xF0 && lead <= 0xF4) {
        length = 4, codePoint = lead & 0x07u;
    } else {
        return 0;
    }
    if (i + length > text.size()) return 0;
    for (std::size_t k = 1; k < length; ++k) {
        if ((byte(i + k) & 0xC0u) != 0x80u) return 0;
        codePoint = (codePoint << 6) | (byte(i + k) & 0x3Fu);
    }
    const unsigned smallest[5] = {0, 0, 0x80, 0x800, 0x10000};  // shorter forms are overlong
    if (codePoint < smallest[length] || codePoint > 0x10FFFF) return 0;
    if (codePoint >= 0xD800 && codePoint <= 0xDFFF) return 0;  // UTF-16 surrogates
    if (codePoint < 0xA0) return 0;  // C1 controls: 0x9B is a one-byte escape on some terminals
    return length;
}

std::string escape(std::string_view text, bool keepLineBreaks)
{
    std::string out;
    out.reserve(text.size());
    for (std::size_t i = 0; i < text.size();) {
        const auto byte = static_cast<unsigned char>(text[i]);
        if (byte >= 0x20 && byte < 0x7F) {
            out += text[i++];
        } else if (keepLineBreaks && (byte == '\n' || byte == '\t')) {
            out += text[i++];
        } else if (const std::size_t length = byte >= 0x80 ? printableUtf8Length(text, i) : 0; length > 0) {
            out.append(text.substr(i, length));
            i += length;
        } else {
            appendEscaped(out, byte);
            ++i;
        }
    }
    return out;
}

}  // namespace

std::string printableText(std::string_view text)
{
    return escape(text, false);
}

std::string printableMessage(std::string_view message)
{
    return escape(message, true);
}

}  // namespace caustic
