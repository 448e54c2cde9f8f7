#pragma once
// A C-STORE sender whose request may say something else than its data set
// (DCMTK's DcmSCU fills the request from the data set, storescu too): the
// real DCMTK network stack, with the Affected SOP Class and Instance UIDs
// (PS3.7 9.1.1) chosen by the test.

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmnet/scu.h>
#include <dcmtk/oflog/oflog.h>

#include <cstring>
#include <string>

namespace volfocus::testing {

class TamperingScu : public DcmSCU {
public:
    TamperingScu(const std::string& callingAe, const std::string& calledAe, int port) {
        OFLog::configure(OFLogger::WARN_LOG_LEVEL);  // DcmSCU tells each step at INFO
        setAETitle(callingAe.c_str());
        setPeerAETitle(calledAe.c_str());
        setPeerHostName("127.0.0.1");
        setPeerPort(static_cast<Uint16>(port));
        setDIMSEBlockingMode(DIMSE_NONBLOCKING);
        setDIMSETimeout(60);
        setACSETimeout(60);
    }

    // The status of the C-STORE response; 0xFFFF when none came.
    Uint16 store(T_ASC_PresentationContextID presentation, const std::string& sopClass, const std::string& sopInstance,
                 DcmDataset& data) {
        T_DIMSE_Message request;
        std::memset(&request, 0, sizeof request);
        request.CommandField = DIMSE_C_STORE_RQ;
        T_DIMSE_C_StoreRQ& store = request.msg.CStoreRQ;
        store.MessageID = ++messageId_;
        OFStandard::strlcpy(store.AffectedSOPClassUID, sopClass.c_str(), sizeof store.AffectedSOPClassUID);
        OFStandard::strlcpy(store.AffectedSOPInstanceUID, sopInstance.c_str(), sizeof store.AffectedSOPInstanceUID);
        store.DataSetType = DIMSE_DATASET_PRESENT;
        store.Priority = DIMSE_PRIORITY_MEDIUM;
        if (sendDIMSEMessage(presentation, &request, &data).bad()) return 0xFFFF;
        T_DIMSE_Message response;
        T_ASC_PresentationContextID answeredOn = 0;
        DcmDataset* detail = nullptr;
        const OFCondition received = receiveDIMSECommand(&answeredOn, &response, &detail);
        delete detail;
        if (received.bad() || response.CommandField != DIMSE_C_STORE_RSP) return 0xFFFF;
        return response.msg.CStoreRSP.DimseStatus;
    }

private:
    Uint16 messageId_ = 0;
};

}  // namespace volfocus::testing
