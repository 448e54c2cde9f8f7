// The render preset reader (core/RenderPreset.h): any bytes give a preset or
// an error, and whatever parses formats and parses back to the same preset.

#include "core/RenderPreset.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto preset = volfocus::parseRenderPreset(text, "fuzz.preset");
    if (!preset) {
        if (preset.error().message.empty()) std::abort();
        return 0;
    }
    const auto again = volfocus::parseRenderPreset(volfocus::formatRenderPreset(*preset), "formatted.preset");
    if (!again || *again != *preset) std::abort();
    // A preset that parses classifies every value to a colour and an opacity in [0, 1].
    for (double hu : {-1024.0, 0.0, 300.0, 3071.0}) {
        const auto c = volfocus::classify(*preset, preset->window, hu);
        for (int i = 0; i < 4; ++i)
            if (!(c[i] >= 0.0 && c[i] <= 1.0)) std::abort();
    }
    return 0;
}
