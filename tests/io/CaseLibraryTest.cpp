#include "io/CaseLibrary.h"

#include "TempDir.h"
#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"
#include "io/CaseFile.h"
#include "io/SnapshotFile.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <functional>

namespace volfocus {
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
    if (saved) ::setenv(kCaseLibraryEnv, keep.c_str(), 1); else ::unsetenv(kCaseLibraryEnv);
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

TEST(CaseLibraryTest, AMissingLibraryIsAnErrorNamingIt) {
    auto cases = listCases("/nonexistent/volfocus/cases");
    ASSERT_FALSE(cases.ok());
    EXPECT_TRUE(mentions(cases.error().message, "/nonexistent/volfocus/cases"));
    EXPECT_TRUE(mentions(cases.error().message, "does not exist"));
}

} // namespace
} // namespace volfocus
