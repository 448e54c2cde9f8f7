// The case.json parser (io/Json.h): any bytes give a value or an error, and
// what parses dumps to text that parses to the same dump.

#include "io/Json.h"

#include <cstdint>
#include <cstdlib>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    const auto json = volfocus::io::parseJson(text, "fuzz.json");
    if (!json) {
        if (json.error().message.empty()) std::abort();
        return 0;
    }
    const std::string dumped = json->dump();
    const auto again = volfocus::io::parseJson(dumped, "dumped.json");
    if (!again || again->dump() != dumped) std::abort();
    return 0;
}
