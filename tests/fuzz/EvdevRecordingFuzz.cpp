// Recorded input-device streams (input/EvdevRecording.h): any bytes give a
// recording or an error, and what is written reads back unchanged.

#include "FuzzSupport.h"
#include "input/EvdevRecording.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    fuzz::requireStableRoundTrip(
        fuzz::asText(data, size), [](std::string_view t) { return input::parseEvdevRecording(t, "fuzz.evdev"); },
        [](const input::EvdevRecording& r) { return input::toText(r); });
    return 0;
}
