#pragma once
// format("Slice {} is {} mm from slice {}.", 12, 7.0, 11): a tiny stand-in
// for std::format, which GCC 12's library lacks. Each {} takes the next
// argument; doubles print with up to 6 significant digits.

#include <sstream>
#include <string>
#include <string_view>

namespace volfocus {

namespace detail {
inline void formatRest(std::ostringstream& out, std::string_view pattern) { out << pattern; }

template <typename First, typename... Rest>
void formatRest(std::ostringstream& out, std::string_view pattern, const First& first, const Rest&... rest) {
    const auto slot = pattern.find("{}");
    if (slot == std::string_view::npos) {
        out << pattern;
        return;
    }
    out << pattern.substr(0, slot) << first;
    formatRest(out, pattern.substr(slot + 2), rest...);
}
}  // namespace detail

template <typename... Args>
std::string format(std::string_view pattern, const Args&... args) {
    std::ostringstream out;
    out.precision(6);
    detail::formatRest(out, pattern, args...);
    return out.str();
}

}  // namespace volfocus
