#include "core/LutFile.h"

#include "core/Assert.h"
#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"
#include "core/TextWords.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

Result<std::vector<glm::vec4>> parseLut(std::string_view text, std::string_view source) {
    static constexpr const char* kComponent[] = {"red", "green", "blue", "alpha"};
    std::vector<glm::vec4> entries;
    long expected = -1;
    int lineNumber = 0;
    for (const std::string_view line : splitLines(text)) {
        ++lineNumber;
        const auto w = splitWords(line);
        if (w.empty()) continue;
        if (expected < 0) {
            const Result<long> count = parseWholeNumber<long>(w[0]);
            if (w.size() != 1 || !count) {
                return Error{
                    format("'{}' line {}: expected the number of entries, found '{}'.", source, lineNumber, line)};
            }
            expected = *count;
            if (expected < 1 || expected > kMaxLutEntries) {
                return Error{format("'{}' line {}: a colour map has 1 to {} entries, not {}.", source, lineNumber,
                                    kMaxLutEntries, expected)};
            }
            entries.reserve(static_cast<std::size_t>(expected));
            continue;
        }
        if (static_cast<long>(entries.size()) == expected) {
            return Error{
                format("'{}' line {}: the file declares {} entries but has more.", source, lineNumber, expected)};
        }
        if (w.size() != 4) {
            return Error{format("'{}' line {}: an entry has 4 components (R G B A), this line has {}.", source,
                                lineNumber, w.size())};
        }
        glm::vec4 entry;
        for (int c = 0; c < 4; ++c) {
            const Result<long> component = parseWholeNumber<long>(w[static_cast<std::size_t>(c)]);
            if (!component) {
                return Error{format("'{}' line {}: the {} component '{}' is not a whole number.", source, lineNumber,
                                    kComponent[c], w[static_cast<std::size_t>(c)])};
            }
            const long v = *component;
            if (v < 0 || v > 255) {
                return Error{format("'{}' line {}: the {} component is {}; it must be 0 to 255.", source, lineNumber,
                                    kComponent[c], v)};
            }
            entry[c] = static_cast<float>(v) / 255.0f;
        }
        entries.push_back(entry);
    }
    if (expected < 0) {
        return Error{format("'{}' is empty; a colour map starts with its number of entries.", source)};
    }
    if (static_cast<long>(entries.size()) != expected) {
        return Error{format("'{}' declares {} entries but has {}.", source, expected, entries.size())};
    }
    return entries;
}

std::string formatLut(const std::vector<glm::vec4>& entries) {
    std::string out = std::to_string(entries.size()) + "\n";
    for (const auto& e : entries) {
        for (int c = 0; c < 4; ++c) {
            const long v = std::lround(std::clamp(e[c], 0.0f, 1.0f) * 255.0f);
            out += std::to_string(v);
            out += c < 3 ? ' ' : '\n';
        }
    }
    return out;
}

Result<std::vector<glm::vec4>> readLutFile(const std::filesystem::path& path) {
    // 65536 lines of "255 255 255 255" with CRLF, with room for spacing.
    VOLFOCUS_TRY(auto text, readFile(path, 4u << 20));
    return parseLut(text, path.string());
}

Result<void> writeLutFile(const std::filesystem::path& path, const std::vector<glm::vec4>& entries) {
    if (entries.empty() || entries.size() > static_cast<std::size_t>(kMaxLutEntries)) {
        return Error{format("Cannot write '{}': a colour map has 1 to {} entries, not {}.", path.string(),
                            kMaxLutEntries, entries.size())};
    }
    return writeFileAtomically(path, formatLut(entries));
}

glm::dvec4 colourMapAt(const std::vector<glm::vec4>& entries, double huMin, double huMax, double hu) {
    if (entries.empty()) return glm::dvec4(0.0);
    VOLFOCUS_ASSERT(huMax > huMin, "the colour map spans a value range of positive width");
    const double u = std::clamp((hu - huMin) / (huMax - huMin), 0.0, 1.0);
    const double p = u * static_cast<double>(entries.size() - 1);
    const std::size_t i = std::min(static_cast<std::size_t>(p), entries.size() - 1);
    const std::size_t j = std::min(i + 1, entries.size() - 1);
    return glm::mix(glm::dvec4(entries[i]), glm::dvec4(entries[j]), p - static_cast<double>(i));
}

}  // namespace volfocus
