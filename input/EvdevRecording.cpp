#include "input/EvdevRecording.h"

#include "core/AtomicFile.h"
#include "core/Format.h"
#include "core/ParseNumber.h"

#include <libevdev/libevdev.h>

#include <algorithm>
#include <limits>
#include <sstream>

namespace volfocus::input {

namespace {
constexpr std::string_view kMagic = "volfocus-evdev 1";
constexpr std::size_t kMaxRecordingBytes = 256u << 20;

// The whole word as a T, into `out`; false, with `out` kept, if it is none.
template <typename T>
bool readNumber(std::string_view word, T& out, int base = 10) {
    const Result<T> number =
        parseWholeNumber<T>(word, std::numeric_limits<T>::min(), std::numeric_limits<T>::max(), base);
    if (number) out = *number;
    return number.ok();
}

std::vector<std::string> split(std::string_view line) {
    std::vector<std::string> words;
    std::istringstream in{std::string(line)};
    for (std::string word; in >> word;) words.push_back(word);
    return words;
}
}  // namespace

std::string eventTypeName(std::uint16_t type) {
    const char* name = libevdev_event_type_get_name(type);
    return name ? name : std::string();
}

std::string eventCodeName(std::uint16_t type, std::uint16_t code) {
    const char* name = libevdev_event_code_get_name(type, code);
    return name ? name : volfocus::format("{}", code);
}

bool parseEventType(std::string_view name, std::uint16_t& type) {
    const int value = libevdev_event_type_from_name_n(name.data(), name.size());
    if (value < 0) return false;
    type = static_cast<std::uint16_t>(value);
    return true;
}

bool parseEventCode(std::uint16_t type, std::string_view name, std::uint16_t& code) {
    const int value = libevdev_event_code_from_name_n(type, name.data(), name.size());
    if (value >= 0) {
        code = static_cast<std::uint16_t>(value);
        return true;
    }
    // Codes without a kernel name are written as numbers.
    return readNumber(name, code);
}

Result<EvdevRecording> parseEvdevRecording(std::string_view text, std::string_view source) {
    EvdevRecording recording;
    std::istringstream in{std::string(text)};
    std::string line;
    int lineNumber = 0;
    bool sawMagic = false;
    std::int64_t lastTime = 0;
    auto fail = [&](std::string_view why) {
        return Error{volfocus::format("{} line {}: {} (\"{}\").", source, lineNumber, why, line)};
    };
    while (std::getline(in, line)) {
        ++lineNumber;
        const auto hash = line.find('#');
        const std::string content = line.substr(0, hash);
        auto words = split(content);
        if (words.empty()) continue;
        if (!sawMagic) {
            if (content.find(kMagic) != 0) return fail("a recording starts with \"volfocus-evdev 1\"");
            sawMagic = true;
            continue;
        }
        const std::string& key = words[0];
        if (key == "name") {
            const auto start = content.find_first_not_of(" \t", content.find("name") + 4);
            recording.device.name = start == std::string::npos ? "" : content.substr(start);
            while (!recording.device.name.empty() &&
                   std::isspace(static_cast<unsigned char>(recording.device.name.back())))
                recording.device.name.pop_back();
        } else if (key == "id") {
            if (words.size() != 3 || !readNumber(words[1], recording.device.vendor, 16) ||
                !readNumber(words[2], recording.device.product, 16))
                return fail("\"id\" takes a hexadecimal vendor and product");
        } else if (key == "axis") {
            EvdevAxis axis;
            if (words.size() < 2) return fail("\"axis\" takes a code name");
            const bool rel = words[1].rfind("REL_", 0) == 0;
            axis.type = rel ? EV_REL : EV_ABS;
            if (!parseEventCode(axis.type, words[1], axis.code)) return fail("unknown axis code");
            if (rel && words.size() != 2) return fail("a relative axis has no range");
            if (!rel && (words.size() != 4 || !readNumber(words[2], axis.minimum) ||
                         !readNumber(words[3], axis.maximum) || axis.minimum >= axis.maximum))
                return fail("an absolute axis takes its range, minimum below maximum");
            recording.device.axes.push_back(axis);
        } else if (key == "button") {
            std::uint16_t code = 0;
            if (words.size() != 2 || !parseEventCode(EV_KEY, words[1], code)) return fail("unknown button code");
            recording.device.buttons.push_back(code);
        } else if (key == "event" || key == "unplug" || key == "plug") {
            EvdevRecordLine record;
            record.kind = key == "event"    ? EvdevRecordLine::Kind::Event
                          : key == "unplug" ? EvdevRecordLine::Kind::Unplug
                                            : EvdevRecordLine::Kind::Plug;
            const std::size_t expected = key == "event" ? 5 : 2;
            if (words.size() != expected || !readNumber(words[1], record.event.timeUs) || record.event.timeUs < 0)
                return fail(key == "event" ? "an event is \"event <us> <type> <code> <value>\""
                                           : "takes a time in microseconds");
            if (record.event.timeUs < lastTime) return fail("times must not decrease");
            lastTime = record.event.timeUs;
            if (key == "event") {
                if (!parseEventType(words[2], record.event.type)) return fail("unknown event type");
                if (!parseEventCode(record.event.type, words[3], record.event.code)) return fail("unknown event code");
                if (!readNumber(words[4], record.event.value)) return fail("the value is not an integer");
            }
            recording.lines.push_back(record);
        } else {
            return fail("unknown keyword");
        }
    }
    if (!sawMagic) return Error{volfocus::format("{} is empty; a recording starts with \"volfocus-evdev 1\".", source)};
    std::sort(recording.device.buttons.begin(), recording.device.buttons.end());
    return recording;
}

Result<EvdevRecording> readEvdevRecording(const std::filesystem::path& path) {
    VOLFOCUS_TRY(auto text, readFile(path, kMaxRecordingBytes));
    return parseEvdevRecording(text, path.string());
}

std::string toText(const EvdevRecording& recording) {
    std::string out(kMagic);
    out += "\nname " + recording.device.name + "\n";
    char id[32];
    std::snprintf(id, sizeof id, "id %04x %04x\n", recording.device.vendor, recording.device.product);
    out += id;
    for (const auto& axis : recording.device.axes) {
        out += "axis " + eventCodeName(axis.type, axis.code);
        if (axis.type == EV_ABS) out += volfocus::format(" {} {}", axis.minimum, axis.maximum);
        out += "\n";
    }
    for (auto button : recording.device.buttons) out += "button " + eventCodeName(EV_KEY, button) + "\n";
    for (const auto& line : recording.lines) {
        switch (line.kind) {
        case EvdevRecordLine::Kind::Event:
            out += volfocus::format("event {} {} {} {}\n", line.event.timeUs, eventTypeName(line.event.type),
                                    eventCodeName(line.event.type, line.event.code), line.event.value);
            break;
        case EvdevRecordLine::Kind::Unplug: out += volfocus::format("unplug {}\n", line.event.timeUs); break;
        case EvdevRecordLine::Kind::Plug: out += volfocus::format("plug {}\n", line.event.timeUs); break;
        }
    }
    return out;
}

}  // namespace volfocus::input
