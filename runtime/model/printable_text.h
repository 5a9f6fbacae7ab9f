#pragma once
/// \file
/// printable(): text a user or a file supplied (a test's name, a mission's message), made safe
/// to print on one line of a terminal or a log: control characters (newlines, ESC, NUL, ...)
/// become escapes (\n, \t, \r, \x1b), so no name can start a line that passes for another
/// line of output or move the terminal's cursor; everything else, UTF-8 included, is kept.
///
///   printable("ok\nPASS fake")  == "ok\\nPASS fake"
///   printable("\x1b[31mred")    == "\\x1b[31mred"

#include <string>
#include <string_view>

namespace anguilla::model {

std::string printable(std::string_view text);

}  // namespace anguilla::model
