// The clock jumping (NTP stepping the time, a wrong RTC corrected at boot,
// daylight saving) must not stall or rush the kiosk: every timeout,
// debounce and frame clock runs on the monotonic clock, which does not
// jump. The wall clock cannot be stepped in a test without disturbing the
// whole machine, so this test reads the sources of everything that runs in
// the kiosk (src/, input/, kiosk/) and names each use of a wall clock.
// (std::chrono::high_resolution_clock is the system clock in libstdc++.)
#include "core/AtomicFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <regex>
#include <sstream>
#include <string>

namespace volfocus {
namespace {

namespace fs = std::filesystem;

TEST(ClockSourceTest, TheKioskMeasuresTimeOnlyOnTheMonotonicClock) {
    const fs::path root = VOLFOCUS_SOURCE_DIR;
    const std::regex wallClock(
        R"(system_clock|high_resolution_clock|gettimeofday|CLOCK_REALTIME|\btime\s*\(\s*(nullptr|NULL|0)\s*\)|)"
        R"(\bclock_gettime\s*\(\s*CLOCK_(REALTIME|TAI)|\blocaltime|\bgmtime)");
    std::string uses;
    int files = 0;
    for (const char* dir : {"src", "input", "kiosk"}) {
        for (const auto& e : fs::recursive_directory_iterator(root / dir)) {
            const auto ext = e.path().extension();
            if (ext != ".cpp" && ext != ".h") continue;
            ++files;
            std::istringstream in(readFile(e.path(), 1 << 22).value());
            int number = 0;
            for (std::string line; std::getline(in, line);) {
                ++number;
                if (std::regex_search(line, wallClock))
                    uses += fs::relative(e.path(), root).string() + ":" + std::to_string(number) + ": " + line + "\n";
            }
        }
    }
    EXPECT_GT(files, 50);
    EXPECT_EQ(uses, "") << "wall-clock time where a timeout or frame clock must not jump";
    // 3D-mouse events carry kernel timestamps: on CLOCK_MONOTONIC, not the
    // default CLOCK_REALTIME, or the axis timeouts would jump with the clock.
    const std::string evdev = readFile(root / "input/EvdevDevice.cpp", 1 << 20).value();
    EXPECT_NE(evdev.find("libevdev_set_clock_id(device.device_, CLOCK_MONOTONIC)"), std::string::npos);
}

}  // namespace
}  // namespace volfocus
