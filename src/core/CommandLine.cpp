#include "core/CommandLine.h"

#include "core/Assert.h"
#include "core/Format.h"

#include <charconv>
#include <cmath>
#include <iostream>
#include <system_error>
#include <utility>

namespace volfocus {

namespace {

// The whole of `text` as a T, or nothing: no sign, space or suffix around it
// (std::from_chars, which also ignores the locale).
template <typename T>
std::optional<T> parseWhole(std::string_view text) {
    T v{};
    const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
    if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
    return v;
}

// "a", "a or b", "a, b or c".
std::string alternatives(const std::vector<std::string_view>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (i > 0) out += i + 1 == names.size() ? " or " : ", ";
        out += names[i];
    }
    return out;
}

}  // namespace

int usageError(std::string_view program, std::string_view message, std::string_view usage) {
    std::cerr << program << ": " << message << "\n" << usage;
    return kExitUsage;
}

CommandLine::CommandLine(int argc, const char* const* argv) {
    for (int i = 1; i < argc; ++i) arguments_.emplace_back(argv[i]);
}

CommandLine::CommandLine(std::vector<std::string> arguments) : arguments_(std::move(arguments)) {}

bool CommandLine::next() {
    if (mistake_ || next_ >= arguments_.size()) return false;
    ++next_;
    return true;
}

const std::string& CommandLine::current() const {
    VOLFOCUS_ASSERT(next_ > 0, "next() steps to an argument before it is read");
    return arguments_[next_ - 1];
}

bool CommandLine::isOption() const { return current().size() > 1 && current()[0] == '-'; }

std::string CommandLine::value() {
    if (mistake_) return {};
    if (next_ >= arguments_.size()) {
        reject(format("{} needs a value.", current()));
        return {};
    }
    return arguments_[next_++];
}

double CommandLine::number() {
    const std::string option = current();
    const std::string text = value();
    if (mistake_) return 0.0;
    const std::optional<double> v = parseWhole<double>(text);
    if (!v || !std::isfinite(*v)) reject(format("{} needs a number, not \"{}\".", option, text));
    return v.value_or(0.0);
}

std::vector<double> CommandLine::numbers(int count, std::string_view form) {
    const std::string option = current();
    const std::string text = value();
    std::vector<double> values(static_cast<std::size_t>(count), 0.0);
    if (mistake_) return values;
    std::size_t start = 0;
    for (int i = 0; i < count; ++i) {
        const std::size_t comma = i + 1 < count ? text.find(',', start) : text.size();
        const std::optional<double> v =
            comma == std::string::npos ? std::nullopt : parseWhole<double>(text.substr(start, comma - start));
        if (!v || !std::isfinite(*v)) {
            reject(format("{} needs {} numbers as {}, not \"{}\".", option, count, form, text));
            return std::vector<double>(static_cast<std::size_t>(count), 0.0);
        }
        values[static_cast<std::size_t>(i)] = *v;
        start = comma + 1;
    }
    return values;
}

long long CommandLine::integer(long long min, long long max) {
    const std::string option = current();
    const std::string text = value();
    if (mistake_) return min;
    const std::optional<long long> v = parseWhole<long long>(text);
    if (v && *v >= min && *v <= max) return *v;
    if (max != kNoLimit) {
        reject(format("{} needs a whole number from {} to {}, not \"{}\".", option, min, max, text));
    } else if (min == 1) {
        reject(format("{} needs a positive whole number, not \"{}\".", option, text));
    } else {
        reject(format("{} needs a whole number of at least {}, not \"{}\".", option, min, text));
    }
    return min;
}

PixelSize CommandLine::size(PixelSize min, PixelSize max) {
    const std::string option = current();
    const std::string text = value();
    if (mistake_) return min;
    const std::size_t x = text.find('x');
    if (x != std::string::npos) {
        const auto width = parseWhole<int>(std::string_view(text).substr(0, x));
        const auto height = parseWhole<int>(std::string_view(text).substr(x + 1));
        if (width && height && *width >= min.width && *width <= max.width && *height >= min.height &&
            *height <= max.height) {
            return {*width, *height};
        }
    }
    reject(format("{} takes WxH from {}x{} to {}x{}, not \"{}\".", option, min.width, min.height, max.width, max.height,
                  text));
    return min;
}

std::size_t CommandLine::chooseAmong(const std::vector<std::string_view>& names) {
    const std::string option = current();
    const std::string text = value();
    if (mistake_) return names.size();
    for (std::size_t i = 0; i < names.size(); ++i) {
        if (names[i] == text) return i;
    }
    reject(format("{} is {}, not \"{}\".", option, alternatives(names), text));
    return names.size();
}

void CommandLine::unknown() {
    reject(isOption() ? format("unknown option \"{}\".", current()) : format("unexpected argument \"{}\".", current()));
}

void CommandLine::reject(std::string sentence) {
    if (!mistake_) mistake_ = Error{std::move(sentence)};
}

}  // namespace volfocus
