// Text from outside the program (file names, option values) made safe to print.
//
// A file name may hold any byte but '/' and NUL, including ESC: printed raw, "\e[2J" clears
// the student's terminal, and a name with a newline forges a second message line. Every
// message that shows such text runs it through printableText first.
#pragma once

#include <string>
#include <string_view>

namespace caustic {

// `text` with every control character (newline included), DEL, C1 control and byte that is
// not part of valid UTF-8 written as \xNN; printable ASCII and valid UTF-8 (é, ü, 中) stay.
std::string printableText(std::string_view text);

// The same for a whole message of several lines: keeps '\n' and '\t'.
std::string printableMessage(std::string_view message);

}  // namespace caustic
