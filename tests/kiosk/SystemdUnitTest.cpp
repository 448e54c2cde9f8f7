// The systemd files as systemd reads them.
#include "core/AtomicFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <pwd.h>
#include <regex>
#include <sstream>

namespace fs = std::filesystem;

namespace {
const fs::path kSystemd = fs::path(VOLFOCUS_SOURCE_DIR) / "systemd";

std::string slurp(const fs::path& p) {
    auto text = volfocus::readFile(p, 1 << 20);
    return text ? *text : std::string();
}
}  // namespace

TEST(SystemdUnitTest, ServiceVerifiesAndCarriesTheKioskPromises) {
    const std::string unit = slurp(kSystemd / "volfocus-kiosk.service");
    for (const char* line : {"Type=notify", "WatchdogSec=", "Restart=always", "User=volfocus", "PrivateNetwork=yes",
                             "StateDirectory=volfocus-kiosk", "ReadOnlyPaths=", "ProtectSystem=strict",
                             "NoNewPrivileges=yes", "--kiosk"}) {
        EXPECT_NE(unit.find(line), std::string::npos) << line;
    }
    EXPECT_EQ(unit.find("--allow-root"), std::string::npos);
    if (std::system("command -v systemd-analyze > /dev/null") != 0) GTEST_SKIP() << "no systemd-analyze";
    // systemd-analyze checks that ExecStart exists: point it at the build.
    const fs::path copy = fs::temp_directory_path() / "volfocus-kiosk.service";
    std::ofstream(copy) << std::regex_replace(unit, std::regex("/usr/bin/volfocus-kiosk"), VOLFOCUS_KIOSK_BINARY);
    const std::string command = "systemd-analyze verify " + copy.string() + " > " + copy.string() + ".log 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << slurp(copy.string() + ".log");
    EXPECT_EQ(slurp(copy.string() + ".log"), "");
}

// Issue 6: systemd's own rating of the unit's exposure, at most 2.0. Offline,
// as systemd does not run here; on an installed system the same figure comes
// from `systemd-analyze security volfocus-kiosk.service`.
TEST(SystemdUnitTest, ExposureIsAtMostTwo) {
    if (std::system("command -v systemd-analyze > /dev/null") != 0) GTEST_SKIP() << "no systemd-analyze";
    const fs::path log = fs::temp_directory_path() / "volfocus-kiosk-security.log";
    const std::string command = "systemd-analyze security --offline=true " +
                                (kSystemd / "volfocus-kiosk.service").string() + " > " + log.string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << slurp(log);
    std::smatch m;
    const std::string out = slurp(log);
    ASSERT_TRUE(std::regex_search(out, m, std::regex("Overall exposure level for [^:]*: ([0-9.]+)"))) << out;
    const double exposure = std::stod(m[1]);
    std::printf("systemd-analyze security --offline=true: exposure %.1f\n", exposure);
    EXPECT_LE(exposure, 2.0) << out;
}

TEST(SystemdUnitTest, SysusersCreatesTheKioskUser) {
    if (std::system("command -v systemd-sysusers > /dev/null") != 0) GTEST_SKIP() << "no systemd-sysusers";
    const fs::path log = fs::temp_directory_path() / "volfocus-sysusers.log";
    const std::string command =
        "systemd-sysusers --dry-run " + (kSystemd / "volfocus.sysusers.conf").string() + " > " + log.string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << slurp(log);
    const std::string out = slurp(log);
    // Created, unless this machine already has it.
    if (getpwnam("volfocus") == nullptr) {
        EXPECT_NE(out.find("Creating user 'volfocus'"), std::string::npos) << out;
    }
}

TEST(SystemdUnitTest, UdevRulesGiveTheInputDevicesToTheKioskUser) {
    const std::string rules = slurp(kSystemd / "70-volfocus-input.rules");
    EXPECT_NE(rules.find("ATTRS{idVendor}==\"256f\""), std::string::npos);
    EXPECT_NE(rules.find("ATTRS{idVendor}==\"046d\""), std::string::npos);
    EXPECT_NE(rules.find("ID_INPUT_JOYSTICK"), std::string::npos);
    // Every rule line names the device subsystem and the kiosk group.
    std::istringstream in(rules);
    for (std::string line; std::getline(in, line);) {
        if (line.empty() || line[0] == '#') continue;
        EXPECT_NE(line.find("SUBSYSTEM==\"input\""), std::string::npos) << line;
        EXPECT_NE(line.find("GROUP=\"volfocus\""), std::string::npos) << line;
    }
}
