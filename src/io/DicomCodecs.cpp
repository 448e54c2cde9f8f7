#include "io/DicomCodecs.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcrledrg.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>
#include <dcmtk/dcmjpeg/djdecode.h>
#include <dcmtk/dcmjpls/djdecode.h>
#include <dcmtk/oflog/oflog.h>

#include <mutex>

namespace volfocus::io {

namespace {

// PS3.6 Table A-1: High-Throughput JPEG 2000, added after DCMTK 3.6.7.
constexpr const char* kHtj2kLossless = "1.2.840.10008.1.2.4.201";
constexpr const char* kHtj2kLosslessRpcl = "1.2.840.10008.1.2.4.202";
constexpr const char* kHtj2k = "1.2.840.10008.1.2.4.203";

}  // namespace

void ensureDicomCodecs() {
    static std::once_flag once;
    std::call_once(once, [] {
        // DCMTK logs parse warnings to stderr by default; the importer reports
        // problems itself, in sentences that name the file.
        OFLog::configure(OFLogger::FATAL_LOG_LEVEL);
        DJDecoderRegistration::registerCodecs();
        DJLSDecoderRegistration::registerCodecs();
        DcmRLEDecoderRegistration::registerCodecs();
    });
}

bool isJpeg2000TransferSyntax(const std::string& uid) {
    return uid == UID_JPEG2000LosslessOnlyTransferSyntax || uid == UID_JPEG2000TransferSyntax ||
           uid == kHtj2kLossless || uid == kHtj2kLosslessRpcl || uid == kHtj2k;
}

bool isSupportedTransferSyntax(const std::string& uid) {
    if (isJpeg2000TransferSyntax(uid)) return true;
    const DcmXfer xfer(uid.c_str());
    switch (xfer.getXfer()) {
    case EXS_LittleEndianImplicit:
    case EXS_LittleEndianExplicit:
    case EXS_BigEndianExplicit:
    case EXS_DeflatedLittleEndianExplicit:
    case EXS_RLELossless:
    case EXS_JPEGProcess1:
    case EXS_JPEGProcess2_4:
    case EXS_JPEGProcess14:
    case EXS_JPEGProcess14SV1:
    case EXS_JPEGLSLossless:
    case EXS_JPEGLSLossy: return true;
    default: return false;
    }
}

bool isLossyTransferSyntax(const std::string& uid) {
    if (uid == kHtj2k) return true;
    if (uid == kHtj2kLossless || uid == kHtj2kLosslessRpcl) return false;
    const DcmXfer xfer(uid.c_str());
    return xfer.getXfer() != EXS_Unknown && xfer.isLossy();
}

std::string transferSyntaxName(const std::string& uid) {
    if (uid == kHtj2kLossless) return "High-Throughput JPEG 2000 (Lossless Only)";
    if (uid == kHtj2kLosslessRpcl) return "High-Throughput JPEG 2000 with RPCL Options (Lossless Only)";
    if (uid == kHtj2k) return "High-Throughput JPEG 2000";
    return DcmXfer(uid.c_str()).getXferName();
}

}  // namespace volfocus::io
