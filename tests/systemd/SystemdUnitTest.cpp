// The systemd/ files as systemd reads them: each service verifies, carries
// the promises its sandbox makes and is rated at most 2.0 by systemd's own
// exposure score (issues 6 and 15); sysusers makes the users and the group
// that share the case library; the udev rules give the input devices to the
// kiosk.
#include "support/ChildProcess.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <grp.h>
#include <pwd.h>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

using volfocus::testing::CommandRun;
using volfocus::testing::runCommand;
using volfocus::testing::slurp;

namespace {
const fs::path kSystemd = fs::path(VOLFOCUS_SOURCE_DIR) / "systemd";

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " > /dev/null").c_str()) == 0; }

struct ServiceCase {
    std::string unit;
    std::string installedBinary;  // the ExecStart path
    std::string builtBinary;
    std::vector<std::string> present;
    std::vector<std::string> absent;
};

std::vector<ServiceCase> services() {
    return {
        {"volfocus-kiosk.service",
         "/usr/bin/volfocus-kiosk",
         VOLFOCUS_KIOSK_BINARY,
         {"Type=notify", "WatchdogSec=", "Restart=always", "User=volfocus", "PrivateNetwork=yes",
          "StateDirectory=volfocus-kiosk", "ReadOnlyPaths=/var/lib/volfocus/cases", "ProtectSystem=strict",
          "NoNewPrivileges=yes", "--kiosk", "ReadWritePaths=-/var/lib/volfocus/outbox\n",
          "--outbox /var/lib/volfocus/outbox"},
         {"--allow-root"}},
        {"volfocus-inbox.service",
         "/usr/bin/volfocus-inbox",
         VOLFOCUS_INBOX_BINARY,
         {"User=volfocus-inbox", "Group=volfocus-cases", "UMask=0027", "StateDirectory=volfocus-inbox volfocus/cases",
          "ProtectSystem=strict", "RestrictAddressFamilies=AF_INET\n", "NoNewPrivileges=yes",
          "CapabilityBoundingSet=\n", "--cases /var/lib/volfocus/cases", "--spool /var/lib/volfocus-inbox/spool"},
         // The network is the inbox's only way in.
         {"PrivateNetwork=yes"}},
        {"volfocus-outbox.service",
         "/usr/bin/volfocus-outbox",
         VOLFOCUS_OUTBOX_BINARY,
         {"User=volfocus-outbox", "Group=volfocus-outbox", "StateDirectory=volfocus/outbox\n", "ProtectSystem=strict",
          "RestrictAddressFamilies=AF_INET AF_INET6\n", "NoNewPrivileges=yes", "CapabilityBoundingSet=\n",
          "--outbox /var/lib/volfocus/outbox"},
         // The network is the outbox's only way out.
         {"PrivateNetwork=yes"}},
    };
}
}  // namespace

TEST(SystemdUnitTest, EveryServiceVerifiesAndCarriesItsPromises) {
    for (const ServiceCase& s : services()) {
        SCOPED_TRACE(s.unit);
        const std::string unit = slurp(kSystemd / s.unit);
        for (const std::string& line : s.present) EXPECT_NE(unit.find(line), std::string::npos) << line;
        for (const std::string& line : s.absent) EXPECT_EQ(unit.find(line), std::string::npos) << line;
        if (!have("systemd-analyze")) GTEST_SKIP() << "no systemd-analyze";
        // systemd-analyze checks that ExecStart exists: point it at the build.
        const fs::path copy = fs::temp_directory_path() / s.unit;
        std::ofstream(copy) << std::regex_replace(unit, std::regex(s.installedBinary), s.builtBinary);
        const CommandRun verified = runCommand("systemd-analyze verify " + copy.string());
        EXPECT_EQ(verified.exitCode, 0) << verified.output;
        EXPECT_EQ(verified.output, "");
    }
}

// Offline, as systemd does not run here; on an installed system the same
// figure comes from `systemd-analyze security UNIT`.
TEST(SystemdUnitTest, EveryServiceIsRatedAtMostTwo) {
    if (!have("systemd-analyze")) GTEST_SKIP() << "no systemd-analyze";
    for (const ServiceCase& s : services()) {
        SCOPED_TRACE(s.unit);
        const CommandRun rated = runCommand("systemd-analyze security --offline=true " + (kSystemd / s.unit).string());
        ASSERT_EQ(rated.exitCode, 0) << rated.output;
        std::smatch m;
        ASSERT_TRUE(std::regex_search(rated.output, m, std::regex("Overall exposure level for [^:]*: ([0-9.]+)")))
            << rated.output;
        const double exposure = std::stod(m[1]);
        std::printf("systemd-analyze security --offline=true %s: exposure %.1f\n", s.unit.c_str(), exposure);
        EXPECT_LE(exposure, 2.0) << rated.output;
    }
}

TEST(SystemdUnitTest, SysusersCreatesTheUsersAndTheGroupThatSharesTheLibrary) {
    if (!have("systemd-sysusers")) GTEST_SKIP() << "no systemd-sysusers";
    const CommandRun run = runCommand("systemd-sysusers --dry-run " + (kSystemd / "volfocus.sysusers.conf").string());
    ASSERT_EQ(run.exitCode, 0) << run.output;
    // Created, unless this machine already has them.
    for (const char* user : {"volfocus", "volfocus-inbox", "volfocus-outbox"}) {
        if (getpwnam(user) == nullptr) {
            EXPECT_NE(run.output.find(std::string("Creating user '") + user + "'"), std::string::npos) << run.output;
        }
    }
    if (getgrnam("volfocus-cases") == nullptr) {
        EXPECT_NE(run.output.find("Creating group 'volfocus-cases'"), std::string::npos) << run.output;
    }
    // The kiosk reads the library through the shared group.
    const std::string conf = slurp(kSystemd / "volfocus.sysusers.conf");
    EXPECT_NE(conf.find("m volfocus volfocus-cases"), std::string::npos) << conf;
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
