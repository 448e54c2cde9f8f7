#include "core/TextWords.h"

namespace volfocus {

std::vector<std::string_view> splitWords(std::string_view line) {
    const auto isSpace = [](char c) { return c == ' ' || c == '\t'; };
    std::vector<std::string_view> out;
    std::size_t i = 0;
    while (i < line.size()) {
        while (i < line.size() && isSpace(line[i])) ++i;
        std::size_t j = i;
        while (j < line.size() && !isSpace(line[j])) ++j;
        if (j > i) out.push_back(line.substr(i, j - i));
        i = j;
    }
    return out;
}

} // namespace volfocus
