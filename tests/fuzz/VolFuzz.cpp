// The thesis .vol header (io/VolFile.h, B.3.1), read from a file beside a
// 64 KiB raw file named data.raw: any header gives a volume or an error,
// and no header makes the reader allocate past its cap.

#include "FuzzSupport.h"
#include "io/VolFile.h"

#include <string>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace volfocus;
    using namespace volfocus::io;
    static const bool rawWritten = [] {
        fuzz::writeFile(fuzz::scratchDir() / "data.raw", std::string(65536, '\x5a'));
        return true;
    }();
    (void)rawWritten;
    const auto header = fuzz::scratchDir() / "fuzz.vol";
    fuzz::writeFile(header, fuzz::asText(data, size));
    VolReadOptions options;
    options.maxBytes = std::size_t{1} << 20;
    const auto vol = readVolFile(header, options);
    if (!vol) fuzz::requireMessage(vol.error());
    return 0;
}
