#include "kiosk/SystemdWatchdog.h"

#include "core/ParseNumber.h"

#include <algorithm>

namespace volfocus::kiosk {

SystemdWatchdog::SystemdWatchdog(const char* watchdogUsec, Notify notify) : notify_(std::move(notify)) {
    // A ping a second, or twice per WatchdogSec= where systemd asks for a
    // shorter one (sd_watchdog_enabled(3): WATCHDOG_USEC).
    if (const auto us = parseWholeNumber<std::int64_t>(watchdogUsec ? watchdogUsec : "", 1))
        everyUs_ = std::min<std::int64_t>(everyUs_, *us / 2);
}

void SystemdWatchdog::frameDone(std::int64_t wallUs) {
    if (!ready_) {
        notify_("READY=1\nSTATUS=Showing the case selection");
        ready_ = true;
    }
    if (wallUs - lastPingUs_ >= everyUs_) {
        notify_("WATCHDOG=1");
        lastPingUs_ = wallUs;
    }
}

void SystemdWatchdog::stopping() { notify_("STOPPING=1"); }

}  // namespace volfocus::kiosk
