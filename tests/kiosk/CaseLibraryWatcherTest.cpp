// The case library's watch on a real folder: real inotify, cases written
// the way volfocus-import and volfocus-inbox write them (io/CaseFile.h
// writeCase: a hidden folder renamed into place). The clock is the test's,
// so the debounce and the periodic look are exact; the kernel queues an
// event before the call that caused it returns.
#include "kiosk/CaseLibraryWatcher.h"

#include "core/CtaPhantom.h"
#include "io/CaseFile.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include <unistd.h>

namespace fs = std::filesystem;
using namespace volfocus;
using io::CaseInfo, io::WriteCaseOptions, io::kCaseJsonName, io::writeCase;
using kiosk::CaseLibraryWatcher;

namespace {

fs::path freshLibrary(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / ("volfocus-watch-" + name + "-" + std::to_string(getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir / "cases");
    return dir / "cases";
}

const Volume& tinyVolume() {
    static const Volume volume = [] {
        auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
        EXPECT_TRUE(phantom.ok());
        return std::move(phantom->volume);
    }();
    return volume;
}

void writeTestCase(const fs::path& dir, const std::string& patient, bool replace = false) {
    CaseInfo info;
    info.patientName = patient;
    WriteCaseOptions options;
    options.replace = replace;
    auto written = writeCase(dir, tinyVolume(), info, options);
    ASSERT_TRUE(written.ok()) << written.error().message;
}

struct LibraryChange {
    const char* name;
    std::function<void(const fs::path& library)> change;
    bool listed;  // the kiosk lists the library again
};

const LibraryChange kChanges[] = {
    {"ACaseRenamedIntoPlace", [](const fs::path& l) { writeTestCase(l / "new-case", "DOE^NEW"); }, true},
    {"ACaseRemoved", [](const fs::path& l) { fs::remove_all(l / "old-case"); }, true},
    {"ACaseReplaced", [](const fs::path& l) { writeTestCase(l / "old-case", "DOE^REPLACED", true); }, true},
    {"ACaseMovedAway", [](const fs::path& l) { fs::rename(l / "old-case", l.parent_path() / "moved"); }, true},
    {"AHiddenFolderOfACaseBeingWritten", [](const fs::path& l) { fs::create_directories(l / ".incoming-1"); }, false},
    {"AFileBesideTheCases", [](const fs::path& l) { std::ofstream(l / ".lock") << "1"; }, false},
    {"Nothing", [](const fs::path&) {}, false},
};

void PrintTo(const LibraryChange& c, std::ostream* os) { *os << c.name; }

class CaseLibraryWatcherChange : public testing::TestWithParam<LibraryChange> {};

}  // namespace

TEST_P(CaseLibraryWatcherChange, ListsTheLibraryOnceAfterAQuietSpellOnlyWhenACaseChanged) {
    const LibraryChange& c = GetParam();
    const fs::path library = freshLibrary(c.name);
    writeTestCase(library / "old-case", "DOE^OLD");
    CaseLibraryWatcher watcher(library, 0);
    ASSERT_TRUE(watcher.watching());
    EXPECT_FALSE(watcher.poll(1000));
    c.change(library);
    const std::int64_t t = 2'000'000;
    EXPECT_FALSE(watcher.poll(t)) << "a burst is listed once it is over";
    EXPECT_FALSE(watcher.poll(t + CaseLibraryWatcher::kQuietUs - 1));
    EXPECT_EQ(watcher.poll(t + CaseLibraryWatcher::kQuietUs), c.listed);
    EXPECT_FALSE(watcher.poll(t + CaseLibraryWatcher::kQuietUs + 1)) << "once per change";
    EXPECT_FALSE(watcher.poll(t + CaseLibraryWatcher::kRescanUs + 1)) << "the periodic look finds nothing new";
    fs::remove_all(library.parent_path());
}

INSTANTIATE_TEST_SUITE_P(Changes, CaseLibraryWatcherChange, testing::ValuesIn(kChanges),
                         [](const auto& param) { return std::string(param.param.name); });

TEST(CaseLibraryWatcherTest, EventsInABurstAreListedOnceTheLastIsQuiet) {
    const fs::path library = freshLibrary("burst");
    CaseLibraryWatcher watcher(library, 0);
    writeTestCase(library / "a", "DOE^A");
    EXPECT_FALSE(watcher.poll(100'000));
    writeTestCase(library / "b", "DOE^B");
    EXPECT_FALSE(watcher.poll(300'000));
    EXPECT_FALSE(watcher.poll(300'000 + CaseLibraryWatcher::kQuietUs - 1)) << "quiet since the second event only";
    EXPECT_TRUE(watcher.poll(300'000 + CaseLibraryWatcher::kQuietUs));
    fs::remove_all(library.parent_path());
}

// What the watch on the library folder cannot see, the periodic look does.
TEST(CaseLibraryWatcherTest, ALibraryThatAppearsLaterIsWatchedFromTheNextLook) {
    const fs::path library = freshLibrary("later");
    fs::remove_all(library);
    CaseLibraryWatcher watcher(library, 0);
    EXPECT_FALSE(watcher.watching());
    fs::create_directories(library);
    writeTestCase(library / "first", "DOE^FIRST");
    EXPECT_FALSE(watcher.poll(CaseLibraryWatcher::kRescanUs - 1));
    EXPECT_TRUE(watcher.poll(CaseLibraryWatcher::kRescanUs)) << "the look finds the library and its case";
    EXPECT_TRUE(watcher.watching());
    writeTestCase(library / "second", "DOE^SECOND");
    const std::int64_t t = CaseLibraryWatcher::kRescanUs + 1000;
    EXPECT_FALSE(watcher.poll(t));
    EXPECT_TRUE(watcher.poll(t + CaseLibraryWatcher::kQuietUs)) << "now through inotify, long before the next look";
    fs::remove_all(library.parent_path());
}

TEST(CaseLibraryWatcherTest, ACaseRewrittenInsideItsFolderIsSeenByTheLook) {
    const fs::path library = freshLibrary("inside");
    writeTestCase(library / "a", "DOE^A");
    CaseLibraryWatcher watcher(library, 0);
    // Not through writeCase: a case.json replaced inside the case folder
    // raises no event on the library folder.
    const fs::path json = library / "a" / kCaseJsonName;
    std::ofstream(library / "a" / "case.json.new") << "{";
    fs::rename(library / "a" / "case.json.new", json);
    EXPECT_FALSE(watcher.poll(CaseLibraryWatcher::kRescanUs - 1));
    EXPECT_TRUE(watcher.poll(CaseLibraryWatcher::kRescanUs));
    fs::remove_all(library.parent_path());
}

TEST(CaseLibraryWatcherTest, ALibraryRemovedAndMadeAgainIsWatchedAgain) {
    const fs::path library = freshLibrary("again");
    writeTestCase(library / "a", "DOE^A");
    CaseLibraryWatcher watcher(library, 0);
    fs::remove_all(library);
    EXPECT_FALSE(watcher.poll(1000));
    EXPECT_TRUE(watcher.poll(1000 + CaseLibraryWatcher::kQuietUs)) << "its cases are gone";
    EXPECT_FALSE(watcher.watching());
    fs::create_directories(library);
    writeTestCase(library / "b", "DOE^B");
    // A listing is a look: the next one is due kRescanUs after it.
    EXPECT_FALSE(watcher.poll(1000 + CaseLibraryWatcher::kQuietUs + CaseLibraryWatcher::kRescanUs - 1));
    EXPECT_TRUE(watcher.poll(1000 + CaseLibraryWatcher::kQuietUs + CaseLibraryWatcher::kRescanUs));
    EXPECT_TRUE(watcher.watching());
    fs::remove_all(library.parent_path());
}

TEST(CaseLibraryWatcherTest, ALibraryThatIsAFileIsNotWatchedAndSaysWhy) {
    const fs::path library = freshLibrary("file");
    fs::remove_all(library);
    std::ofstream(library) << "not a folder";
    const CaseLibraryWatcher watcher(library, 0);
    EXPECT_FALSE(watcher.watching());
    EXPECT_EQ(watcher.problem(), "The case library " + library.string() +
                                     " cannot be watched (Not a directory); it is looked at every 10 s instead.");
    const CaseLibraryWatcher missing(library.parent_path() / "missing", 0);
    EXPECT_FALSE(missing.watching());
    EXPECT_EQ(missing.problem(), "") << "a library that does not exist yet is no fault";
    fs::remove_all(library.parent_path());
}
