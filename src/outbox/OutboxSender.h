#pragma once
// The outbox's sender (volfocus-outbox): each object waiting in the outbox
// (io/Outbox.h) goes to the PACS by C-STORE through DCMTK's DcmSCU, and only
// the PACS's success answer moves it to sent/. Nothing else removes an
// object: a PACS that cannot be reached, times out or is short of resources
// leaves it waiting for the next pass; one that refuses it for good (no
// such SOP class, a failure status) or a file that is no DICOM object moves
// it to failed/ with the reason. A kill at any moment leaves each object
// either waiting (it is sent again, under the UIDs fixed in the file, so the
// PACS stores it once) or in sent/.

#include "core/Result.h"

#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

namespace volfocus::outbox {

struct PacsAddress {
    std::string aeTitle;  // the called AE title
    std::string host;
    int port = 104;
};

// "TITLE@HOST:PORT".
Result<PacsAddress> parsePacsAddress(std::string_view text);

struct SenderConfig {
    std::filesystem::path outbox;
    PacsAddress pacs;
    std::string aeTitle;      // ours, the calling AE title
    int timeoutSeconds = 30;  // connection, association and each answer
};

struct PassResult {
    int sent = 0;
    int waiting = 0;  // left for the next pass: the PACS could not take them now
    int failed = 0;   // moved to failed/
};

using Log = std::function<void(std::string_view sentence)>;

// One pass over the outbox in name order (the order the objects were
// written). Stops at the first object the PACS could not be reached for,
// counting it and the rest as waiting. The error is an outbox that cannot
// be read or written.
Result<PassResult> sendOutbox(const SenderConfig& config, const Log& log);

}  // namespace volfocus::outbox
