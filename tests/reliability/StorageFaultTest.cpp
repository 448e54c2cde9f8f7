// Faults of the storage the kiosk writes (its state directory: the
// persisted view, snapshots; its outbox: Send to PACS) and the importer
// writes (the case library).
//
// Defined behaviour, for every row: the write fails with a sentence that
// names the file and the system's reason, the file it would have replaced
// is intact, and no temporary file or folder is left behind.
//
// The disk is made full with RLIMIT_FSIZE (write(2) fails with EFBIG part
// way, as with ENOSPC; no mount is needed), and read-only with paths that
// refuse writes even to root: a file where the folder should be, /proc, and
// a folder only root may write, written by the kiosk's unprivileged user
// (uid 65534 in a child process). Each fault runs in a child process so
// that the limit or the user does not leak into the other tests.
#include "TempDir.h"
#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "io/CaseFile.h"
#include "io/CaseLibrary.h"
#include "io/MeasurementReport.h"
#include "io/Outbox.h"
#include "io/SecondaryCapture.h"
#include "io/SnapshotFile.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <grp.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

namespace volfocus {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

constexpr uid_t kKioskUser = 65534;  // "nobody": no right on root's folders

std::vector<std::string> entries(const fs::path& dir) {
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    std::sort(names.begin(), names.end());
    return names;
}

// In a child: files may grow to `bytes`, larger writes fail with EFBIG
// (SIGXFSZ, which would kill the writer, is ignored as a daemon would).
void limitFileSize(rlim_t bytes) {
    std::signal(SIGXFSZ, SIG_IGN);
    const rlimit limit{bytes, bytes};
    if (::setrlimit(RLIMIT_FSIZE, &limit) != 0) std::_Exit(10);
}

// In a child: drop root for the kiosk's user (or stay who we are when the
// tests do not run as root; then the folder's mode is what refuses).
void becomeKioskUser() {
    if (::geteuid() != 0) return;
    if (::setgroups(0, nullptr) != 0 || ::setgid(kKioskUser) != 0 || ::setuid(kKioskUser) != 0) std::_Exit(11);
}

// The child's verdict: its message on stderr (matched by the parent), exit
// code 0 when the failure was the defined one.
[[noreturn]] void verdict(const Result<void>& result, bool intact) {
    std::fprintf(stderr, "%s\n", result.ok() ? "the write succeeded" : result.error().message.c_str());
    std::_Exit(!result.ok() && intact ? 0 : 1);
}

TEST(StorageFaultTest, AFullStateDirectoryFailsTheWriteAndKeepsTheSavedView) {
    TempDir state;
    const fs::path file = state / "view-state.txt";
    const std::string saved = "volfocus-kiosk-state 1\ncase phantom-small\nthe last saved view\n";
    ASSERT_TRUE(writeFileAtomically(file, saved).ok());
    EXPECT_EXIT(
        {
            limitFileSize(16 * 1024);
            // Larger than what is left: the first write(2) is short, the next fails.
            const auto result = writeFileAtomically(file, std::string(64 * 1024, 'v'));
            const auto now = readFile(file, 1 << 20);
            verdict(result, now.ok() && *now == saved && entries(state.path()).size() == 1);
        },
        ::testing::ExitedWithCode(0), "Cannot write '.*view-state.txt': File too large\\.");
}

TEST(StorageFaultTest, AFullCaseLibraryLeavesNoHalfCase) {
    TempDir library;
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    io::CaseInfo info;
    info.patientName = "PHANTOM^CTA";
    info.sourceKind = "phantom";
    ASSERT_GT(io::volumeBytes(phantom->volume).size(), 100u * 1024);
    EXPECT_EXIT(
        {
            limitFileSize(100 * 1024);
            auto written = io::writeCase(library / "case", phantom->volume, info);
            const bool nothingLeft = entries(library.path()).empty();
            verdict(written ? success() : Result<void>(written.error()), nothingLeft);
        },
        ::testing::ExitedWithCode(0), "Cannot write '.*volume.raw': File too large\\.");
}

// The outbox (issue 27) full while Send to PACS writes a view: the write
// fails with the file's name and the reason, what the outbox held before is
// there as it was, and no half object or temporary file is left for the
// sender.
TEST(StorageFaultTest, AFullOutboxFailsTheSendAndKeepsWhatItHeld) {
    TempDir temp;
    const fs::path outbox = temp / "outbox";
    io::CaseInfo source;
    source.sourceKind = "dicom";
    source.source = "/data/study";
    source.patientName = "DOE^JANE";
    source.patientId = "12345";
    source.studyUid = "1.2.826.0.1.3680043.2.1125.1";
    source.seriesUid = "1.2.826.0.1.3680043.2.1125.1.2";
    source.frameOfReferenceUid = "1.2.826.0.1.3680043.2.1125.1.3";
    auto waiting = io::writeSecondaryCapture(outbox, source, {Image::blank(16, 16, 3), "3D view", std::nullopt});
    ASSERT_TRUE(waiting) << waiting.error().message;
    const std::string before = *readFile(waiting->file, 1 << 20);
    io::MeasurementReport report;
    report.lengths.push_back({"distance 1", glm::dvec3(0.0), glm::dvec3(10.0, 0.0, 0.0), {10.0, 0.5}});
    // 256 x 256 RGB: 192 KiB of pixels.
    const io::SecondaryCapture big{Image::blank(256, 256, 3), "3D view", std::nullopt};
    const std::vector<std::string> expected = {waiting->file.filename().string(), io::kOutboxFailed, io::kOutboxSent};
    EXPECT_EXIT(
        {
            limitFileSize(64 * 1024);
            auto written = io::writeViewResults(outbox, source, big, report);
            const auto now = readFile(waiting->file, 1 << 20);
            verdict(written ? success() : Result<void>(written.error()),
                    now.ok() && *now == before && entries(outbox) == expected &&
                        entries(outbox / io::kOutboxSent).empty() && entries(outbox / io::kOutboxFailed).empty());
        },
        ::testing::ExitedWithCode(0), "Cannot write '.*/outbox/SC-[0-9.]+\\.dcm': File too large \\(.*\\)\\.");
}

// The kiosk writes with UMask=0077, the sender is another user in the
// outbox's group: the folders the kiosk makes in the outbox (sent/,
// failed/) give the group what the outbox gives it, and its objects are
// group-readable.
TEST(StorageFaultTest, WhatTheKioskWritesIntoTheOutboxTheSendersGroupMayMove) {
    TempDir temp;
    const fs::path outbox = temp / "outbox";
    fs::create_directory(outbox);
    fs::permissions(outbox, fs::perms::owner_all | fs::perms::group_all | fs::perms::set_gid);
    io::CaseInfo source;
    source.sourceKind = "dicom";
    source.studyUid = "1.2.826.0.1.3680043.2.1125.1";
    source.seriesUid = "1.2.826.0.1.3680043.2.1125.1.2";
    const io::SecondaryCapture small{Image::blank(16, 16, 3), "3D view", std::nullopt};
    EXPECT_EXIT(
        {
            ::umask(0077);
            auto written = io::writeSecondaryCapture(outbox, source, small);
            const auto groupOf = [](const fs::path& p) { return fs::status(p).permissions() & fs::perms::group_all; };
            std::fprintf(stderr, "%s\n", written ? "written" : written.error().message.c_str());
            std::_Exit(written && groupOf(outbox / io::kOutboxSent) == fs::perms::group_all &&
                               groupOf(outbox / io::kOutboxFailed) == fs::perms::group_all &&
                               groupOf(written->file) == fs::perms::group_read
                           ? 0
                           : 1);
        },
        ::testing::ExitedWithCode(0), "written");
}

TEST(StorageFaultTest, AReadOnlyStateDirectoryFailsTheWriteWithItsReason) {
    TempDir tmp;
    // A folder only root may write, as a wrong StateDirectory= would give.
    const fs::path rootOnly = tmp / "root-only";
    fs::create_directory(rootOnly);
    fs::permissions(rootOnly, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                  fs::perms::others_read | fs::perms::others_exec);
    fs::permissions(tmp.path(), fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                                    fs::perms::others_read | fs::perms::others_exec);
    if (::geteuid() != 0) fs::permissions(rootOnly, fs::perms::owner_write, fs::perm_options::remove);
    std::ofstream(tmp / "not-a-folder") << "a file where the state folder should be";
    struct Row {
        const char* what;
        fs::path file;
        const char* message;  // regex
        bool asKioskUser = false;
    };
    const Row rows[] = {
        {"a file where the folder should be", tmp / "not-a-folder" / "view-state.txt",
         "Cannot create a temporary file beside '.*not-a-folder/view-state.txt': Not a directory\\."},
        {"/proc", "/proc/volfocus-view-state.txt",
         "Cannot create a temporary file beside '/proc/volfocus-view-state.txt': "},
        {"a folder the kiosk's user may not write", rootOnly / "view-state.txt",
         "Cannot create a temporary file beside '.*root-only/view-state.txt': Permission denied\\.", true},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        EXPECT_EXIT(
            {
                if (row.asKioskUser) becomeKioskUser();
                const auto result = writeFileAtomically(row.file, "volfocus-kiosk-state 1\n");
                verdict(result, !fs::exists(row.file));
            },
            ::testing::ExitedWithCode(0), row.message);
    }
    EXPECT_TRUE(entries(rootOnly).empty());
    EXPECT_EQ(readFile(tmp / "not-a-folder", 1024).value(), "a file where the state folder should be");
}

TEST(StorageFaultTest, ASnapshotIntoAReadOnlyCaseIsRefusedAndTheCaseStaysIntact) {
    // The service reads cases read-only (ReadOnlyPaths= in the unit).
    TempDir library;
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    io::CaseInfo info;
    info.sourceKind = "phantom";
    ASSERT_TRUE(io::writeCase(library / "case", phantom->volume, info).ok());
    fs::permissions(library.path(), fs::perms::others_read | fs::perms::others_exec, fs::perm_options::add);
    if (::geteuid() != 0) fs::permissions(library / "case", fs::perms::owner_write, fs::perm_options::remove);
    EXPECT_EXIT(
        {
            becomeKioskUser();
            auto saved = io::saveCaseSnapshot(library / "case", "approach", io::Snapshot{});
            verdict(saved ? success() : Result<void>(saved.error()), true);
        },
        ::testing::ExitedWithCode(0), "Cannot create '.*case/snapshots': Permission denied\\.");
    if (::geteuid() != 0) fs::permissions(library / "case", fs::perms::owner_write, fs::perm_options::add);
    const io::CaseSummary after = io::summarizeCase(library / "case", true);
    EXPECT_FALSE(after.broken) << after.problem;
    EXPECT_FALSE(fs::exists(library / "case" / "snapshots"));
}

}  // namespace
}  // namespace volfocus
