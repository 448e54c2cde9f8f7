#include "input/InputEvent.h"

#include "core/Format.h"
#include "core/ParseNumber.h"

#include <cstdio>
#include <sstream>
#include <type_traits>
#include <vector>

namespace volfocus::input {

namespace {
constexpr const char* kDeviceNames[] = {"mouse", "keyboard", "joystick", "spacemouse"};
constexpr const char* kTypeNames[] = {"move", "click", "wheel", "button", "axes", "key", "added", "removed"};

template <typename Enum, std::size_t N>
bool parseName(std::string_view word, const char* const (&names)[N], Enum& out) {
    for (std::size_t i = 0; i < N; ++i) {
        if (word == names[i]) {
            out = static_cast<Enum>(i);
            return true;
        }
    }
    return false;
}

std::string exact(double value) {
    // %.17g round-trips every double.
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.17g", value);
    return buffer;
}
}  // namespace

const char* toString(DeviceClass device) { return kDeviceNames[static_cast<int>(device)]; }
const char* toString(InputType type) { return kTypeNames[static_cast<int>(type)]; }

std::string toText(const InputEvent& e) {
    std::string line = volfocus::format("{} {} {} {} {} {}", e.timeUs, toString(e.type), toString(e.device), e.deviceId,
                                        e.button, e.pressed ? 1 : 0);
    for (double v : {e.x, e.y, e.dx, e.dy}) line += " " + exact(v);
    for (double v : e.axes) line += " " + exact(v);
    return line;
}

Result<InputEvent> parseInputEvent(std::string_view line) {
    std::vector<std::string> words;
    std::istringstream in{std::string(line)};
    for (std::string word; in >> word;) words.push_back(word);
    constexpr std::size_t kWords = 6 + 4 + kMaxAxes;
    if (words.size() != kWords) {
        return Error{
            volfocus::format("The input event \"{}\" has {} fields; an event has {}.", line, words.size(), kWords)};
    }
    InputEvent e;
    auto integer = [&](std::size_t i, auto& out) {
        const auto number = parseWholeNumber<std::remove_reference_t<decltype(out)>>(words[i]);
        if (number) out = *number;
        return number.ok();
    };
    auto real = [&](std::size_t i, double& out) {
        const Result<double> number = parseNumber(words[i]);
        if (number) out = *number;
        return number.ok();
    };
    int pressed = 0;
    bool ok = integer(0, e.timeUs) && parseName(words[1], kTypeNames, e.type) &&
              parseName(words[2], kDeviceNames, e.device) && integer(3, e.deviceId) && integer(4, e.button) &&
              integer(5, pressed) && (pressed == 0 || pressed == 1) && real(6, e.x) && real(7, e.y) && real(8, e.dx) &&
              real(9, e.dy);
    for (std::size_t a = 0; ok && a < kMaxAxes; ++a) ok = real(10 + a, e.axes[a]);
    if (!ok)
        return Error{volfocus::format("The input event \"{}\" does not parse: expected \"<timeUs> <type> "
                                      "<device> <id> <button> <0|1> <x> <y> <dx> <dy>\" and six axes.",
                                      line)};
    e.pressed = pressed == 1;
    return e;
}

}  // namespace volfocus::input
