#include "core/ServiceProcess.h"

#include <gtest/gtest.h>

#include <csignal>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace volfocus {
namespace {

struct AeTitleCase {
    const char* name;
    std::string title;
    bool valid;
};

class AeTitles : public testing::TestWithParam<AeTitleCase> {};

TEST_P(AeTitles, FollowPs35) { EXPECT_EQ(isAeTitle(GetParam().title), GetParam().valid) << GetParam().title; }

INSTANTIATE_TEST_SUITE_P(
    ServiceProcessTest, AeTitles,
    testing::Values(AeTitleCase{"Plain", "VOLFOCUS", true}, AeTitleCase{"Sixteen", "ABCDEFGHIJKLMNOP", true},
                    AeTitleCase{"InnerSpace", "OR 3", true}, AeTitleCase{"Empty", "", false},
                    AeTitleCase{"Seventeen", "ABCDEFGHIJKLMNOPQ", false}, AeTitleCase{"LeadingSpace", " OR3", false},
                    AeTitleCase{"TrailingSpace", "OR3 ", false}, AeTitleCase{"Backslash", "OR\\3", false},
                    AeTitleCase{"Control", "OR\t3", false}, AeTitleCase{"NotAscii", "OR\xc3\xa9", false}),
    [](const auto& param) { return std::string(param.param.name); });

TEST(ServiceProcessTest, WhatTheWorkThrowsIsLoggedAndGivesTheSoftwareExitCode) {
    std::vector<std::string> log;
    auto logged = [&](std::string_view line) { log.emplace_back(line); };
    EXPECT_EQ(runLogged([] { return 75; }, logged), 75);
    EXPECT_TRUE(log.empty());
    EXPECT_EQ(runLogged([]() -> int { throw std::bad_alloc(); }, logged), kExitSoftware);
    EXPECT_EQ(runLogged([]() -> int { throw std::runtime_error("the spool vanished"); }, logged), kExitSoftware);
    EXPECT_EQ(log, (std::vector<std::string>{"Out of memory.", "Internal error: the spool vanished."}));
}

TEST(ServiceProcessTest, TermAsksToStopAndAClosedPipeEndsNothing) {
    const std::atomic<bool>& stop = stopOnTermOrInt();
    EXPECT_FALSE(stop.load());
    std::raise(SIGPIPE);  // ignored: this process goes on
    EXPECT_FALSE(stop.load());
    std::raise(SIGTERM);
    EXPECT_TRUE(stop.load());
    std::signal(SIGTERM, SIG_DFL);
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGPIPE, SIG_DFL);
}

}  // namespace
}  // namespace volfocus
