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

// The F+C toggle of 7.2.2 and 7.2.3: every effect off in one step and back
// as it was; with none on it does nothing; an effect switched on by hand or
// the reset drops what was set aside.
TEST(SceneCommandTest, EffectsGoOffAndBackAsTheyWereInOneStep) {
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::ToggleEffects));
    EXPECT_FALSE(s.effectsSetAside) << "nothing on, nothing to set aside";
    applyCommand(s, Command(CommandKind::CycleMapping));
    applyCommand(s, Command(CommandKind::AdjustMapping, Pane::Volume, 0, glm::dvec3(1.0, 0, 0)));
    applyCommand(s, Command(CommandKind::CycleHighlight));
    const FocusContextParams on = s.effects;
    applyCommand(s, Command(CommandKind::ToggleEffects));
    EXPECT_FALSE(effectsOn(s));
    EXPECT_EQ(s.effects.mapping.magnification, on.mapping.magnification) << "the parameters stay";
    applyCommand(s, Command(CommandKind::ToggleEffects));
    EXPECT_EQ(s.effects, on);
    EXPECT_FALSE(s.effectsSetAside);
    applyCommand(s, Command(CommandKind::ToggleEffects));
    applyCommand(s, Command(CommandKind::CycleAttenuation));
    EXPECT_FALSE(s.effectsSetAside) << "an effect switched on by hand";
    applyCommand(s, Command(CommandKind::ToggleEffects));
    applyCommand(s, Command(CommandKind::Reset));
    EXPECT_FALSE(s.effectsSetAside) << "the reset";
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
