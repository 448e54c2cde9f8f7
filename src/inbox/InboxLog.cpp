#include "inbox/InboxLog.h"

#include "io/Checksum.h"

#include <cstdio>
#include <iostream>
#include <span>

namespace volfocus::inbox {

void logEvent(std::string_view sentence) {
    // One write per line, so that lines of a dying process are never torn.
    std::string line = "volfocus-inbox: ";
    line += sentence;
    line += '\n';
    std::cerr << line << std::flush;
}

std::string uidKey(std::string_view uid) {
    const std::uint64_t hash = io::xxh64(std::as_bytes(std::span(uid.data(), uid.size())));
    char text[17];
    std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash));
    return text;
}

}  // namespace volfocus::inbox
