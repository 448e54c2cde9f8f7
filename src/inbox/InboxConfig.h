#pragma once
// What a volfocus-inbox is told on its command line (cli/InboxMain.cpp):
// who may send, where cases go, and how much it takes in.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace volfocus::inbox {

struct InboxLimits {
    // PS3.4 B.2.3: an object beyond a limit is refused with 0xA700 (Out of
    // Resources), and what its association (or series) brought is dropped.
    std::uint64_t maxAssociationBytes = std::uint64_t{8192} << 20;
    // A 2000-slice 512 x 512 CTA is 1 GB; 4 GB leaves room for thin slices.
    std::uint64_t maxSeriesBytes = std::uint64_t{4096} << 20;
    // Checked on the spool's and the library's file systems before each
    // object, so that a flood can never fill the disk the kiosk reads from.
    std::uint64_t minFreeBytes = std::uint64_t{2048} << 20;
};

struct InboxConfig {
    std::string bindAddress = "0.0.0.0";  // IPv4, as DCMTK 3.6.7 accepts
    int port = 11112;                     // 0: any free port, logged at start (tests)
    std::string aeTitle;                  // the called AE title the PACS must use
    std::vector<std::string> allowedCallers;
    std::filesystem::path cases;  // the library (io/CaseLibrary.h)
    std::filesystem::path spool;
    int settleSeconds = 30;
    InboxLimits limits;
    // Associations served at once, in all and from one IPv4 address; a
    // connection beyond either is closed at once, never queued. A theatre
    // has a PACS and a scanner or two; 4 lets one of them push a CTA and its
    // follow-ups side by side.
    int maxAssociations = 8;
    int maxAssociationsPerAddress = 4;
    // Seconds a connection has to send its whole A-ASSOCIATE-RQ (what the
    // ARTIM timer of PS3.8 bounds), and an accepted association to send the
    // next part of a message (a PACS's own DIMSE timeout is usually 30 to
    // 60 s).
    int requestSeconds = 5;
    int dimseSeconds = 60;
};

}  // namespace volfocus::inbox
