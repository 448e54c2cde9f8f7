#include "core/ParseNumber.h"

#include <cmath>

namespace volfocus {

Result<double> parseNumber(std::string_view text) {
    double value = 0.0;
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
    if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(value)) {
        return Error{format("\"{}\" is not a finite number.", text)};
    }
    return value;
}

}  // namespace volfocus
