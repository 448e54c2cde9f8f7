#pragma once
// The line-oriented text formats (.lut B.3.2, .sna B.3.3) separate their
// fields by runs of spaces and tabs.

#include <string_view>
#include <vector>

namespace volfocus {

// `text` without the spaces, tabs and carriage returns (files written on
// Windows) at its ends.
std::string_view trim(std::string_view text);

// The fields of `line`, split on runs of spaces and tabs; none are empty.
std::vector<std::string_view> splitWords(std::string_view line);

// The lines of `text`, split on '\n', each without a trailing '\r' (files
// written on Windows); a final '\n' ends the last line, it adds none. Line
// i of the result is line i + 1 of the file.
std::vector<std::string_view> splitLines(std::string_view text);

}  // namespace volfocus
