#include "io/CaseLibrary.h"

#include "TempDir.h"
#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"
#include "io/CaseFile.h"
#include "io/Checksum.h"
#include "io/MappedFile.h"
#include "io/SnapshotFile.h"
#include "support/Sanitizers.h"

#include <gtest/gtest.h>

#include <csignal>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <stdexcept>
#include <string_view>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace volfocus::io {
namespace {

namespace fs = std::filesystem;
using testing::TempDir;

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

struct Written {
    Volume volume;
    CaseInfo info;
};

Written writePhantomCase(const fs::path& dir, std::uint64_t seed = 1) {
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
    p.seed = seed;
    auto phantom = makeCtaPhantom(p);
    EXPECT_TRUE(phantom.ok());
    CaseInfo info;
    info.patientName = "PHANTOM^CTA";
    info.patientId = "LIB-" + std::to_string(seed);
    info.studyDate = "20260101";
    info.seriesDescription = "CTA phantom";
    info.modality = "CT";
    info.windows = {{"VESSELS", 300.0, 800.0}};
    info.warnings = {"A warning that must survive."};
    info.sourceKind = "phantom";
    info.aneurysmCentreVoxel = phantom->aneurysmCentreVoxel;
    info.aneurysmRadiusMm = phantom->aneurysmRadiusMm;
    info.defaultFocus = phantom->defaultFocus;
    auto written = writeCase(dir, phantom->volume, info);
    EXPECT_TRUE(written.ok()) << written.error().message;
    return {std::move(phantom->volume), info};
}

TEST(CaseLibraryTest, LibraryFolderComesFromTheOptionThenTheEnvironmentThenTheDefault) {
    const char* saved = std::getenv(kCaseLibraryEnv);
    const std::string keep = saved ? saved : "";
    ::unsetenv(kCaseLibraryEnv);
    EXPECT_EQ(caseLibraryPath(std::nullopt), fs::path("/var/lib/volfocus/cases"));
    ::setenv(kCaseLibraryEnv, "/srv/theatre-cases", 1);
    EXPECT_EQ(caseLibraryPath(std::nullopt), fs::path("/srv/theatre-cases"));
    EXPECT_EQ(caseLibraryPath(fs::path("/mnt/usb/cases")), fs::path("/mnt/usb/cases"));
    ::setenv(kCaseLibraryEnv, "", 1);
    EXPECT_EQ(caseLibraryPath(std::nullopt), fs::path("/var/lib/volfocus/cases"));
    if (saved) ::setenv(kCaseLibraryEnv, keep.c_str(), 1);
    else ::unsetenv(kCaseLibraryEnv);
}

TEST(CaseLibraryTest, ListsCasesWithTheirSummariesAndLoadsTheVoxelsAsWritten) {
    TempDir lib;
    const Written b = writePhantomCase(lib / "b-second", 2);
    const Written a = writePhantomCase(lib / "a-first", 1);
    fs::create_directory(lib / ".b-second.tmp-abc123");  // a case being written
    std::ofstream(lib / "notes.txt") << "not a case";

    auto cases = listCases(lib.path());
    ASSERT_TRUE(cases.ok()) << cases.error().message;
    ASSERT_EQ(cases->size(), 2u);
    const CaseSummary& first = cases->front();
    EXPECT_EQ(first.id, "a-first");
    EXPECT_FALSE(first.broken) << first.problem;
    EXPECT_EQ(first.info.patientId, "LIB-1");
    EXPECT_EQ(first.info.patientName, "PHANTOM^CTA");
    EXPECT_EQ(first.geometry.dimensions, glm::ivec3(64, 64, 48));
    EXPECT_EQ(first.info.warnings, a.info.warnings);
    ASSERT_EQ(first.info.windows.size(), 1u);
    EXPECT_EQ(first.info.windows[0].name, "VESSELS");
    EXPECT_FALSE(first.thumbnail.empty());
    EXPECT_EQ((*cases)[1].id, "b-second");

    auto loaded = loadCase(lib / "a-first");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_TRUE(std::ranges::equal(loaded->volume.voxels(), a.volume.voxels()));
    EXPECT_EQ(loaded->volume.geometry().voxelToLps, a.volume.geometry().voxelToLps);
    EXPECT_EQ(loaded->volume.huRange().min, a.volume.huRange().min);
    ASSERT_TRUE(loaded->summary.info.aneurysmCentreVoxel.has_value());
    EXPECT_EQ(*loaded->summary.info.aneurysmCentreVoxel, *a.info.aneurysmCentreVoxel);
    ASSERT_TRUE(loaded->summary.info.defaultFocus.has_value());
    EXPECT_EQ(loaded->summary.info.defaultFocus->halfSizeMm, a.info.defaultFocus->halfSizeMm);

    // The Volume keeps its mapping alive after the case object is gone.
    Volume copy = loaded->volume;
    loaded = Error{"released"};
    EXPECT_EQ(copy.at(10, 20, 30), a.volume.at(10, 20, 30));
}

TEST(CaseLibraryTest, BrokenCasesAreListedWithTheirReasonAndNeverLoaded) {
    struct Row {
        const char* what;
        std::function<void(const fs::path&)> damage;
        const char* mentions;
        bool onlyFoundByChecksum = false;
    };
    const auto rewriteJson = [](const fs::path& dir, const std::string& from, const std::string& to) {
        std::string text = readFile(dir / "case.json", 1 << 20).value();
        const auto at = text.find(from);
        ASSERT_NE(at, std::string::npos) << from;
        text.replace(at, from.size(), to);
        std::ofstream(dir / "case.json", std::ios::binary | std::ios::trunc) << text;
    };
    const Row rows[] = {
        {"no case.json", [](const fs::path& d) { fs::remove(d / "case.json"); }, "case.json"},
        {"case.json is not JSON",
         [](const fs::path& d) { std::ofstream(d / "case.json", std::ios::trunc) << "{\n  \"dimensions\": [1,\n"; },
         "not valid JSON"},
        {"newer schema", [&](const fs::path& d) { rewriteJson(d, "\"schema_version\": 1", "\"schema_version\": 99"); },
         "schema version 99"},
        {"dimensions do not match the bytes",
         [&](const fs::path& d) { rewriteJson(d, "[64, 64, 48]", "[64, 64, 47]"); }, "need"},
        {"missing key", [&](const fs::path& d) { rewriteJson(d, "\"spacing_mm\"", "\"spacing\""); }, "spacing_mm"},
        {"no volume.raw", [](const fs::path& d) { fs::remove(d / "volume.raw"); }, "volume.raw"},
        {"truncated volume.raw",
         [](const fs::path& d) { fs::resize_file(d / "volume.raw", fs::file_size(d / "volume.raw") - 2); },
         "truncated"},
        {"one voxel changed",
         [](const fs::path& d) {
             std::fstream f(d / "volume.raw", std::ios::in | std::ios::out | std::ios::binary);
             f.seekp(1000);
             f.put('\x7f');
         },
         "checksum", true},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        TempDir lib;
        writePhantomCase(lib / "case");
        row.damage(lib / "case");
        auto quick = listCases(lib.path(), false);
        ASSERT_TRUE(quick.ok());
        ASSERT_EQ(quick->size(), 1u);
        EXPECT_EQ(quick->front().broken, !row.onlyFoundByChecksum) << quick->front().problem;
        auto verified = listCases(lib.path(), true);
        ASSERT_TRUE(verified.ok());
        EXPECT_TRUE(verified->front().broken);
        EXPECT_TRUE(mentions(verified->front().problem, row.mentions)) << verified->front().problem;
        auto loaded = loadCase(lib / "case");
        ASSERT_FALSE(loaded.ok());
        EXPECT_TRUE(mentions(loaded.error().message, "The case 'case' is broken")) << loaded.error().message;
        EXPECT_TRUE(mentions(loaded.error().message, row.mentions)) << loaded.error().message;
    }
}

TEST(CaseLibraryTest, SnapshotsAreSavedIntoTheCaseAndLeaveItIntact) {
    TempDir lib;
    writePhantomCase(lib / "case");
    Snapshot s;
    s.effectsEnabled = true;
    s.effects.mapping.kind = MappingKind::VolumeLens;
    s.roi = {10, 20, 10, 20, 5, 9};
    auto saved = saveCaseSnapshot(lib / "case", "before-clipping", s);
    ASSERT_TRUE(saved.ok()) << saved.error().message;
    ASSERT_TRUE(saveCaseSnapshot(lib / "case", "approach_2", s).ok());
    EXPECT_EQ(listCaseSnapshots(lib / "case"), (std::vector<std::string>{"approach_2", "before-clipping"}));
    auto read = readSnapshotFile(saved.value());
    ASSERT_TRUE(read.ok());
    EXPECT_EQ(read->snapshot.roi, s.roi);
    EXPECT_EQ(read->snapshot.effects.mapping.kind, MappingKind::VolumeLens);
    EXPECT_FALSE(summarizeCase(lib / "case", true).broken);

    for (const char* bad : {"", "../escape", "a/b", "name with spaces"}) {
        auto refused = saveCaseSnapshot(lib / "case", bad, s);
        ASSERT_FALSE(refused.ok()) << bad;
        EXPECT_TRUE(mentions(refused.error().message, "cannot name a snapshot"));
    }
    EXPECT_FALSE(saveCaseSnapshot(lib.path(), "x", s).ok());  // not a case folder
}

// The importer finds the body mask while volume.raw goes to disk
// (WriteCaseOptions::whileFlushing), after its write or, on two cores,
// beside it: what that work adds to the case's description is in case.json,
// and its failure (an error or an exception) leaves no case and no
// temporary folder behind, nor touches the case it was to replace.
struct BesideCase {
    const char* name;
    bool besideTheWrite;
};
const BesideCase kBeside[] = {{"afterTheWrite", false}, {"besideTheWrite", true}};

TEST(CaseLibraryTest, WorkWhileTheVolumeFlushesCompletesTheCaseOrLeavesNothing) {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    CaseInfo info;
    info.modality = "CT";
    info.sourceKind = "phantom";
    const std::uintmax_t volumeBytesWritten = phantom->volume.voxels().size_bytes();
    for (const BesideCase& c : kBeside) {
        SCOPED_TRACE(c.name);
        TempDir lib;
        WriteCaseOptions completing;
        completing.besideTheWrite = c.besideTheWrite;
        completing.whileFlushing = [&](CaseInfo& writing) -> Result<void> {
            // After the write, volume.raw is already whole in the temporary folder.
            std::uintmax_t rawBytes = 0;
            for (const auto& entry : fs::directory_iterator(lib.path()))
                if (entry.path().filename().string().starts_with(".complete.tmp-"))
                    rawBytes = fs::file_size(entry.path() / kVolumeRawName);
            if (!c.besideTheWrite) {
                EXPECT_EQ(rawBytes, volumeBytesWritten);
            }
            EXPECT_EQ(writing.modality, "CT");
            writing.outsideBodyVoxels = 1234;
            writing.preset = "ct-angiography";
            return success();
        };
        auto written = writeCase(lib / "complete", phantom->volume, info, completing);
        ASSERT_TRUE(written.ok()) << written.error().message;
        auto json = readFile(lib / "complete" / kCaseJsonName, 1 << 20);
        ASSERT_TRUE(json.ok());
        EXPECT_TRUE(mentions(*json, "\"outside_body_voxels\": 1234")) << *json;
        EXPECT_TRUE(mentions(*json, "\"preset\": \"ct-angiography\"")) << *json;
        EXPECT_TRUE(loadCase(lib / "complete").ok());

        const auto before = readFile(lib / "complete" / kCaseJsonName, 1 << 20);
        const std::pair<std::function<Result<void>(CaseInfo&)>, const char*> failures[] = {
            {[](CaseInfo&) -> Result<void> { return Error{"The body mask failed on purpose."}; },
             "The body mask failed on purpose."},
            {[](CaseInfo&) -> Result<void> { throw std::runtime_error("thrown on purpose"); },
             "Completing the case's description failed: thrown on purpose."},
        };
        for (const auto& [work, message] : failures) {
            WriteCaseOptions failing;
            failing.replace = true;
            failing.besideTheWrite = c.besideTheWrite;
            failing.whileFlushing = work;
            for (const char* name : {"complete", "fresh"}) {
                SCOPED_TRACE(name);
                auto refused = writeCase(lib / name, phantom->volume, info, failing);
                ASSERT_FALSE(refused.ok());
                EXPECT_EQ(refused.error().message, message);
            }
        }
        EXPECT_FALSE(fs::exists(lib / "fresh"));
        EXPECT_EQ(readFile(lib / "complete" / kCaseJsonName, 1 << 20).value(), before.value());
        std::vector<std::string> left;
        for (const auto& entry : fs::directory_iterator(lib.path())) left.push_back(entry.path().filename().string());
        EXPECT_EQ(left, std::vector<std::string>{"complete"});
    }
}

TEST(CaseLibraryTest, AMissingLibraryIsAnErrorNamingIt) {
    auto cases = listCases("/nonexistent/volfocus/cases");
    ASSERT_FALSE(cases.ok());
    EXPECT_TRUE(mentions(cases.error().message, "/nonexistent/volfocus/cases"));
    EXPECT_TRUE(mentions(cases.error().message, "does not exist"));
}

TEST(CaseLibraryTest, CaseNamesThatTryToLeaveTheLibraryAreRefusedWithTheReason) {
    using namespace std::string_view_literals;
    const fs::path library = "/var/lib/volfocus/cases";
    struct Row {
        const char* what;
        std::string_view id;
        const char* reason;  // empty: accepted
    };
    const std::string longest(kMaxCaseIdBytes, 'a');
    const std::string tooLong(kMaxCaseIdBytes + 1, 'a');
    const Row rows[] = {
        {"plain id", "phantom-small", ""},
        {"spaces, dots and brackets inside", "2026-01-01 CTA (head) v1.2", ""},
        {"two dots inside a name", "a..b", ""},
        {"the longest name", longest, ""},
        {"empty", "", "it is empty"},
        {"current folder", ".", "outside the cases"},
        {"parent folder", "..", "outside the cases"},
        {"parent then a sibling", "../etc", "starts with '.'"},
        {"deep traversal", "../../../etc/passwd", "starts with '.'"},
        {"traversal after a name", "case/../../etc", "path separator"},
        {"absolute path", "/etc/passwd", "path separator"},
        {"sub-folder", "case/snapshots", "path separator"},
        {"backslash", "case\\..\\x", "path separator"},
        {"trailing separator", "case/", "path separator"},
        {"hidden folder", ".hidden", "hidden folder"},
        {"a case being written", ".case.tmp-abc123", "case being written"},
        {"three dots", "...", "starts with '.'"},
        {"newline (log injection)", "case\nvolfocus-kiosk: fake line", "not printable ASCII"},
        {"tab", "case\tone", "not printable ASCII"},
        {"NUL byte", "case\0/../../etc"sv, "path separator"},
        {"NUL byte alone", "case\0"sv, "not printable ASCII"},
        {"escape sequence", "\x1b[2Jcase", "not printable ASCII"},
        {"DEL", "case\x7f", "not printable ASCII"},
        {"UTF-8", "caf\xc3\xa9", "not printable ASCII"},
        {"one byte too long", tooLong, "129 bytes long, more than 128"},
        {"leading space", " case", "starts or ends with a space"},
        {"trailing space", "case ", "starts or ends with a space"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        auto dir = caseDirectory(library, row.id);
        if (*row.reason == '\0') {
            ASSERT_TRUE(dir.ok()) << dir.error().message;
            EXPECT_EQ(*dir, library / std::string(row.id));
            EXPECT_EQ(dir->parent_path(), library);
            continue;
        }
        ASSERT_FALSE(dir.ok()) << dir->string();
        const std::string& message = dir.error().message;
        EXPECT_TRUE(mentions(message, row.reason)) << message;
        EXPECT_TRUE(mentions(message, "is refused")) << message;
        EXPECT_TRUE(mentions(message, library.string())) << message;
        // The message can go to a log: no control or non-ASCII bytes in it.
        for (const char c : message) {
            const auto b = static_cast<unsigned char>(c);
            EXPECT_TRUE(b >= 0x20 && b < 0x7f) << "byte " << int(b) << " in: " << message;
        }
    }
    EXPECT_TRUE(mentions(caseDirectory(library, "case\n").error().message, "\"case\\x0a\""));
}

TEST(CaseLibraryTest, ACaseOutsideTheLibraryIsNotLoadedByName) {
    TempDir root;
    fs::create_directory(root / "cases");
    const Written inside = writePhantomCase(root / "cases" / "inside", 1);
    writePhantomCase(root / "outside", 2);  // a valid case, one folder up
    auto loaded = loadCase(root / "cases", "inside");
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    EXPECT_EQ(loaded->summary.info.patientId, "LIB-1");
    for (const char* id : {"../outside", "/tmp/../outside", ".."}) {
        auto refused = loadCase(root / "cases", id);
        ASSERT_FALSE(refused.ok()) << id;
        EXPECT_TRUE(mentions(refused.error().message, "is refused")) << refused.error().message;
    }
    auto missing = loadCase(root / "cases", "no-such-case");
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(mentions(missing.error().message, "no-such-case")) << missing.error().message;
}

// What happens to volume.raw after the case was loaded, while the kiosk
// shows it. Each row runs in a child process, because with a memory-mapped
// volume the truncation rows kill the reader with SIGBUS.
TEST(CaseLibraryTest, ALoadedCaseSurvivesItsFilesBeingTruncatedRewrittenOrRemoved) {
    struct Row {
        const char* what;
        std::function<void(const fs::path& caseDir)> damage;
    };
    const auto truncateTo = [](double fraction) {
        return [fraction](const fs::path& d) {
            const auto size = fs::file_size(d / kVolumeRawName);
            fs::resize_file(d / kVolumeRawName, static_cast<std::uintmax_t>(fraction * static_cast<double>(size)));
        };
    };
    const Row rows[] = {
        {"volume.raw truncated to nothing", truncateTo(0.0)},
        {"volume.raw truncated to half", truncateTo(0.5)},
        {"volume.raw truncated by one page",
         [](const fs::path& d) { fs::resize_file(d / kVolumeRawName, fs::file_size(d / kVolumeRawName) - 4096); }},
        {"volume.raw rewritten in place with zeros",
         [](const fs::path& d) {
             const auto size = fs::file_size(d / kVolumeRawName);
             std::fstream f(d / kVolumeRawName, std::ios::in | std::ios::out | std::ios::binary);
             const std::string zeros(static_cast<std::size_t>(size), '\0');
             f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
         }},
        {"the case folder removed", [](const fs::path& d) { fs::remove_all(d); }},
        {"the case folder replaced by another case",
         [](const fs::path& d) {
             fs::remove_all(d);
             writePhantomCase(d, 7);
         }},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        TempDir lib;
        const Written written = writePhantomCase(lib / "case");
        const std::string expected = volumeChecksum(volumeBytes(written.volume));
        EXPECT_EXIT(
            {
                auto loaded = loadCase(lib / "case");
                if (!loaded) {
                    std::fprintf(stderr, "%s\n", loaded.error().message.c_str());
                    std::_Exit(2);
                }
                row.damage(lib / "case");
                // Everything the viewer may read later: every voxel.
                const std::string now = volumeChecksum(volumeBytes(loaded->volume));
                if (now != expected) {
                    std::fprintf(stderr, "the voxels changed: %s, not %s\n", now.c_str(), expected.c_str());
                    std::_Exit(3);
                }
                std::_Exit(0);
            },
            ::testing::ExitedWithCode(0), "");
    }
    // Afterwards the library says what happened to the file.
    TempDir lib;
    writePhantomCase(lib / "case");
    fs::resize_file(lib / "case" / kVolumeRawName, 100);
    auto loaded = loadCase(lib / "case");
    ASSERT_FALSE(loaded.ok());
    EXPECT_TRUE(mentions(loaded.error().message, "truncated")) << loaded.error().message;
}

TEST(MappedFileTest, ACopyOfAFileShorterThanExpectedIsAnErrorNamingIt) {
    TempDir dir;
    ASSERT_TRUE(writeFileAtomically(dir / "volume.raw", std::string(1000, 'v')).ok());
    auto whole = MappedFile::copyOf(dir / "volume.raw", 1000);
    ASSERT_TRUE(whole.ok()) << whole.error().message;
    EXPECT_EQ(static_cast<char>(whole.value()->bytes()[999]), 'v');
    auto shorter = MappedFile::copyOf(dir / "volume.raw", 1002);
    ASSERT_FALSE(shorter.ok());
    EXPECT_TRUE(mentions(shorter.error().message, "volume.raw' ended after 1000 of 1002 bytes"))
        << shorter.error().message;
    auto missing = MappedFile::copyOf(dir / "none.raw", 10);
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(mentions(missing.error().message, "none.raw")) << missing.error().message;
}

// Why loadCase copies: a mapping of a truncated file kills its reader.
TEST(MappedFileTest, ReadingAMappingWhoseFileWasTruncatedRaisesSigbus) {
    TempDir dir;
    const std::string bytes(1 << 20, 'v');
    ASSERT_TRUE(writeFileAtomically(dir / "volume.raw", bytes).ok());
    auto mapped = MappedFile::open(dir / "volume.raw");
    ASSERT_TRUE(mapped.ok()) << mapped.error().message;
    const std::span<const std::byte> view = mapped.value()->bytes();
    ASSERT_EQ(view.size(), bytes.size());
    EXPECT_EQ(static_cast<char>(view[view.size() - 1]), 'v');
    // AddressSanitizer catches the SIGBUS itself, reports it and then exits 1 or, with
    // abort_on_error=1 as scripts/test.sh sets, aborts; its report must name the BUS.
#if VOLFOCUS_ADDRESS_SANITIZER
    const auto killedByTheTruncation = [](int status) {
        return (WIFSIGNALED(status) && (WTERMSIG(status) == SIGBUS || WTERMSIG(status) == SIGABRT)) ||
               (WIFEXITED(status) && WEXITSTATUS(status) == 1);
    };
    const char* const report = "AddressSanitizer: BUS";
#else
    const auto killedByTheTruncation = [](int status) { return WIFSIGNALED(status) && WTERMSIG(status) == SIGBUS; };
    const char* const report = "";
#endif
    EXPECT_EXIT(
        {
            fs::resize_file(dir / "volume.raw", 0);
            volatile std::byte last = view[view.size() - 1];
            (void)last;
            std::_Exit(0);
        },
        killedByTheTruncation, report);
}

}  // namespace
}  // namespace volfocus::io
