#include "outbox/OutboxSender.h"

#include "core/Format.h"
#include "core/ParseNumber.h"
#include "io/Outbox.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/cond.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/dcmnet/scu.h>

#include <algorithm>
#include <cstdio>
#include <vector>

namespace fs = std::filesystem;

namespace volfocus::outbox {
namespace {

enum class Outcome { Sent, Waiting, Refused };

struct Attempt {
    Outcome outcome = Outcome::Waiting;
    std::string why;  // for Waiting and Refused: a sentence
};

// PS3.4 B.2.3 and PS3.7 C: 0000 success, B0xx warnings (stored all the
// same), A7xx out of resources (try again later); anything else is the
// PACS's final word on this object.
Outcome outcomeOf(Uint16 status) {
    if (status == 0x0000 || (status & 0xF000) == 0xB000) return Outcome::Sent;
    if ((status & 0xFF00) == 0xA700) return Outcome::Waiting;
    return Outcome::Refused;
}

std::string hex4(Uint16 status) {
    char text[8];
    std::snprintf(text, sizeof text, "%04X", status);
    return text;
}

Attempt store(const SenderConfig& c, const fs::path& file) {
    DcmFileFormat object;
    // Only a Part 10 file (preamble, "DICM", meta header): what the writers
    // make, and what tells a DICOM object from any other file.
    const OFCondition loaded =
        object.loadFile(file.c_str(), EXS_Unknown, EGL_noChange, DCM_MaxReadLength, ERM_fileOnly);
    if (loaded.bad()) return {Outcome::Refused, format("it is not a DICOM file ({})", loaded.text())};
    OFString sopClass, sopInstance;
    object.getDataset()->findAndGetOFString(DCM_SOPClassUID, sopClass);
    object.getDataset()->findAndGetOFString(DCM_SOPInstanceUID, sopInstance);
    if (sopClass.empty() || sopInstance.empty())
        return {Outcome::Refused, "it has no SOP Class UID (0008,0016) or SOP Instance UID (0008,0018)"};
    const E_TransferSyntax xfer = object.getDataset()->getOriginalXfer();
    OFList<OFString> syntaxes;
    if (xfer != EXS_Unknown) syntaxes.push_back(DcmXfer(xfer).getXferID());
    if (xfer != EXS_LittleEndianExplicit) syntaxes.push_back(UID_LittleEndianExplicitTransferSyntax);
    if (xfer != EXS_LittleEndianImplicit) syntaxes.push_back(UID_LittleEndianImplicitTransferSyntax);

    DcmSCU scu;
    scu.setAETitle(c.aeTitle.c_str());
    scu.setPeerAETitle(c.pacs.aeTitle.c_str());
    scu.setPeerHostName(c.pacs.host.c_str());
    scu.setPeerPort(static_cast<Uint16>(c.pacs.port));
    scu.setConnectionTimeout(c.timeoutSeconds);
    scu.setACSETimeout(static_cast<Uint32>(c.timeoutSeconds));
    scu.setDIMSEBlockingMode(DIMSE_NONBLOCKING);
    scu.setDIMSETimeout(static_cast<Uint32>(c.timeoutSeconds));
    scu.setVerbosePCMode(OFFalse);
    OFCondition cond = scu.addPresentationContext(sopClass, syntaxes);
    if (cond.good()) cond = scu.initNetwork();
    if (cond.good()) cond = scu.negotiateAssociation();
    const std::string pacs = format("{}@{}:{}", c.pacs.aeTitle, c.pacs.host, c.pacs.port);
    // The one presentation context proposed refused: the PACS takes no
    // objects of this SOP class (or transfer syntax), now or later.
    const auto refusedClass = [&] {
        return format("the PACS {} accepts no {} objects (SOP class {})", pacs,
                      dcmFindNameOfUID(sopClass.c_str(), "unknown"), sopClass.c_str());
    };
    if (cond == NET_EC_NoAcceptablePresentationContexts) return {Outcome::Refused, refusedClass()};
    if (cond.bad()) return {Outcome::Waiting, format("the PACS {} takes no association now ({})", pacs, cond.text())};
    const T_ASC_PresentationContextID context = scu.findPresentationContextID(sopClass, "");
    if (context == 0) {
        scu.releaseAssociation();
        return {Outcome::Refused, refusedClass()};
    }
    Uint16 status = 0;
    cond = scu.sendSTORERequest(context, OFFilename(), object.getDataset(), status);
    if (cond.bad()) {
        scu.abortAssociation();
        return {Outcome::Waiting, format("the transfer to {} broke off ({})", pacs, cond.text())};
    }
    scu.releaseAssociation();
    const Outcome outcome = outcomeOf(status);
    if (outcome == Outcome::Sent) return {outcome, "0x" + hex4(status)};
    return {outcome, format("the PACS {} answered status 0x{} ({})", pacs, hex4(status),
                            outcome == Outcome::Waiting ? "out of resources, try later" : "refused")};
}

}  // namespace

Result<PacsAddress> parsePacsAddress(std::string_view text) {
    const auto at = text.find('@');
    const auto colon = text.rfind(':');
    if (at == std::string_view::npos || colon == std::string_view::npos || colon < at || at == 0 || colon == at + 1 ||
        at > 16) {
        return Error{format("The PACS is given as TITLE@HOST:PORT, not \"{}\".", text)};
    }
    PacsAddress a;
    a.aeTitle = std::string(text.substr(0, at));
    a.host = std::string(text.substr(at + 1, colon - at - 1));
    const auto port = parseWholeNumber<int>(text.substr(colon + 1), 1, 65535);
    if (!port) return Error{format("The PACS's port in \"{}\" is not a number from 1 to 65535.", text)};
    a.port = static_cast<int>(*port);
    return a;
}

Result<PassResult> sendOutbox(const SenderConfig& c, const Log& log) {
    VOLFOCUS_TRY(io::prepareOutbox(c.outbox));
    std::vector<fs::path> waiting;
    std::error_code ec;
    for (fs::directory_iterator it(c.outbox, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        if (io::isOutboxTemporary(name) || !it->is_regular_file()) continue;
        waiting.push_back(it->path());
    }
    if (ec) return Error{format("Cannot read the outbox '{}': {}.", c.outbox.string(), ec.message())};
    std::sort(waiting.begin(), waiting.end());
    PassResult r;
    for (std::size_t i = 0; i < waiting.size(); ++i) {
        const fs::path& file = waiting[i];
        const std::string name = file.filename().string();
        const Attempt attempt = store(c, file);
        if (attempt.outcome == Outcome::Waiting) {
            r.waiting += static_cast<int>(waiting.size() - i);
            log(format("'{}' waits: {}; {} for the next try.", name, attempt.why,
                       r.waiting == 1 ? std::string("it waits") : format("{} objects wait", r.waiting)));
            break;
        }
        const bool sent = attempt.outcome == Outcome::Sent;
        VOLFOCUS_TRY(io::moveInOutbox(file, sent ? io::kOutboxSent : io::kOutboxFailed, sent ? "" : attempt.why));
        if (sent) {
            ++r.sent;
            log(format("sent '{}' to {}@{}:{} (status {}).", name, c.pacs.aeTitle, c.pacs.host, c.pacs.port,
                       attempt.why));
        } else {
            ++r.failed;
            log(format("moved '{}' to {}/: {}.", name, io::kOutboxFailed, attempt.why));
        }
    }
    return r;
}

}  // namespace volfocus::outbox
