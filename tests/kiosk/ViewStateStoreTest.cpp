#include "kiosk/ViewStateStore.h"

#include "UiTestSupport.h"
#include "core/AtomicFile.h"
#include "kiosk/ui/SceneText.h"

#include <gtest/gtest.h>

#include <fstream>

using namespace volfocus;
using namespace volfocus::kiosk;
namespace fs = std::filesystem;

namespace {
fs::path freshDir(const std::string& name) {
    const fs::path d = fs::path(testing::TempDir()) / ("ViewStateStoreTest-" + name);
    fs::remove_all(d);
    return d;
}
}  // namespace

TEST(ViewStateStoreTest, PersistsAtMostOnceASecondAndResumesTheCase) {
    const fs::path dir = freshDir("debounce");
    ViewStateStore store(dir);
    ui::Scene scene = ui::test::loadedScene("doe_john");
    EXPECT_FALSE(store.persist(scene, 2'000'000, false).has_value());
    auto resume = store.resumePoint();
    ASSERT_TRUE(resume.has_value());
    EXPECT_EQ(resume->caseId, "doe_john");
    EXPECT_EQ(viewStateBody(resume->text), ui::viewStateText(scene));

    scene.focus.centreMm.x += 5.0;
    (void)store.persist(scene, 2'500'000, false);  // half a second later: not yet
    EXPECT_EQ(viewStateBody(store.resumePoint()->text), viewStateBody(resume->text));
    (void)store.persist(scene, 3'000'000, false);
    EXPECT_EQ(viewStateBody(store.resumePoint()->text), ui::viewStateText(scene));

    store.forget();  // the case was closed
    EXPECT_FALSE(store.resumePoint().has_value());
    fs::remove_all(dir);
}

TEST(ViewStateStoreTest, AFailingWriteIsReportedOnceUntilItChanges) {
    const fs::path dir = freshDir("failing");
    fs::create_directories(dir.parent_path());
    std::ofstream(dir) << "a file where the state directory should be";
    ViewStateStore store(dir);
    const ui::Scene scene = ui::test::loadedScene();
    auto first = store.persist(scene, 2'000'000, false);
    ASSERT_TRUE(first.has_value());
    EXPECT_NE(first->find(dir.string()), std::string::npos) << *first;
    EXPECT_FALSE(store.persist(scene, 2'000'000, true).has_value());  // the same failure again
    fs::remove(dir);
}

TEST(ViewStateStoreTest, SnapshotsArePerCase) {
    const fs::path dir = freshDir("snapshots");
    ViewStateStore store(dir);
    EXPECT_FALSE(store.readSnapshot("phantom").ok());
    ASSERT_TRUE(store.saveSnapshot("phantom", ui::test::loadedScene()).ok());
    auto text = store.readSnapshot("phantom");
    ASSERT_TRUE(text.ok());
    EXPECT_EQ(*text, ui::viewStateText(ui::test::loadedScene()));
    EXPECT_FALSE(store.readSnapshot("broken").ok());
    fs::remove_all(dir);
}

TEST(ViewStateStoreTest, WithoutAStateDirectoryNothingIsStoredNorResumed) {
    ViewStateStore store;
    EXPECT_FALSE(store.enabled());
    EXPECT_FALSE(store.persist(ui::test::loadedScene(), 5'000'000, true).has_value());
    EXPECT_FALSE(store.resumePoint().has_value());
}

TEST(ViewStateStoreTest, TheViewStartsAtItsOwnHeader) {
    EXPECT_EQ(viewStateBody("volfocus-kiosk-state 1\ncase x\nvolfocus-view 1\ncase x\n"), "volfocus-view 1\ncase x\n");
    EXPECT_EQ(viewStateBody("no header\n"), "no header\n");
}

// Measure mode's distances go where the view goes: into the resume point and
// the snapshot, and back out of them.
TEST(ViewStateStoreTest, MeasurementsAreResumedAndKeptInSnapshots) {
    const fs::path dir = freshDir("measurements");
    ViewStateStore store(dir);
    ui::Scene scene = ui::test::loadedScene();
    ui::Command add(ui::CommandKind::AddMeasurement, ui::Pane::Axial, 0, glm::dvec3(10.5, -3.25, 4.0));
    add.value2 = glm::dvec3(14.0, -1.0, 4.0);
    ui::applyCommand(scene, add);
    (void)store.persist(scene, 2'000'000, true);
    ASSERT_TRUE(store.saveSnapshot("phantom", scene).ok());
    for (const std::string& text :
         {viewStateBody(store.resumePoint().value().text), store.readSnapshot("phantom").value()}) {
        ui::Scene restored = ui::test::loadedScene();
        ASSERT_TRUE(ui::applyViewState(restored, text, "stored").ok()) << text;
        EXPECT_EQ(restored.measurements, scene.measurements) << text;
    }
    fs::remove_all(dir);
}
