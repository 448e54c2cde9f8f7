#include "core/CommandLine.h"

#include "core/Assert.h"
#include "core/Format.h"
#include "core/ParseNumber.h"

#include <cstdlib>
#include <iostream>
#include <utility>

namespace volfocus {

namespace {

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

namespace {
std::string& failingProgram() {
    static std::string program;
    return program;
}
}  // namespace

void reportFailuresAs(std::string_view program) { failingProgram() = program; }

void fail(std::string_view message) {
    std::cerr << failingProgram() << ": " << message << "\n";
    std::exit(1);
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
    const Result<double> v = parseNumber(text);
    if (!v) reject(format("{} needs a number, not \"{}\".", option, text));
    return v ? *v : 0.0;
}

std::vector<double> CommandLine::numbers(int count, std::string_view form) {
    const std::string option = current();
    const std::string text = value();
    std::vector<double> values(static_cast<std::size_t>(count), 0.0);
    if (mistake_) return values;
    std::size_t start = 0;
    for (int i = 0; i < count; ++i) {
        const std::size_t comma = i + 1 < count ? text.find(',', start) : text.size();
        // A missing number reads as the empty text, which is none.
        const std::string_view part =
            comma == std::string::npos ? std::string_view() : std::string_view(text).substr(start, comma - start);
        const Result<double> v = parseNumber(part);
        if (!v) {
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
    if (const Result<long long> v = parseWholeNumber(std::string_view(text), min, max)) return *v;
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
        const auto width = parseWholeNumber(std::string_view(text).substr(0, x), min.width, max.width);
        const auto height = parseWholeNumber(std::string_view(text).substr(x + 1), min.height, max.height);
        if (width && height) return {*width, *height};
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
