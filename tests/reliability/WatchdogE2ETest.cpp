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
        bound_ = fd_ >= 0 && bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;  // the sockets API's cast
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

TEST(WatchdogE2ETest, AFrameThatHangsStopsTheWatchdogPingsWhileTheProcessLives) {
    const fs::path dir = freshDir("watchdog");
    NotifySocket notify(dir / "notify.sock");
    ASSERT_TRUE(notify.bound()) << dir / "notify.sock";
    constexpr double kHangAfterSeconds = 3.5;
    ::setenv("NOTIFY_SOCKET", (dir / "notify.sock").c_str(), 1);
    KioskProcess kiosk({"--windowed", "160x120", "--no-evdev", "--case", "phantom-tiny", "--state-dir",
                        (dir / "state").string(), "--debug-hang-after", std::to_string(kHangAfterSeconds)},
                       dir / "log");
    ::unsetenv("NOTIFY_SOCKET");

    // Until the kiosk says its frame hangs: the messages of the live loop.
    std::vector<std::string> before;
    const auto start = Clock::now();
    bool hung = false;
    while (!hung && Clock::now() - start < std::chrono::seconds(60) && !kiosk.ended()) {
        for (auto& m : notify.receive(std::chrono::milliseconds(100))) before.push_back(std::move(m));
        hung = slurp(dir / "log").find("hangs now, on purpose") != std::string::npos;
    }
    ASSERT_TRUE(hung) << "the kiosk did not reach its hang: " << slurp(dir / "log");
    const double liveSeconds = std::chrono::duration<double>(Clock::now() - start).count();
    // A ping sent by the frame before the hang may still be queued.
    for (auto& m : notify.receive(std::chrono::milliseconds(50))) before.push_back(std::move(m));

    // Four ping intervals of the hung loop.
    const std::vector<std::string> after = notify.receive(std::chrono::milliseconds(4000));
    const bool alive = !kiosk.ended();
    kiosk.kill(SIGKILL);

    const int pingsBefore = count(before, "WATCHDOG=1"), pingsAfter = count(after, "WATCHDOG=1");
    std::printf("watchdog: %d pings in the %.1f s of the live loop, %d in the 4 s after its frame hung "
                "(process still running: %s)\n",
                pingsBefore, liveSeconds, pingsAfter, alive ? "yes" : "no");
    EXPECT_EQ(count(before, "READY=1"), 1);
    // About one a second while the loop runs (the first with the first frame).
    EXPECT_GE(pingsBefore, 3) << "the live loop pinged too rarely";
    EXPECT_LE(pingsBefore, static_cast<int>(liveSeconds) + 2) << "the live loop pinged more than once a second";
    // Then nothing, though the process is there: systemd's watchdog fires.
    EXPECT_TRUE(alive) << "the kiosk ended instead of hanging: " << slurp(dir / "log");
    EXPECT_EQ(pingsAfter, 0) << "the kiosk kept pinging the watchdog while its frame hung";
    EXPECT_EQ(count(after, "STOPPING=1"), 0);
    fs::remove_all(dir);
}

} // namespace
} // namespace volfocus
