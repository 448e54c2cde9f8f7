// An object a C-STORE brings to the inbox (inbox/ReceivedObject.h): the
// first code a hostile sender's bytes reach. The request names the SOP
// Class and Instance UIDs the data set itself holds, so that the fuzzer
// gets past the UID checks to the pixel checks. Any bytes give an object
// with its series or a refusal with its reason.

#include "FuzzSupport.h"
#include "inbox/ReceivedObject.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcuid.h>

#include <cstdlib>
#include <string>
#include <variant>

namespace {

std::string uidIn(DcmFileFormat& file, const DcmTagKey& tag) {
    OFString value;
    file.getDataset()->findAndGetOFString(tag, value);
    return value.c_str();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    const auto path = fuzz::scratchDir() / "received.dcm";
    fuzz::writeFile(path, fuzz::asText(data, size));
    inbox::StoreRequest request{UID_CTImageStorage, "1.2.3"};
    try {  // DCMTK throws on some damaged files, which inspectReceivedObject refuses
        DcmFileFormat file;
        if (file.loadFile(path.c_str()).good()) {
            if (const std::string c = uidIn(file, DCM_SOPClassUID); !c.empty()) request.sopClassUid = c;
            request.sopInstanceUid = uidIn(file, DCM_SOPInstanceUID);
        }
    } catch (...) {}
    const auto checked = inbox::inspectReceivedObject(path, request);
    if (const auto* refused = std::get_if<inbox::StoreRefusal>(&checked)) {
        if (refused->reason.empty() || refused->status == inbox::kStatusSuccess) std::abort();
    } else if (std::get<inbox::ReceivedObject>(checked).seriesUid.empty()) {
        std::abort();
    }
    return 0;
}
