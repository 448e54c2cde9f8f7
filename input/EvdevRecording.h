#pragma once
// Raw evdev streams as text, so that 3D-mouse handling is tested without
// hardware (there is no /dev/input here) and a stream captured from a real
// device (volfocus-evdev-record) replays exactly. Event names are the
// kernel's (linux/input-event-codes.h), looked up through libevdev.
//
//   volfocus-evdev 1
//   name 3Dconnexion SpaceNavigator
//   id 046d c626
//   axis REL_X                  relative axis
//   axis ABS_RX -350 350        absolute axis with its declared range
//   button BTN_0
//   event 8000 EV_REL REL_X 12  microseconds from the start, type, code, value
//   unplug 150000               the device disappears (ENODEV) ...
//   plug 300000                 ... and comes back with the same description
//
// '#' starts a comment; blank lines are ignored.

#include "core/Result.h"

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::input {

struct RawEvent {
    std::int64_t timeUs = 0;
    std::uint16_t type = 0;  // EV_*
    std::uint16_t code = 0;
    std::int32_t value = 0;

    bool operator==(const RawEvent&) const = default;
};

struct EvdevAxis {
    std::uint16_t type = 0;  // EV_REL or EV_ABS
    std::uint16_t code = 0;
    std::int32_t minimum = 0;  // EV_ABS only: the declared range
    std::int32_t maximum = 0;

    bool operator==(const EvdevAxis&) const = default;
};

// What a device declares about itself (from libevdev, or a recording header).
struct EvdevDeviceInfo {
    std::string name;
    std::uint16_t vendor = 0;  // struct input_id's 16-bit USB vendor and product
    std::uint16_t product = 0;
    std::vector<EvdevAxis> axes;
    std::vector<std::uint16_t> buttons;  // EV_KEY codes, ascending

    bool operator==(const EvdevDeviceInfo&) const = default;
};

struct EvdevRecordLine {
    enum class Kind { Event, Unplug, Plug } kind = Kind::Event;
    RawEvent event;  // for Unplug and Plug only timeUs is used
};

struct EvdevRecording {
    EvdevDeviceInfo device;
    std::vector<EvdevRecordLine> lines;  // in time order
};

// `source` names the file in error messages.
Result<EvdevRecording> parseEvdevRecording(std::string_view text, std::string_view source);
Result<EvdevRecording> readEvdevRecording(const std::filesystem::path& path);
std::string toText(const EvdevRecording& recording);

// "EV_REL", "REL_X" <-> numbers; empty / false for unknown names.
std::string eventTypeName(std::uint16_t type);
std::string eventCodeName(std::uint16_t type, std::uint16_t code);
bool parseEventType(std::string_view name, std::uint16_t& type);
bool parseEventCode(std::uint16_t type, std::string_view name, std::uint16_t& code);

}  // namespace volfocus::input
