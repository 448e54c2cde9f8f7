#pragma once
// The inbox's e2e tests run the real volfocus-inbox on 127.0.0.1, on a port
// the kernel picks (--port 0; it logs the port), and the DICOM tools beside
// it, each with its output in a log file.

#include "support/ChildProcess.h"

#include <regex>
#include <string>

namespace volfocus::testing {

inline const std::string kInbox = VOLFOCUS_INBOX_BINARY;

// The port from the inbox's "Listening on 127.0.0.1:PORT", or 0 if it never
// came (or the inbox ended first).
inline int listeningPort(ChildProcess& inbox) {
    int found = 0;
    eventually([&] {
        std::smatch m;
        const std::string all = inbox.log();
        if (std::regex_search(all, m, std::regex("Listening on 127\\.0\\.0\\.1:([0-9]+)"))) found = std::stoi(m[1]);
        return found != 0 || !inbox.alive();
    });
    return found;
}

}  // namespace volfocus::testing
