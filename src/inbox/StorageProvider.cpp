#include "inbox/StorageProvider.h"

#include "core/Format.h"
#include "inbox/InboxLog.h"
#include "inbox/ReceivedObject.h"
#include "io/DicomCodecs.h"

#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/diutil.h>
#include <dcmtk/dcmnet/dul.h>

#include <algorithm>
#include <variant>

#include <unistd.h>

namespace volfocus::inbox {

namespace fs = std::filesystem;

namespace {

// Every syntax a CT may arrive in, uncompressed first so that a PACS that
// offers both sends uncompressed; only those the importer decodes are offered.
const char* const kCandidateSyntaxes[] = {
    UID_LittleEndianExplicitTransferSyntax,
    UID_LittleEndianImplicitTransferSyntax,
    UID_BigEndianExplicitTransferSyntax,
    UID_DeflatedExplicitVRLittleEndianTransferSyntax,
    UID_JPEGProcess14SV1TransferSyntax,
    UID_JPEGProcess14TransferSyntax,
    UID_JPEGLSLosslessTransferSyntax,
    UID_RLELosslessTransferSyntax,
    UID_JPEG2000LosslessOnlyTransferSyntax,
    "1.2.840.10008.1.2.4.201",  // HTJ2K lossless
    "1.2.840.10008.1.2.4.202",  // HTJ2K RPCL lossless
    UID_JPEGProcess1TransferSyntax,
    UID_JPEGProcess2_4TransferSyntax,
    UID_JPEGLSLossyTransferSyntax,
    UID_JPEG2000TransferSyntax,
    "1.2.840.10008.1.2.4.203",  // HTJ2K
};

std::string trimmed(const OFString& title) {
    std::string text = title.c_str();
    while (!text.empty() && text.back() == ' ') text.pop_back();
    while (!text.empty() && text.front() == ' ') text.erase(text.begin());
    return text;
}

std::string hex4(std::uint16_t status) {
    char text[8];
    std::snprintf(text, sizeof text, "0x%04X", static_cast<unsigned>(status));
    return text;
}

}  // namespace

StorageProvider::StorageProvider(const InboxConfig& config, Spool& spool, const std::atomic<bool>& stop)
    : config_(config), spool_(spool), stop_(stop) {
    io::ensureDicomCodecs();
    OFList<OFString> syntaxes;
    for (const char* uid : kCandidateSyntaxes)
        if (io::isSupportedTransferSyntax(uid)) syntaxes.push_back(uid);
    OFList<OFString> uncompressed;
    uncompressed.push_back(UID_LittleEndianExplicitTransferSyntax);
    uncompressed.push_back(UID_LittleEndianImplicitTransferSyntax);
    addPresentationContext(UID_VerificationSOPClass, uncompressed);
    for (const std::string& sopClass : imageStorageClasses()) addPresentationContext(sopClass.c_str(), syntaxes);
    setAETitle(config.aeTitle.c_str());
    setRespondWithCalledAETitle(OFFalse);
    // The InboxServer owns the listening socket; DCMTK only checks this
    // port against the privileged range.
    setPort(0);
    setHostLookupEnabled(OFFalse);
    // A peer that goes silent ends its own association: one that sends no
    // association request within --request-timeout (the ACSE timeout also
    // bounds reading the A-ASSOCIATE-RQ), one that stops in a message
    // within --dimse-timeout.
    setDIMSEBlockingMode(DIMSE_NONBLOCKING);
    setDIMSETimeout(static_cast<Uint32>(config.dimseSeconds));
    setACSETimeout(static_cast<Uint32>(config.requestSeconds));
}

std::vector<std::string> StorageProvider::serve(int socket, const std::string& peer, const std::string& associationId) {
    peer_ = peer;
    associationId_ = associationId;
    callingAe_.clear();
    filedSeries_.clear();
    dcmExternalSocketHandle.set(socket);
    requested_ = false;
    const OFCondition ended = listen();
    dcmExternalSocketHandle.set(DCMNET_INVALID_SOCKET);
    if (!requested_)
        logEvent(format("The connection from {} sent no association request within --request-timeout {} s; closed "
                        "({}).",
                        peer, config_.requestSeconds, ended.text()));
    else if (ended.bad() && ended != NET_EC_StopAfterAssociation)
        logEvent(format("The connection from {} ended in DCMTK: {}.", peer, ended.text()));
    return filedSeries_;
}

void StorageProvider::notifyAssociationRequest(const T_ASC_Parameters& params, DcmSCPActionType& /*desiredAction*/) {
    // The whole request has arrived: the process's --request-timeout alarm
    // (InboxServer.cpp) has done its work.
    ::alarm(0);
    requested_ = true;
    callingAe_ = trimmed(params.DULparams.callingAPTitle);
    peer_ = params.DULparams.callingPresentationAddress;
}

OFBool StorageProvider::checkCalledAETitleAccepted(const OFString& calledAE) {
    if (trimmed(calledAE) == config_.aeTitle) return OFTrue;
    logEvent(format("Refused the association from AE \"{}\" at {}: it called AE \"{}\", this inbox is \"{}\" "
                    "(called AE title not recognized).",
                    callingAe_, peer_, trimmed(calledAE), config_.aeTitle));
    return OFFalse;
}

OFBool StorageProvider::checkCallingAETitleAccepted(const OFString& callingAE) {
    const std::string caller = trimmed(callingAE);
    const auto& allowed = config_.allowedCallers;
    if (std::find(allowed.begin(), allowed.end(), caller) != allowed.end()) return OFTrue;
    logEvent(format("Refused the association from AE \"{}\" at {}: calling AE title not recognized (not on --allow).",
                    caller, peer_));
    return OFFalse;
}

void StorageProvider::notifyAssociationAcknowledge() {
    // Not emplace(): clang judges a nested class not default-constructible
    // while its enclosing class is incomplete, which emplace() is constrained on.
    association_ = Association{};
    association_->id = associationId_;
    logEvent(format("Association {} from AE \"{}\" at {} accepted (process {}).", association_->id, callingAe_, peer_,
                    ::getpid()));
}

OFCondition StorageProvider::handleIncomingCommand(T_DIMSE_Message* incomingMsg,
                                                   const DcmPresentationContextInfo& presInfo) {
    if (stop_.load()) {
        if (association_) association_->ending = "the inbox is stopping";
        return EC_IllegalCall;  // any error: DcmSCP aborts the association (A-ABORT)
    }
    if (incomingMsg->CommandField == DIMSE_C_STORE_RQ)
        return handleStore(incomingMsg->msg.CStoreRQ, presInfo.presentationContextID);
    return DcmSCP::handleIncomingCommand(incomingMsg, presInfo);
}

std::optional<std::string> StorageProvider::lowOnSpace() const {
    for (const fs::path& where : {spool_.root(), config_.cases}) {
        std::error_code ec;
        const fs::space_info space = fs::space(where, ec);
        if (ec) return format("the free space of '{}' cannot be read ({})", where.string(), ec.message());
        if (space.available < config_.limits.minFreeBytes)
            return format("'{}' has {} MB free, less than --min-free-mb {}", where.string(), space.available >> 20,
                          config_.limits.minFreeBytes >> 20);
    }
    return std::nullopt;
}

void StorageProvider::refuse(const T_DIMSE_C_StoreRQ& request, std::uint16_t status, const std::string& reason) {
    ++association_->refused;
    logEvent(format("Association {}: refused object {} with status {}: {}", association_->id,
                    uidKey(request.AffectedSOPInstanceUID), hex4(status), reason));
}

OFCondition StorageProvider::refuseUnread(T_DIMSE_C_StoreRQ& request, T_ASC_PresentationContextID presentationId,
                                          std::uint16_t status, const std::string& reason) {
    // The data set must still be read off the association; it goes nowhere.
    const OFCondition received = receiveSTORERequest(request, presentationId, "/dev/null");
    if (received.bad()) return received;
    refuse(request, status, reason);
    return sendSTOREResponse(presentationId, request, status);
}

OFCondition StorageProvider::handleStore(T_DIMSE_C_StoreRQ& request, T_ASC_PresentationContextID presentationId) {
    Association& a = *association_;
    if (a.overLimit)
        return refuseUnread(request, presentationId, kStatusOutOfResources,
                            "the association is over --max-association-mb.");
    if (auto low = lowOnSpace()) return refuseUnread(request, presentationId, kStatusOutOfResources, *low + ".");
    const fs::path receiving = spool_.receivingPath(a.id);
    const OFCondition received = receiveSTORERequest(request, presentationId, receiving.c_str());
    if (received.bad()) return received;
    std::string reason;
    const std::uint16_t status = fileReceived(request, reason);
    if (status != kStatusSuccess) {
        std::error_code ec;
        fs::remove(receiving, ec);
        refuse(request, status, reason);
    }
    return sendSTOREResponse(presentationId, request, status);
}

std::uint16_t StorageProvider::fileReceived(T_DIMSE_C_StoreRQ& request, std::string& reason) {
    Association& a = *association_;
    const fs::path receiving = spool_.receivingPath(a.id);
    std::error_code ec;
    const std::uint64_t size = fs::file_size(receiving, ec);
    if (a.bytes + size > config_.limits.maxAssociationBytes) {
        a.overLimit = true;
        spool_.discardAssociation(a.id);
        reason = format("the association brought more than --max-association-mb {}; all it brought is discarded.",
                        config_.limits.maxAssociationBytes >> 20);
        return kStatusOutOfResources;
    }
    const auto inspected =
        inspectReceivedObject(receiving, {request.AffectedSOPClassUID, request.AffectedSOPInstanceUID});
    if (const auto* refusal = std::get_if<StoreRefusal>(&inspected)) {
        reason = refusal->reason;
        return refusal->status;
    }
    const ReceivedObject& object = std::get<ReceivedObject>(inspected);
    const std::string seriesKey = uidKey(object.seriesUid);
    if (a.refusedSeries.count(seriesKey)) {
        reason = format("series {} is over --max-series-mb.", seriesKey);
        return kStatusOutOfResources;
    }
    auto [seriesBytes, first] = a.seriesBytes.try_emplace(seriesKey, 0);
    if (first) seriesBytes->second = spool_.spooledBytes(seriesKey);
    const std::string objectKey = uidKey(request.AffectedSOPInstanceUID);
    const fs::path target = spool_.incomingDir(a.id) / seriesKey / (objectKey + ".dcm");
    const std::uint64_t resent = a.objectBytes.count(target.string()) ? a.objectBytes[target.string()] : 0;
    if (seriesBytes->second - resent + object.bytes > config_.limits.maxSeriesBytes) {
        a.refusedSeries.insert(seriesKey);
        spool_.discardSeries(a.id, seriesKey);
        a.stored -= a.seriesObjects[seriesKey];
        a.refused += a.seriesObjects[seriesKey];
        a.seriesObjects[seriesKey] = 0;
        reason = format("series {} brought more than --max-series-mb {}; all of it is discarded.", seriesKey,
                        config_.limits.maxSeriesBytes >> 20);
        return kStatusOutOfResources;
    }
    auto filed = spool_.fileObject(a.id, seriesKey, objectKey);
    if (!filed) {
        reason = filed.error().message;
        return kStatusOutOfResources;
    }
    if (resent == 0) {
        ++a.seriesObjects[seriesKey];
        ++a.stored;
    }
    seriesBytes->second = seriesBytes->second - resent + object.bytes;
    a.bytes = a.bytes - resent + object.bytes;
    a.objectBytes[target.string()] = object.bytes;
    return kStatusSuccess;
}

void StorageProvider::notifyReleaseRequest() {
    // Committed before the release is acknowledged: once the PACS sees the
    // association end well, the spool holds it.
    if (!association_) return;
    Association& a = *association_;
    if (a.overLimit) {
        a.ending = "it was over --max-association-mb";
        return;
    }
    for (const std::string& series : a.refusedSeries) spool_.discardSeries(a.id, series);
    if (a.stored == 0) {
        spool_.discardAssociation(a.id);
        logEvent(format("Association {} released: {} objects stored, {} refused.", a.id, a.stored, a.refused));
        a.released = true;
        return;
    }
    auto released = spool_.release(a.id);
    if (!released) {
        a.ending = released.error().message;
        return;
    }
    a.released = true;
    filedSeries_ = *released;
    logEvent(format("Association {} released: {} objects stored, {} refused; filed in the spool.", a.id, a.stored,
                    a.refused));
}

void StorageProvider::notifyAbortRequest() {
    if (association_) association_->ending = "the caller aborted it";
}

void StorageProvider::notifyDIMSEError(const OFCondition& cond) {
    if (association_ && association_->ending.empty()) association_->ending = format("DIMSE error: {}", cond.text());
}

void StorageProvider::notifyAssociationTermination() {
    if (association_ && !association_->released) {
        spool_.discardAssociation(association_->id);
        const std::string why = association_->ending.empty() ? "it ended without a release" : association_->ending;
        logEvent(format("Association {} discarded ({} objects it brought): {}.", association_->id, association_->stored,
                        why));
    }
    association_.reset();
}

}  // namespace volfocus::inbox
