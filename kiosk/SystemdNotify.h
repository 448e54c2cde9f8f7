#pragma once
// sd_notify(3) without libsystemd: one datagram to $NOTIFY_SOCKET per
// message (READY=1, WATCHDOG=1, STOPPING=1, STATUS=...). Does nothing when
// the kiosk is not run by systemd.

#include <string>

namespace volfocus::kiosk {

bool notifySystemd(const std::string& message);

}  // namespace volfocus::kiosk
