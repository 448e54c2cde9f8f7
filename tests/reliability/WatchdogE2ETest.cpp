// The systemd watchdog (issue 6 item 7), against a real notify socket: the
// kiosk pings WATCHDOG=1 from its render loop about once a second, and a
// frame that hangs stops the pings, so that systemd (WatchdogSec= in
// systemd/volfocus-kiosk.service) kills and restarts it. The hang is the
// render loop's own: --debug-hang-after (test only) blocks a frame for good
// between its input and its drawing, as a driver call that never returns
// would. A stopped process (SIGSTOP) would prove nothing about the loop.
#include "KioskProcess.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <sys/socket.h>
#include <sys/un.h>

namespace volfocus {
namespace {

namespace fs = std::filesystem;
using namespace reliability;
using Clock = std::chrono::steady_clock;

// A datagram socket where the kiosk's NOTIFY_SOCKET points.
class NotifySocket {
public:
    explicit NotifySocket(const fs::path& path) {
        fd_ = socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
        sockaddr_un address{};
        address.sun_family = AF_UNIX;
        std::snprintf(address.sun_path, sizeof address.sun_path, "%s", path.c_str());
        bound_ = fd_ >= 0 &&
                 bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;  // the sockets API's cast
    }
    ~NotifySocket() {
        if (fd_ >= 0) close(fd_);
    }
    NotifySocket(const NotifySocket&) = delete;
    NotifySocket& operator=(const NotifySocket&) = delete;
    bool bound() const { return bound_; }

    // The messages that arrive within `wait` (each a datagram).
    std::vector<std::string> receive(std::chrono::milliseconds wait) {
        std::vector<std::string> out;
        const auto until = Clock::now() + wait;
        do {
            const auto left = std::chrono::duration_cast<std::chrono::microseconds>(until - Clock::now());
            timeval timeout{0, std::max<long>(1000, std::min<long>(left.count(), 100'000))};
            setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
            char buffer[512];
            const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
            if (n > 0) out.emplace_back(buffer, static_cast<std::size_t>(n));
        } while (Clock::now() < until);
        return out;
    }

private:
    int fd_ = -1;
    bool bound_ = false;
};

int count(const std::vector<std::string>& messages, const std::string& what) {
    int n = 0;
    for (const auto& m : messages) n += m.find(what) != std::string::npos ? 1 : 0;
    return n;
}

// What the notify socket received from a kiosk whose loop hangs after
// `hangAfterSeconds`: before the hang and in `quietMs` after it.
struct HangRun {
    std::vector<std::string> before, after;
    double liveSeconds = 0;
    bool hung = false, alive = false;
    std::string log;
};

HangRun runUntilHung(const std::string& name, double hangAfterSeconds, const char* watchdogUsec, int quietMs) {
    HangRun run;
    const fs::path dir = freshDir("watchdog-" + name);
    NotifySocket notify(dir / "notify.sock");
    EXPECT_TRUE(notify.bound()) << dir / "notify.sock";
    ::setenv("NOTIFY_SOCKET", (dir / "notify.sock").c_str(), 1);
    if (watchdogUsec) ::setenv("WATCHDOG_USEC", watchdogUsec, 1);
    KioskProcess kiosk({"--windowed", "160x120", "--no-evdev", "--case", "phantom-tiny", "--state-dir",
                        (dir / "state").string(), "--debug-hang-after", std::to_string(hangAfterSeconds)},
                       dir / "log");
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");

    // Until the kiosk says its frame hangs: the messages of the live loop.
    const auto start = Clock::now();
    while (!run.hung && Clock::now() - start < std::chrono::seconds(60) && kiosk.alive()) {
        for (auto& m : notify.receive(std::chrono::milliseconds(100))) run.before.push_back(std::move(m));
        run.hung = slurp(dir / "log").find("hangs now, on purpose") != std::string::npos;
    }
    run.liveSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    if (run.hung) {
        // A ping sent by the frame before the hang may still be queued.
        for (auto& m : notify.receive(std::chrono::milliseconds(50))) run.before.push_back(std::move(m));
        run.after = notify.receive(std::chrono::milliseconds(quietMs));
        run.alive = kiosk.alive();
    }
    kiosk.stop(SIGKILL);
    run.log = slurp(dir / "log");
    fs::remove_all(dir);
    return run;
}

TEST(WatchdogE2ETest, AFrameThatHangsStopsTheWatchdogPingsWhileTheProcessLives) {
    const HangRun run = runUntilHung("1s", 3.5, nullptr, 4000);
    ASSERT_TRUE(run.hung) << "the kiosk did not reach its hang: " << run.log;
    const int pingsBefore = count(run.before, "WATCHDOG=1"), pingsAfter = count(run.after, "WATCHDOG=1");
    std::printf("watchdog: %d pings in the %.1f s of the live loop, %d in the 4 s after its frame hung "
                "(process still running: %s)\n",
                pingsBefore, run.liveSeconds, pingsAfter, run.alive ? "yes" : "no");
    EXPECT_EQ(count(run.before, "READY=1"), 1);
    // About one a second while the loop runs (the first with the first frame).
    EXPECT_GE(pingsBefore, 3) << "the live loop pinged too rarely";
    EXPECT_LE(pingsBefore, static_cast<int>(run.liveSeconds) + 2) << "the live loop pinged more than once a second";
    // Then nothing, though the process is there: systemd's watchdog fires.
    EXPECT_TRUE(run.alive) << "the kiosk ended instead of hanging: " << run.log;
    EXPECT_EQ(pingsAfter, 0) << "the kiosk kept pinging the watchdog while its frame hung";
    EXPECT_EQ(count(run.after, "STOPPING=1"), 0);
}

// WatchdogSec=0.4s (WATCHDOG_USEC=400000): a ping every 0.2 s at least,
// and still none once the frame hangs.
TEST(WatchdogE2ETest, AShortWatchdogIntervalIsPingedTwicePerIntervalUntilTheHang) {
    const HangRun run = runUntilHung("short", 2.5, "400000", 1600);
    ASSERT_TRUE(run.hung) << "the kiosk did not reach its hang: " << run.log;
    const int pingsBefore = count(run.before, "WATCHDOG=1"), pingsAfter = count(run.after, "WATCHDOG=1");
    std::printf("watchdog (WATCHDOG_USEC=400000): %d pings in the %.1f s of the live loop, %d in the 1.6 s after "
                "its frame hung\n",
                pingsBefore, run.liveSeconds, pingsAfter);
    // The case opens in the first frames; from then on at 30 Hz or faster.
    EXPECT_GE(pingsBefore, 8) << "fewer than two pings per 0.4 s interval";
    EXPECT_TRUE(run.alive) << run.log;
    EXPECT_EQ(pingsAfter, 0) << "the kiosk kept pinging the watchdog while its frame hung";
}

}  // namespace
}  // namespace volfocus
