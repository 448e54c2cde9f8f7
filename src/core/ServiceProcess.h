#pragma once
// What the long-running services (volfocus-inbox, volfocus-outbox, each a
// systemd unit) do the same way around their work: SIGTERM and SIGINT ask
// them to stop, a peer that closes its connection fails that write (EPIPE)
// instead of ending the process (SIGPIPE), and nothing thrown leaves main
// without a line in the log.

#include <atomic>
#include <functional>
#include <string_view>

namespace volfocus {

// sysexits.h's EX_SOFTWARE: an internal error.
inline constexpr int kExitSoftware = 70;

// Installs the handlers; the flag it returns turns true at the first
// SIGTERM or SIGINT, and SIGPIPE is ignored from then on.
const std::atomic<bool>& stopOnTermOrInt();

// `run`'s exit code; what it throws is logged ("Out of memory.",
// "Internal error: WHAT.") and gives kExitSoftware.
int runLogged(const std::function<int()>& run, const std::function<void(std::string_view)>& log);

// PS3.5 6.2: an AE title is 1 to 16 characters, no backslash or control
// ones, neither starting nor ending with a space.
bool isAeTitle(std::string_view title);

}  // namespace volfocus
