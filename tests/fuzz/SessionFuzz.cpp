// Recorded kiosk sessions (kiosk/ui/SessionFile.h): any bytes give a session
// or an error, and what is written reads back unchanged.

#include "FuzzSupport.h"
#include "kiosk/ui/SessionFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    fuzz::requireStableRoundTrip(
        fuzz::asText(data, size), [](std::string_view t) { return ui::parseSession(t, "fuzz.session"); },
        [](const ui::Session& s) { return ui::toText(s); });
    return 0;
}
