#pragma once
// The one reading of a number from text for every VolFocus file format and
// command line: the whole text is the number (std::from_chars, so no locale:
// "1.5" reads the same under de_DE, and "1,5" is refused everywhere), or an
// Error quoting it. No spaces around it (callers that allow them trim first),
// no leading '+', no suffix; inf and nan are refused, since no value VolFocus
// reads has a use for them and a NaN passes every range check.

#include "core/Format.h"
#include "core/Result.h"

#include <charconv>
#include <concepts>
#include <limits>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace volfocus {

// A finite double, such as "12", "-0.5" or "1e3".
Result<double> parseNumber(std::string_view text);

// A whole number from `min` to `max` in `base` (16 reads "1a2b", with no "0x").
template <std::integral T>
Result<T> parseWholeNumber(std::string_view text, T min = std::numeric_limits<T>::min(),
                           T max = std::numeric_limits<T>::max(), int base = 10) {
    T value{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value, base);
    if (end != text.data() + text.size() || (ec != std::errc() && ec != std::errc::result_out_of_range)) {
        return Error{base == 10 ? format("\"{}\" is not a whole number.", text)
                                : format("\"{}\" is not a whole number in base {}.", text, base)};
    }
    // Printed as numbers, also where T is a character type.
    using Printed = std::conditional_t<std::is_signed_v<T>, long long, unsigned long long>;
    if (ec == std::errc::result_out_of_range || value < min || value > max) {
        return Error{format("\"{}\" is outside {} to {}.", text, static_cast<Printed>(min), static_cast<Printed>(max))};
    }
    return value;
}

}  // namespace volfocus
