#pragma once
// The command line of every VolFocus program, read front to back:
//
//     CommandLine line(argc, argv);
//     while (line.next()) {
//         if (line.is("--out")) o.out = line.value();
//         else if (line.is("--mapping")) o.mapping = line.choice(kMappings);
//         else if (line.isHelp()) o.help = true;
//         else line.unknown();
//     }
//     if (!line.ok()) return usageError("volfocus-render", line.error().message, kUsage);
//
// The first mistake is kept as an Error whose sentence names the option and
// the text given, and it ends the reading: next() is false from then on, so
// a parser checks once after its loop instead of after every option.

#include "core/Result.h"

#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace volfocus {

// sysexits.h's EX_USAGE: the command line was wrong. Every program returns it
// for a usage error, and 1 (or its own sysexits code) for a failure at work.
inline constexpr int kExitUsage = 64;

// "PROGRAM: MESSAGE" and then the usage, on stderr; returns kExitUsage.
int usageError(std::string_view program, std::string_view message, std::string_view usage);

// A program's failure at work, for the mains whose every step must succeed
// (the CLIs and benchmarks): "PROGRAM: MESSAGE" on stderr, then exit(1).
// PROGRAM is the name given to reportFailuresAs, first thing in main.
void reportFailuresAs(std::string_view program);
[[noreturn]] void fail(std::string_view message);
template <typename T>
T orFail(Result<T> result) {
    if (!result) fail(result.error().message);
    return std::move(result).value();
}
inline void orFail(Result<void> result) {
    if (!result) fail(result.error().message);
}

// One of the words an option accepts and what it means.
template <typename T>
struct Choice {
    std::string_view name;
    T value;
};

struct PixelSize {
    int width = 0;
    int height = 0;
};

class CommandLine {
public:
    CommandLine(int argc, const char* const* argv);  // argv[0], the program, is skipped
    explicit CommandLine(std::vector<std::string> arguments);

    // Steps to the next argument; false at the end or after a mistake.
    bool next();
    const std::string& current() const;
    bool is(std::string_view option) const { return current() == option; }
    bool isHelp() const { return is("--help") || is("-h"); }
    // "-x" or "--x"; anything else (including "-") is a positional argument.
    bool isOption() const;

    // The argument after the current option, which it takes as its value;
    // "--out needs a value." at the end of the line. The typed readers say
    // what they take and quote what was given: "--step needs a number, not
    // \"fast\"."; they return an unusable value after a mistake (ok() says).
    std::string value();
    double number();
    static constexpr long long kNoLimit = std::numeric_limits<long long>::max();
    long long integer(long long min, long long max = kNoLimit);
    PixelSize size(PixelSize min, PixelSize max);  // WxH, such as 640x480
    // `count` finite numbers separated by commas, such as X,Y,Z; `form`
    // names them in the message ("--locate needs X,Y,Z, ...").
    std::vector<double> numbers(int count, std::string_view form);
    template <typename T, std::size_t N>
    T choice(const Choice<T> (&choices)[N]);  // "--view is 3d, axial or quad, not \"top\"."

    // The current argument is none the program knows.
    void unknown();
    // Any other mistake, as a sentence carrying its values; the first one is kept.
    void reject(std::string sentence);

    bool ok() const { return !mistake_; }
    const Error& error() const { return *mistake_; }

private:
    // The index of the value among `names`, or names.size() after a mistake.
    std::size_t chooseAmong(const std::vector<std::string_view>& names);

    std::vector<std::string> arguments_;
    std::size_t next_ = 0;  // the argument after the current one
    std::optional<Error> mistake_;
};

template <typename T, std::size_t N>
T CommandLine::choice(const Choice<T> (&choices)[N]) {
    static_assert(N > 0);
    std::vector<std::string_view> names;
    for (const Choice<T>& c : choices) names.push_back(c.name);
    const std::size_t chosen = chooseAmong(names);
    return choices[chosen < N ? chosen : 0].value;
}

}  // namespace volfocus
