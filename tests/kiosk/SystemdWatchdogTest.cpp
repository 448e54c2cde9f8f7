#include "kiosk/SystemdWatchdog.h"

#include <gtest/gtest.h>

#include <vector>

using namespace volfocus::kiosk;

namespace {
struct Sent {
    std::vector<std::string> messages;
    SystemdWatchdog::Notify sink() {
        return [this](const std::string& m) {
            messages.push_back(m);
            return true;
        };
    }
};
}  // namespace

TEST(SystemdWatchdogTest, ReadyOnceAfterTheFirstFrameThenAPingASecond) {
    Sent sent;
    SystemdWatchdog w(nullptr, sent.sink());
    EXPECT_EQ(w.pingEveryUs(), 1'000'000);
    for (std::int64_t us = 0; us <= 2'500'000; us += 33'333) w.frameDone(us);
    w.stopping();
    ASSERT_EQ(sent.messages.size(), 5u);
    EXPECT_EQ(sent.messages[0].rfind("READY=1\n", 0), 0u);
    EXPECT_EQ(sent.messages[1], "WATCHDOG=1");  // at 0
    EXPECT_EQ(sent.messages[2], "WATCHDOG=1");  // at 1 s
    EXPECT_EQ(sent.messages[3], "WATCHDOG=1");  // at 2 s
    EXPECT_EQ(sent.messages[4], "STOPPING=1");
}

TEST(SystemdWatchdogTest, PingsTwicePerShortWatchdogPeriodButNeverLessThanOnceASecond) {
    Sent sent;
    EXPECT_EQ(SystemdWatchdog("600000", sent.sink()).pingEveryUs(), 300'000);  // WatchdogSec=0.6
    EXPECT_EQ(SystemdWatchdog("10000000", sent.sink()).pingEveryUs(), 1'000'000);
    EXPECT_EQ(SystemdWatchdog("garbage", sent.sink()).pingEveryUs(), 1'000'000);
    EXPECT_TRUE(sent.messages.empty());
}

TEST(SystemdWatchdogTest, AHungFrameSendsNothing) {
    Sent sent;
    SystemdWatchdog w("600000", sent.sink());
    w.frameDone(0);
    const std::size_t afterFirst = sent.messages.size();
    w.frameDone(5'000'000);  // the next frame ends 5 s later: one ping, not one per missed period
    EXPECT_EQ(sent.messages.size(), afterFirst + 1);
}
