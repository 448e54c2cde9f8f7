// The inbox's systemd unit as systemd reads it: it verifies, systemd rates
// its exposure at most 2.0 (as the kiosk's, tests/kiosk/SystemdUnitTest.cpp),
// and sysusers makes its user and the group it shares with the kiosk.
#include "core/AtomicFile.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <grp.h>
#include <pwd.h>
#include <regex>

namespace fs = std::filesystem;

namespace {
const fs::path kSystemd = fs::path(VOLFOCUS_SOURCE_DIR) / "systemd";

std::string slurp(const fs::path& p) {
    auto text = volfocus::readFile(p, 1 << 20);
    return text ? *text : std::string();
}

bool have(const char* tool) { return std::system((std::string("command -v ") + tool + " > /dev/null").c_str()) == 0; }
}  // namespace

TEST(InboxSystemdUnitTest, ServiceVerifiesAndCarriesTheInboxPromises) {
    const std::string unit = slurp(kSystemd / "volfocus-inbox.service");
    for (const char* line :
         {"User=volfocus-inbox", "Group=volfocus-cases", "UMask=0027", "StateDirectory=volfocus-inbox volfocus/cases",
          "ProtectSystem=strict", "RestrictAddressFamilies=AF_INET\n", "NoNewPrivileges=yes",
          "CapabilityBoundingSet=\n", "--cases /var/lib/volfocus/cases", "--spool /var/lib/volfocus-inbox/spool"}) {
        EXPECT_NE(unit.find(line), std::string::npos) << line;
    }
    EXPECT_EQ(unit.find("PrivateNetwork=yes"), std::string::npos) << "the network is the inbox's way in";
    if (!have("systemd-analyze")) GTEST_SKIP() << "no systemd-analyze";
    // systemd-analyze checks that ExecStart exists: point it at the build.
    const fs::path copy = fs::temp_directory_path() / "volfocus-inbox.service";
    std::ofstream(copy) << std::regex_replace(unit, std::regex("/usr/bin/volfocus-inbox"), VOLFOCUS_INBOX_BINARY);
    const std::string command = "systemd-analyze verify " + copy.string() + " > " + copy.string() + ".log 2>&1";
    EXPECT_EQ(std::system(command.c_str()), 0) << slurp(copy.string() + ".log");
    EXPECT_EQ(slurp(copy.string() + ".log"), "");
}

// Offline, as systemd does not run here; on an installed system the same
// figure comes from `systemd-analyze security volfocus-inbox.service`.
TEST(InboxSystemdUnitTest, ExposureIsAtMostTwo) {
    if (!have("systemd-analyze")) GTEST_SKIP() << "no systemd-analyze";
    const fs::path log = fs::temp_directory_path() / "volfocus-inbox-security.log";
    const std::string command = "systemd-analyze security --offline=true " +
                                (kSystemd / "volfocus-inbox.service").string() + " > " + log.string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << slurp(log);
    std::smatch m;
    const std::string out = slurp(log);
    ASSERT_TRUE(std::regex_search(out, m, std::regex("Overall exposure level for [^:]*: ([0-9.]+)"))) << out;
    const double exposure = std::stod(m[1]);
    std::printf("systemd-analyze security --offline=true volfocus-inbox.service: exposure %.1f\n", exposure);
    EXPECT_LE(exposure, 2.0) << out;
}

TEST(InboxSystemdUnitTest, SysusersCreatesTheInboxUserInTheLibraryGroup) {
    if (!have("systemd-sysusers")) GTEST_SKIP() << "no systemd-sysusers";
    const fs::path log = fs::temp_directory_path() / "volfocus-inbox-sysusers.log";
    const std::string command =
        "systemd-sysusers --dry-run " + (kSystemd / "volfocus.sysusers.conf").string() + " > " + log.string() + " 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0) << slurp(log);
    const std::string out = slurp(log);
    // Created, unless this machine already has them.
    if (getgrnam("volfocus-cases") == nullptr) {
        EXPECT_NE(out.find("Creating group 'volfocus-cases'"), std::string::npos) << out;
    }
    if (getpwnam("volfocus-inbox") == nullptr) {
        EXPECT_NE(out.find("Creating user 'volfocus-inbox'"), std::string::npos) << out;
    }
    // The kiosk reads the library through the shared group.
    const std::string conf = slurp(kSystemd / "volfocus.sysusers.conf");
    EXPECT_NE(conf.find("m volfocus volfocus-cases"), std::string::npos) << conf;
}
