#include "kiosk/LogRedactor.h"

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstdio>
#include <utility>

namespace volfocus::kiosk {

std::string caseAlias(const std::string& caseId) {
    std::uint32_t h = 2166136261u;  // FNV-1a
    for (const char c : caseId) h = (h ^ static_cast<unsigned char>(c)) * 16777619u;
    char text[16];
    std::snprintf(text, sizeof text, "case #%08x", h);
    return text;
}

std::string LogRedactor::nameOf(const std::string& caseId) {
    if (std::find(builtIn_.begin(), builtIn_.end(), caseId) != builtIn_.end()) return caseId;
    if (std::find(seen_.begin(), seen_.end(), caseId) == seen_.end()) seen_.push_back(caseId);
    return caseAlias(caseId);
}

void LogRedactor::addLibrary(const std::vector<ui::CaseTile>& cases) {
    for (const auto& c : cases)
        if (std::find(library_.begin(), library_.end(), c) == library_.end()) library_.push_back(c);
}

std::string LogRedactor::redact(std::string line) const {
    // What must not show, and what shows instead; the longest first, so
    // that a name holding an ID is replaced whole.
    std::vector<std::pair<std::string, std::string>> hidden;
    auto hide = [&](const std::string& what, const std::string& instead) {
        if (what.size() >= 3) hidden.emplace_back(what, instead);  // shorter ones would hide ordinary words
    };
    for (const auto& c : library_) {
        hide(c.id, caseAlias(c.id));
        for (const auto& [name, instead] :
             {std::pair{c.patientName, "[patient name]"}, std::pair{c.patientId, "[patient ID]"}}) {
            hide(name, instead);
            // DICOM's person name "FAMILY^GIVEN" as folder and file names spell it.
            for (char separator : {' ', '_', '-', '.'}) {
                std::string variant = name;
                std::replace(variant.begin(), variant.end(), '^', separator);
                if (variant != name) hide(variant, instead);
            }
        }
    }
    for (const auto& id : seen_) hide(id, caseAlias(id));
    std::sort(hidden.begin(), hidden.end(),
              [](const auto& a, const auto& b) { return a.first.size() > b.first.size(); });
    auto lower = [](std::string t) {
        for (char& ch : t) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        return t;
    };
    for (const auto& [what, instead] : hidden) {
        const std::string needle = lower(what);
        std::string haystack = lower(line);
        for (auto at = haystack.find(needle); at != std::string::npos;
             at = haystack.find(needle, at + instead.size())) {
            line.replace(at, what.size(), instead);
            haystack.replace(at, what.size(), lower(instead));
        }
    }
    return line;
}

}  // namespace volfocus::kiosk
