#include "core/ServiceProcess.h"

#include "core/Format.h"

#include <csignal>
#include <exception>
#include <new>

namespace volfocus {

namespace {
std::atomic<bool> gStop{false};
extern "C" void requestStop(int) { gStop.store(true); }
}  // namespace

const std::atomic<bool>& stopOnTermOrInt() {
    struct sigaction action {};
    action.sa_handler = requestStop;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGTERM, &action, nullptr);
    ::sigaction(SIGINT, &action, nullptr);
    std::signal(SIGPIPE, SIG_IGN);
    return gStop;
}

int runLogged(const std::function<int()>& run, const std::function<void(std::string_view)>& log) {
    try {
        return run();
    } catch (const std::bad_alloc&) {
        log("Out of memory.");
    } catch (const std::exception& e) {
        log(format("Internal error: {}.", e.what()));
    }
    return kExitSoftware;
}

bool isAeTitle(std::string_view title) {
    if (title.empty() || title.size() > 16 || title.front() == ' ' || title.back() == ' ') return false;
    for (const char c : title)
        if (c < 0x20 || c > 0x7e || c == '\\') return false;
    return true;
}

}  // namespace volfocus
