#pragma once
// The DICOM side of the inbox: a DCMTK DcmSCP that serves one association
// on a TCP connection the InboxServer accepted, in a process of its own
// (InboxServer.h). It negotiates
// Verification and the image storage classes (ReceivedObject.h) in the
// transfer syntaxes the importer decodes (io/DicomCodecs.h), refuses callers
// that are not on the allow-list (A-ASSOCIATE-RJ, PS3.8 9.3.4: "calling AE
// title not recognized"), and puts what a C-STORE brings into the spool
// (Spool.h) only after the object passed its checks and the limits.
// A released association is committed to the spool; one that is aborted,
// fails or broke a limit of its own leaves nothing behind.

#include "inbox/InboxConfig.h"
#include "inbox/Spool.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmnet/scp.h>

#include <atomic>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace volfocus::inbox {

class StorageProvider : public DcmSCP {
public:
    StorageProvider(const InboxConfig& config, Spool& spool, const std::atomic<bool>& stop);

    // Serves the association on `socket`, which DCMTK owns (and closes) from
    // here on, as association `associationId` (Spool::newAssociationId);
    // `peer` names it in the log until the association says who. The keys
    // of the series it delivered to the spool.
    std::vector<std::string> serve(int socket, const std::string& peer, const std::string& associationId);

protected:
    void notifyAssociationRequest(const T_ASC_Parameters& params, DcmSCPActionType& desiredAction) override;
    OFBool checkCalledAETitleAccepted(const OFString& calledAE) override;
    OFBool checkCallingAETitleAccepted(const OFString& callingAE) override;
    void notifyAssociationAcknowledge() override;
    OFCondition handleIncomingCommand(T_DIMSE_Message* incomingMsg,
                                      const DcmPresentationContextInfo& presInfo) override;
    void notifyReleaseRequest() override;
    void notifyAbortRequest() override;
    void notifyDIMSEError(const OFCondition& cond) override;
    void notifyAssociationTermination() override;
    OFBool stopAfterCurrentAssociation() override { return OFTrue; }

private:
    struct Association {
        std::string id;
        std::uint64_t bytes = 0;
        std::map<std::string, std::uint64_t> seriesBytes;  // by series key, spooled before plus this association's
        std::map<std::string, std::uint64_t> objectBytes;  // by spool path, so a re-send is counted once
        std::map<std::string, int> seriesObjects;          // by series key, objects stored in this association
        std::set<std::string> refusedSeries;               // broke --max-series-mb: every later object refused
        bool overLimit = false;                            // broke --max-association-mb: all of it refused
        int stored = 0;
        int refused = 0;
        bool released = false;  // normally, and what it brought is in the spool's series
        std::string ending;     // why it ended, when not by release
    };

    OFCondition handleStore(T_DIMSE_C_StoreRQ& request, T_ASC_PresentationContextID presentationId);
    // Takes the data set off the wire into nothing and answers `status`.
    OFCondition refuseUnread(T_DIMSE_C_StoreRQ& request, T_ASC_PresentationContextID presentationId,
                             std::uint16_t status, const std::string& reason);
    std::uint16_t fileReceived(T_DIMSE_C_StoreRQ& request, std::string& reason);
    std::optional<std::string> lowOnSpace() const;
    void refuse(const T_DIMSE_C_StoreRQ& request, std::uint16_t status, const std::string& reason);

    const InboxConfig& config_;
    Spool& spool_;
    const std::atomic<bool>& stop_;
    std::string peer_;
    std::string associationId_;
    bool requested_ = false;  // an A-ASSOCIATE-RQ arrived whole
    std::string callingAe_;
    std::optional<Association> association_;
    std::vector<std::string> filedSeries_;
};

}  // namespace volfocus::inbox
