#include "input/EvdevDevice.h"

#include "core/Format.h"

#include <libevdev/libevdev.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <unistd.h>

namespace volfocus::input {

namespace {
InputEvent deviceEvent(InputType type, int id, std::int64_t timeUs) {
    InputEvent e;
    e.type = type;
    e.device = DeviceClass::SpaceMouse;
    e.deviceId = id;
    e.timeUs = timeUs;
    return e;
}

RawEvent toRaw(const input_event& ev) {
    RawEvent raw;
    raw.timeUs =
        static_cast<std::int64_t>(ev.input_event_sec) * 1'000'000 + static_cast<std::int64_t>(ev.input_event_usec);
    raw.type = ev.type;
    raw.code = ev.code;
    raw.value = ev.value;
    return raw;
}
}  // namespace

EvdevDeviceInfo describe(const libevdev* device) {
    EvdevDeviceInfo info;
    const char* name = libevdev_get_name(device);
    info.name = name ? name : "";
    info.vendor = static_cast<std::uint16_t>(libevdev_get_id_vendor(device));
    info.product = static_cast<std::uint16_t>(libevdev_get_id_product(device));
    for (unsigned code = 0; code < kMaxAxes; ++code) {
        if (libevdev_has_event_code(device, EV_REL, code))
            info.axes.push_back({EV_REL, static_cast<std::uint16_t>(code), 0, 0});
        if (libevdev_has_event_code(device, EV_ABS, code)) {
            info.axes.push_back({EV_ABS, static_cast<std::uint16_t>(code), libevdev_get_abs_minimum(device, code),
                                 libevdev_get_abs_maximum(device, code)});
        }
    }
    for (unsigned code = 0; code <= KEY_MAX; ++code) {
        if (libevdev_has_event_code(device, EV_KEY, code)) info.buttons.push_back(static_cast<std::uint16_t>(code));
    }
    return info;
}

Result<EvdevDevice> EvdevDevice::open(const std::filesystem::path& path, bool grab) {
    EvdevDevice device;
    device.path_ = path;
    device.fd_ = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
    if (device.fd_ < 0) {
        return Error{volfocus::format("Cannot open the input device {}: {}.", path.string(), std::strerror(errno))};
    }
    const int rc = libevdev_new_from_fd(device.fd_, &device.device_);
    if (rc < 0) {
        return Error{volfocus::format("{} is not an evdev device: {}.", path.string(), std::strerror(-rc))};
    }
    device.info_ = describe(device.device_);
    // Kernel timestamps on the clock the kiosk measures latency with.
    libevdev_set_clock_id(device.device_, CLOCK_MONOTONIC);
    if (grab) {
        const int grabRc = libevdev_grab(device.device_, LIBEVDEV_GRAB);
        if (grabRc < 0) {
            return Error{volfocus::format("Cannot grab the input device {} ({}): {}; another program holds it.",
                                          path.string(), device.info_.name, std::strerror(-grabRc))};
        }
        device.grabbed_ = true;
    }
    return device;
}

EvdevDevice::EvdevDevice(EvdevDevice&& other) noexcept { *this = std::move(other); }

EvdevDevice& EvdevDevice::operator=(EvdevDevice&& other) noexcept {
    if (this != &other) {
        close();
        path_ = std::move(other.path_);
        info_ = std::move(other.info_);
        fd_ = std::exchange(other.fd_, -1);
        device_ = std::exchange(other.device_, nullptr);
        grabbed_ = std::exchange(other.grabbed_, false);
    }
    return *this;
}

EvdevDevice::~EvdevDevice() { close(); }

void EvdevDevice::close() {
    if (device_) {
        if (grabbed_) libevdev_grab(device_, LIBEVDEV_UNGRAB);
        libevdev_free(device_);
        device_ = nullptr;
    }
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
    grabbed_ = false;
}

Result<void> EvdevDevice::read(std::vector<RawEvent>& out) {
    unsigned flags = LIBEVDEV_READ_FLAG_NORMAL;
    for (;;) {
        input_event ev{};
        const int rc = libevdev_next_event(device_, flags, &ev);
        if (rc == LIBEVDEV_READ_STATUS_SUCCESS) {
            out.push_back(toRaw(ev));
        } else if (rc == LIBEVDEV_READ_STATUS_SYNC) {
            // SYN_DROPPED (or a sync event while syncing): drain the
            // differences libevdev computed, then read normally again.
            if (flags == LIBEVDEV_READ_FLAG_NORMAL) {
                flags = LIBEVDEV_READ_FLAG_SYNC;
            } else {
                out.push_back(toRaw(ev));
            }
        } else if (rc == -EAGAIN) {
            if (flags == LIBEVDEV_READ_FLAG_SYNC) {
                flags = LIBEVDEV_READ_FLAG_NORMAL;
                continue;
            }
            return success();
        } else {
            return Error{volfocus::format("The input device {} ({}) stopped: {}.", path_.string(), info_.name,
                                          std::strerror(-rc))};
        }
    }
}

bool EvdevDevice::hasEvents() const {
    // libevdev's own queue, or the file's (a poll(2) that does not wait); an
    // error counts as events, so that read() reports it.
    return libevdev_has_event_pending(device_) != 0;
}

SpaceMouseHub::SpaceMouseHub(std::filesystem::path directory, bool grab, SpaceMouseSettings settings,
                             std::int64_t rescanIntervalUs)
    : directory_(std::move(directory)), grab_(grab), settings_(settings), rescanIntervalUs_(rescanIntervalUs) {}

void SpaceMouseHub::rescan(std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log) {
    std::error_code ec;
    std::set<std::string> present;
    for (const auto& entry : std::filesystem::directory_iterator(directory_, ec)) {
        const std::string name = entry.path().filename().string();
        if (name.rfind("event", 0) != 0) continue;
        const std::string path = entry.path().string();
        present.insert(path);
        if (devices_.count(path) || ignored_.count(path)) continue;
        // Describe without grabbing first: only 3D mice are taken.
        auto probe = EvdevDevice::open(entry.path(), false);
        if (!probe) {
            ignored_.insert(path);  // unreadable nodes are retried once they reappear
            continue;
        }
        if (!isSpaceMouse(probe->info())) {
            ignored_.insert(path);
            continue;
        }
        auto device = EvdevDevice::open(entry.path(), grab_);
        if (!device) {
            log.push_back(device.error().message);
            ignored_.insert(path);
            continue;
        }
        const int id = nextId_++;
        log.push_back(volfocus::format("3D mouse \"{}\" ({}) is device {}{}.", device->info().name, path, id,
                                       device->grabbed() ? ", grabbed" : ""));
        SpaceMouseTranslator translator(device->info(), id, settings_);
        devices_.emplace(path, Open{std::move(device.value()), std::move(translator)});
        out.push_back(deviceEvent(InputType::DeviceAdded, id, nowUs));
    }
    // A node that disappeared may come back as another device.
    for (auto it = ignored_.begin(); it != ignored_.end();) {
        it = present.count(*it) ? std::next(it) : ignored_.erase(it);
    }
}

bool SpaceMouseHub::hasEvents() const {
    return std::any_of(devices_.begin(), devices_.end(), [](const auto& d) { return d.second.device.hasEvents(); });
}

void SpaceMouseHub::poll(std::int64_t nowUs, std::vector<InputEvent>& out, std::vector<std::string>& log) {
    if (!lastScanUs_ || nowUs - *lastScanUs_ >= rescanIntervalUs_) {
        lastScanUs_ = nowUs;
        rescan(nowUs, out, log);
    }
    std::vector<RawEvent> raw;
    for (auto it = devices_.begin(); it != devices_.end();) {
        raw.clear();
        auto status = it->second.device.read(raw);
        for (const auto& event : raw) it->second.translator.feed(event, out);
        if (!status) {
            log.push_back(status.error().message);
            it->second.translator.release(nowUs, out);
            out.push_back(deviceEvent(InputType::DeviceRemoved, it->second.translator.deviceId(), nowUs));
            it = devices_.erase(it);
            continue;
        }
        it->second.translator.poll(nowUs, out);
        ++it;
    }
}

EvdevReplay::EvdevReplay(EvdevRecording recording, int deviceId, std::int64_t startUs, SpaceMouseSettings settings)
    : recording_(std::move(recording)), deviceId_(deviceId), startUs_(startUs), settings_(settings) {
    translator_.emplace(recording_.device, deviceId_, settings_);
}

bool EvdevReplay::lineDue(std::int64_t nowUs) const {
    return next_ < recording_.lines.size() && startUs_ + recording_.lines[next_].event.timeUs <= nowUs;
}

bool EvdevReplay::due(std::int64_t nowUs) const { return !announced_ || lineDue(nowUs); }

void EvdevReplay::poll(std::int64_t nowUs, std::vector<InputEvent>& out) {
    if (!announced_) {
        announced_ = true;
        out.push_back(deviceEvent(InputType::DeviceAdded, deviceId_, startUs_));
    }
    while (lineDue(nowUs)) {
        const auto& line = recording_.lines[next_++];
        RawEvent event = line.event;
        event.timeUs += startUs_;
        switch (line.kind) {
        case EvdevRecordLine::Kind::Event:
            if (translator_) translator_->feed(event, out);
            break;
        case EvdevRecordLine::Kind::Unplug:
            if (translator_) {
                translator_->release(event.timeUs, out);
                translator_.reset();
                out.push_back(deviceEvent(InputType::DeviceRemoved, deviceId_, event.timeUs));
            }
            break;
        case EvdevRecordLine::Kind::Plug:
            if (!translator_) {
                translator_.emplace(recording_.device, deviceId_, settings_);
                out.push_back(deviceEvent(InputType::DeviceAdded, deviceId_, event.timeUs));
            }
            break;
        }
    }
    if (translator_) translator_->poll(nowUs, out);
}

}  // namespace volfocus::input
