// The thesis .sna snapshot reader (io/SnapshotFile.h): any bytes give a
// snapshot (unknown keys reported, values clamped) or an error, and what it
// writes it reads back unchanged.

#include "FuzzSupport.h"
#include "io/SnapshotFile.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    using namespace volfocus::io;
    fuzz::requireStableRoundTrip(
        fuzz::asText(data, size), [](std::string_view t) { return parseSnapshot(t, "fuzz.sna"); },
        [](const SnapshotRead& r) { return formatSnapshot(r.snapshot); });
    return 0;
}
