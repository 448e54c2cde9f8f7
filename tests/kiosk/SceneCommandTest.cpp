// The cycles one button steps through, as the mode line then names them.
#include "UiTestSupport.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

TEST(SceneCommandTest, AttenuationStepsThroughTheDistanceFunctionsThenTheViewpointThenOff) {
    Scene s = loadedScene();
    s.effects.attenuation.mode = AttenuationMode::Off;
    std::vector<std::pair<AttenuationMode, EffectFunction>> seen;
    for (int i = 0; i < 5; ++i) {
        applyCommand(s, Command(CommandKind::CycleAttenuation));
        seen.emplace_back(s.effects.attenuation.mode, s.effects.attenuation.function);
    }
    const std::vector<std::pair<AttenuationMode, EffectFunction>> expected{
        {AttenuationMode::Distance, EffectFunction::Linear},
        {AttenuationMode::Distance, EffectFunction::Quadratic},
        {AttenuationMode::Distance, EffectFunction::Cubic},
        {AttenuationMode::Viewpoint, EffectFunction::Cubic},
        {AttenuationMode::Off, EffectFunction::Cubic}};
    EXPECT_EQ(seen, expected);
}

TEST(SceneCommandTest, HighlightStepsThroughItsFunctionsThenRestrictsToTheFocusThenOff) {
    Scene s = loadedScene();
    s.effects.highlight.enabled = false;
    std::vector<std::string> seen;
    for (int i = 0; i < 5; ++i) {
        applyCommand(s, Command(CommandKind::CycleHighlight));
        const auto& h = s.effects.highlight;
        seen.push_back(!h.enabled ? "off"
                                  : std::to_string(static_cast<int>(h.function)) + (h.restrictToFocus ? " focus" : ""));
    }
    EXPECT_EQ(seen, (std::vector<std::string>{"1", "2", "3", "3 focus", "off"}));
}

TEST(SceneCommandTest, RenderingGoesShadedAsIsMipAndBack) {
    Scene s = loadedScene();
    ASSERT_TRUE(s.shaded);
    std::vector<std::string> seen;
    for (int i = 0; i < 3; ++i) {
        applyCommand(s, Command(CommandKind::ToggleComposite));
        seen.push_back(renderModeName(s));
    }
    EXPECT_EQ(seen, (std::vector<std::string>{"composite", "mip", "shaded"}));
}

TEST(SceneCommandTest, PresetsStepBothWaysAndWrapAround) {
    Scene s = loadedScene();
    const std::string first = s.preset;
    const std::size_t n = presetChoices(s).size();
    ASSERT_GE(n, 2u);
    Command next(CommandKind::NextPreset);
    next.value.x = 1.0;
    applyCommand(s, next);
    EXPECT_NE(s.preset, first);
    Command back(CommandKind::NextPreset);
    back.value.x = -1.0;
    applyCommand(s, back);
    EXPECT_EQ(s.preset, first);
    for (std::size_t i = 0; i < n; ++i) applyCommand(s, next);
    EXPECT_EQ(s.preset, first);
}
