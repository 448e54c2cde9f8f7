#pragma once
// The kiosk's side of its systemd service (systemd/volfocus-kiosk.service,
// Type=notify, WatchdogSec=): READY=1 after the first frame, WATCHDOG=1 pings
// paced by the frames themselves, so that a hung frame stops them and
// systemd restarts the kiosk; STOPPING=1 on the way out.

#include <cstdint>
#include <functional>
#include <string>

namespace volfocus::kiosk {

class SystemdWatchdog {
public:
    using Notify = std::function<bool(const std::string& message)>;

    // `watchdogUsec`: $WATCHDOG_USEC as systemd sets it (null when unset).
    // `notify` sends one message (notifySystemd, or a test's).
    SystemdWatchdog(const char* watchdogUsec, Notify notify);

    // After each frame, at `wallUs` (steady clock).
    void frameDone(std::int64_t wallUs);
    void stopping();

    std::int64_t pingEveryUs() const { return everyUs_; }

private:
    Notify notify_;
    std::int64_t everyUs_ = 1'000'000;
    std::int64_t lastPingUs_ = -10'000'000;  // the first frame pings
    bool ready_ = false;
};

}  // namespace volfocus::kiosk
