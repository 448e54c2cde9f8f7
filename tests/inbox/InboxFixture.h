#pragma once
// What the inbox's e2e suites share: a fresh library, spool and work folder
// per test, the real volfocus-inbox started on 127.0.0.1 (InboxProcess.h),
// storescu pushing a folder, and what a test reads back from the library
// and the spool.

#include "InboxProcess.h"
#include "TempDir.h"
#include "core/Format.h"
#include "io/CaseLibrary.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace volfocus::testing {

inline const std::filesystem::path kPhantom =
    std::filesystem::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt";
inline constexpr const char* kInboxAe = "VFINBOX";
inline constexpr const char* kPacsAe = "PACS";

// What the library holds: its entries, hidden ones (cases being written) too.
inline std::vector<std::string> libraryEntries(const std::filesystem::path& library) {
    std::vector<std::string> names;
    for (const auto& entry : std::filesystem::directory_iterator(library))
        names.push_back(entry.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

inline int filesUnder(const std::filesystem::path& dir) {
    int n = 0;
    std::error_code ec;
    for (std::filesystem::recursive_directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
        if (it->is_regular_file(ec) && it->path().extension() == ".dcm") ++n;
    return n;
}

// The checksum volfocus-import gives the phantom's series, computed now.
inline std::string importedChecksum(const std::filesystem::path& work) {
    const std::filesystem::path caseDir = work / "imported";
    const int code =
        runTool(std::string(VOLFOCUS_IMPORT_BINARY) + " '" + kPhantom.string() + "' '" + caseDir.string() + "'",
                work / "import.log");
    EXPECT_EQ(code, 0) << slurp(work / "import.log");
    return io::summarizeCase(caseDir).checksum;
}

class InboxFixture : public ::testing::Test {
protected:
    void SetUp() override {
        std::filesystem::create_directories(library());
        std::filesystem::create_directories(work());
    }

    std::filesystem::path library() const { return temp_ / "cases"; }
    std::filesystem::path spool() const { return temp_ / "spool"; }
    std::filesystem::path work() const { return temp_ / "work"; }

    // An inbox on 127.0.0.1 that settles after one second.
    std::unique_ptr<ChildProcess> startInbox(std::vector<std::string> extra = {}) {
        std::vector<std::string> args{"--port",        "0",
                                      "--bind",        "127.0.0.1",
                                      "--aet",         kInboxAe,
                                      "--allow",       "PACS,ORTHANC,ECHOSCU",
                                      "--cases",       library().string(),
                                      "--spool",       spool().string(),
                                      "--settle",      "1",
                                      "--min-free-mb", "1"};
        args.insert(args.end(), extra.begin(), extra.end());
        auto inbox = std::make_unique<ChildProcess>(kInbox, args, work() / format("inbox-{}.log", ++started_));
        port_ = listeningPort(*inbox);
        EXPECT_GT(port_, 0) << inbox->log();
        return inbox;
    }

    // storescu's command line sending a folder: +sd +r scan it, -nh goes on
    // past the DIRFILE (not an image) that the inbox refuses; -v logs each status.
    std::string storescuCommand(const std::string& callingAe, const std::filesystem::path& folder = kPhantom) const {
        return format("storescu -v -aet {} -aec {} +sd +r -nh 127.0.0.1 {} '{}'", callingAe, kInboxAe, port_,
                      folder.string());
    }
    int storescu(const std::string& callingAe, const std::string& log = "storescu.log") {
        return runTool(storescuCommand(callingAe), work() / log);
    }

    TempDir temp_;
    int port_ = 0;
    int started_ = 0;
};

}  // namespace volfocus::testing
