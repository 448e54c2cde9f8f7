#include "kiosk/SessionPlayer.h"
#include "kiosk/SessionRecorder.h"

#include <gtest/gtest.h>

#include <filesystem>

using namespace volfocus;
using namespace volfocus::kiosk;
using volfocus::ui::Session;
using volfocus::ui::SessionLine;
using volfocus::ui::State;

namespace {
SessionLine press(int button) {
    SessionLine l;
    l.event.type = input::InputType::PointerButton;
    l.event.pressed = true;
    l.event.button = button;
    return l;
}
SessionLine tick(std::int64_t dtUs) { return {true, dtUs, {}}; }
}  // namespace

TEST(SessionPlayerTest, EachFrameReplaysItsInputsThenItsTick) {
    SessionPlayer player(Session{"phantom-tiny", "", {press(1), press(2), tick(0), tick(33'333), press(3)}});
    auto first = player.nextFrame();
    ASSERT_EQ(first.size(), 3u);
    EXPECT_EQ(first[1].event.button, 2);
    EXPECT_TRUE(first[2].tick);
    auto second = player.nextFrame();
    ASSERT_EQ(second.size(), 1u);
    EXPECT_EQ(second[0].dtUs, 33'333);
    EXPECT_FALSE(player.finished());
    // A session cut short (a kiosk killed while recording) ends on inputs.
    EXPECT_EQ(player.nextFrame().size(), 1u);
    EXPECT_TRUE(player.finished());
    EXPECT_TRUE(player.nextFrame().empty());
}

TEST(SessionPlayerTest, ARecordedTickAdvancesTheMachineByItsTimeAsReplayed) {
    const ui::UiEvent t = SessionPlayer::tickEvent(tick(33'333));
    EXPECT_EQ(t.kind, ui::EventKind::Tick);
    EXPECT_DOUBLE_EQ(t.dt, 0.033333);
    EXPECT_TRUE(t.replayed);
}

TEST(SessionRecorderTest, RecordsOnlyWhatTheUserDidInExploreAndWritesItAsASession) {
    const auto path = std::filesystem::path(testing::TempDir()) / "SessionRecorderTest.session";
    std::filesystem::remove(path);
    SessionRecorder recorder(path);
    recorder.tick(0, State::Explore);  // before a case is open: nothing
    recorder.begin("phantom-tiny", "volfocus-view 1\n");
    recorder.input(press(1).event, State::Explore);
    recorder.tick(33'333, State::Explore);
    recorder.input(press(2).event, State::CaseSelect);
    recorder.tick(33'333, State::Playback);
    ASSERT_TRUE(recorder.finish().ok());
    EXPECT_FALSE(recorder.recording());
    auto read = ui::readSession(path);
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_EQ(read->caseId, "phantom-tiny");
    ASSERT_EQ(read->lines.size(), 2u);
    EXPECT_EQ(read->lines[0].event.button, 1);
    EXPECT_EQ(read->lines[1].dtUs, 33'333);
    std::filesystem::remove(path);
}

TEST(SessionRecorderTest, WithoutAPathNothingIsRecorded) {
    SessionRecorder recorder;
    recorder.begin("phantom-tiny", "");
    EXPECT_FALSE(recorder.recording());
    EXPECT_TRUE(recorder.finish().ok());
}
