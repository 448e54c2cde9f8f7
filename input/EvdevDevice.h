#pragma once
// 3D mice on /dev/input/event*, read with libevdev: one EvdevDevice owns an
// open node (grabbed with EVIOCGRAB, so the desktop or SDL's joystick
// driver does not also act on the puck), the hub finds devices as they are
// plugged in and drops them when they go, and EvdevReplay plays a recorded
// stream through the same translator for tests and demos.

#include "core/Result.h"
#include "input/EvdevRecording.h"
#include "input/InputEvent.h"
#include "input/SpaceMouse.h"

#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

struct libevdev;

namespace volfocus::input {

class EvdevDevice {
public:
    // Opens without blocking, reads the description, sets the timestamps to
    // CLOCK_MONOTONIC (std::chrono::steady_clock) and, if `grab`, grabs it.
    static Result<EvdevDevice> open(const std::filesystem::path& path, bool grab);

    EvdevDevice(EvdevDevice&& other) noexcept;
    EvdevDevice& operator=(EvdevDevice&& other) noexcept;
    EvdevDevice(const EvdevDevice&) = delete;
    EvdevDevice& operator=(const EvdevDevice&) = delete;
    ~EvdevDevice();

    const EvdevDeviceInfo& info() const { return info_; }
    const std::filesystem::path& path() const { return path_; }
    bool grabbed() const { return grabbed_; }

    // Appends every pending event without blocking. After SYN_DROPPED the
    // device state is resynchronised (libevdev's sync mode) and the
    // differences arrive as ordinary events. An Error means the device is
    // gone (unplugged) or broken; the caller drops it.
    Result<void> read(std::vector<RawEvent>& out);
    // Whether read() would return anything (or an Error), without reading.
    bool hasEvents() const;

private:
    EvdevDevice() = default;
    void close();

    std::filesystem::path path_;
    int fd_ = -1;
    libevdev* device_ = nullptr;
    EvdevDeviceInfo info_;
    bool grabbed_ = false;
};

// Reads the description a libevdev device declares.
EvdevDeviceInfo describe(const libevdev* device);

// Finds 3D mice in a directory of event nodes (rescanned, since devices come
// and go; nodes that are not 3D mice are remembered and skipped), reads
// them, and turns unplugging into DeviceRemoved with every axis at rest.
class SpaceMouseHub {
public:
    explicit SpaceMouseHub(std::filesystem::path directory = "/dev/input", bool grab = true,
                           SpaceMouseSettings settings = {}, std::int64_t rescanIntervalUs = 1'000'000);

    // `log` receives one sentence per device found, refused or lost.
    void poll(std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log);
    // Whether a device has events poll() would read, without reading them.
    bool hasEvents() const;
    std::size_t deviceCount() const { return devices_.size(); }

private:
    struct Open {
        EvdevDevice device;
        SpaceMouseTranslator translator;
    };
    void rescan(std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log);

    std::filesystem::path directory_;
    bool grab_;
    SpaceMouseSettings settings_;
    std::int64_t rescanIntervalUs_;
    std::optional<std::int64_t> lastScanUs_;
    std::map<std::string, Open> devices_;  // by node path
    std::set<std::string> ignored_;        // nodes that are not 3D mice
    int nextId_ = 1;
};

// A recorded stream played against the clock: events whose time (from
// `startUs`) has come are fed to a translator; "unplug" and "plug" lines
// behave like the real thing (DeviceRemoved with a release, DeviceAdded).
class EvdevReplay {
public:
    EvdevReplay(EvdevRecording recording, int deviceId, std::int64_t startUs, SpaceMouseSettings settings = {});

    void poll(std::int64_t nowUs, std::vector<InputEvent>& out);
    // Whether poll(nowUs) would play anything.
    bool due(std::int64_t nowUs) const;
    bool finished() const { return next_ >= recording_.lines.size(); }
    bool plugged() const { return translator_.has_value(); }

private:
    bool lineDue(std::int64_t nowUs) const;  // the next recorded line's time has come

    EvdevRecording recording_;
    int deviceId_;
    std::int64_t startUs_;
    SpaceMouseSettings settings_;
    std::size_t next_ = 0;
    bool announced_ = false;
    std::optional<SpaceMouseTranslator> translator_;
};

}  // namespace volfocus::input
