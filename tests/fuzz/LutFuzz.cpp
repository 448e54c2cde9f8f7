// The thesis .lut reader (core/LutFile.h): any bytes give entries or an
// error, and whatever parses formats and parses back to the same entries.

#include "core/LutFile.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto lut = volfocus::parseLut(text, "fuzz.lut");
    if (!lut) {
        if (lut.error().message.empty()) std::abort();
        return 0;
    }
    const auto again = volfocus::parseLut(volfocus::formatLut(*lut), "formatted.lut");
    if (!again || *again != *lut) std::abort();
    return 0;
}
