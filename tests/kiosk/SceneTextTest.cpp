#include "kiosk/ui/SceneText.h"
#include "UiTestSupport.h"

#include <gtest/gtest.h>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

TEST(SceneTextTest, ViewStateRoundTripsExactly) {
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::Orbit, Pane::Volume, 0, glm::dvec3(0.3, -0.2, 0)));
    applyCommand(s, Command(CommandKind::CycleMapping));
    applyCommand(s, Command(CommandKind::AdjustMapping, Pane::Volume, 0, glm::dvec3(1.0 / 3.0, 0, 0)));
    applyCommand(s, Command(CommandKind::CycleAttenuation));
    applyCommand(s, Command(CommandKind::CycleHighlight));
    applyCommand(s, Command(CommandKind::AdjustCrop, Pane::Volume, 2, glm::dvec3(0.1, -0.2, 0)));
    applyCommand(s, Command(CommandKind::ToggleSliceLock));
    applyCommand(s, Command(CommandKind::PanSlice, Pane::Coronal, 0, glm::dvec3(3, 4, 0)));
    applyCommand(s, Command(CommandKind::SelectPane, Pane::Sagittal));
    applyCommand(s, Command(CommandKind::ToggleMaximise));
    Scene restored = loadedScene();
    ASSERT_FALSE(sameView(s, restored));
    auto r = applyViewState(restored, viewStateText(s), "view.txt");
    ASSERT_TRUE(r.ok()) << r.error().message;
    EXPECT_EQ(viewStateText(restored), viewStateText(s));
    EXPECT_EQ(restored.camera.orientation, s.camera.orientation);
    EXPECT_EQ(restored.layout.maximised, Pane::Sagittal);
}

// Effects switched off in one step come back after a restart as they were;
// a view state without the line has none set aside.
TEST(SceneTextTest, EffectsSwitchedOffRoundTripAndSwitchBackOn) {
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::CycleMapping));
    applyCommand(s, Command(CommandKind::CycleAttenuation));
    const FocusContextParams on = s.effects;
    applyCommand(s, Command(CommandKind::ToggleEffects));
    ASSERT_TRUE(s.effectsSetAside);
    EXPECT_NE(viewStateText(s).find("\neffects-off bifocal distance 0\n"), std::string::npos) << viewStateText(s);
    Scene restored = loadedScene();
    ASSERT_TRUE(applyViewState(restored, viewStateText(s), "view.txt").ok());
    EXPECT_EQ(restored.effectsSetAside, s.effectsSetAside);
    applyCommand(restored, Command(CommandKind::ToggleEffects));
    EXPECT_EQ(restored.effects, on);
    EXPECT_EQ(viewStateText(loadedScene()).find("effects-off"), std::string::npos);
}

// The three renderings round-trip, and a view state written before shading
// existed ("render composite") shows what it showed then: unshaded.
TEST(SceneTextTest, EachRenderingRoundTripsAndOldCompositeStatesStayUnshaded) {
    Scene s = loadedScene();
    for (const char* expected : {"shaded", "composite", "mip", "shaded"}) {
        EXPECT_EQ(std::string(renderModeName(s)), expected);
        Scene restored = loadedScene();
        restored.shaded = !s.shaded;
        ASSERT_TRUE(applyViewState(restored, viewStateText(s), "view.txt").ok());
        EXPECT_EQ(restored.shaded, s.shaded) << expected;
        EXPECT_EQ(restored.compositeMode, s.compositeMode) << expected;
        applyCommand(s, Command(CommandKind::ToggleComposite));
    }
}

// The preset and the table round-trip; a view state written before them
// shows what it showed then: no preset (the grey ramps), and the table is
// hidden as it is by default.
TEST(SceneTextTest, PresetAndTableRoundTripAndOlderStatesHaveNoPresetAndHideTheTable) {
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::NextPreset, Pane::Volume, 0, glm::dvec3(1, 0, 0)));
    applyCommand(s, Command(CommandKind::ToggleOutsideBody));
    ASSERT_NE(s.preset, "ct-angio");
    ASSERT_FALSE(s.hideOutsideBody);
    const std::string text = viewStateText(s);
    EXPECT_NE(text.find("\npreset " + s.preset + "\n"), std::string::npos) << text;
    EXPECT_NE(text.find("\noutside-body shown\n"), std::string::npos) << text;
    Scene restored = loadedScene();
    ASSERT_TRUE(applyViewState(restored, text, "view.txt").ok());
    EXPECT_EQ(restored.preset, s.preset);
    EXPECT_FALSE(restored.hideOutsideBody);
    EXPECT_EQ(viewStateText(restored), text);

    std::string old;
    for (std::size_t at = 0, end; at < text.size(); at = end + 1) {
        end = text.find('\n', at);
        const std::string line = text.substr(at, end - at + 1);
        if (line.rfind("preset ", 0) != 0 && line.rfind("outside-body ", 0) != 0) old += line;
    }
    Scene fromOld = loadedScene();
    ASSERT_EQ(fromOld.preset, "ct-angio");
    ASSERT_TRUE(applyViewState(fromOld, old, "old-view.txt").ok());
    EXPECT_EQ(fromOld.preset, "") << "no preset: the grey ramps";
    EXPECT_EQ(currentPreset(fromOld), nullptr);
    EXPECT_TRUE(fromOld.hideOutsideBody);
    std::string expected = text;
    expected.erase(expected.find("preset "), std::string("preset \n").size() + s.preset.size());
    expected.replace(expected.find("outside-body shown"), 18, "outside-body hidden");
    EXPECT_EQ(viewStateText(fromOld), expected);
}

struct BadView {
    const char* name;
    const char* from;
    const char* to;
    const char* expected;
};

class SceneTextErrors : public testing::TestWithParam<BadView> {};

TEST_P(SceneTextErrors, RefusedWithTheFileAndReasonAndSceneUnchanged) {
    const Scene original = loadedScene();
    std::string text = viewStateText(original);
    const auto at = text.find(GetParam().from);
    ASSERT_NE(at, std::string::npos) << GetParam().from;
    text.replace(at, std::string(GetParam().from).size(), GetParam().to);
    Scene s = loadedScene();
    applyCommand(s, Command(CommandKind::CycleMapping));
    const std::string before = viewStateText(s);
    auto r = applyViewState(s, text, "state/view.txt");
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("state/view.txt"), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(GetParam().expected), std::string::npos) << r.error().message;
    EXPECT_EQ(viewStateText(s), before);
}

INSTANTIATE_TEST_SUITE_P(
    Cases, SceneTextErrors,
    testing::Values(BadView{"Magic", "volfocus-view 1", "volfocus-vue 1", "is not a view state"},
                    BadView{"OtherCase", "case phantom", "case other", "\"other\""},
                    BadView{"NotANumber", "colour 300", "colour abc", "not a finite number"},
                    BadView{"Infinite", "colour 300", "colour inf", "not a finite number"},
                    BadView{"Magnification", "mapping none 2.5", "mapping bifocal 0.5", "magnification"},
                    BadView{"Mapping", "mapping none", "mapping swirl", "unknown mapping"},
                    BadView{"FocusOutside", "focus 125", "focus 9999", "focus"},
                    BadView{"Crop", "crop 0 0 0 1 1 1", "crop 0.5 0 0 0.2 1 1", "crop box"},
                    BadView{"Pane", "layout 3 -1", "layout 7 -1", "pane numbers"},
                    BadView{"Truncated", "crop 0 0 0 1 1 1", "crop 0 0", "needs 6 values"},
                    BadView{"Rendering", "render shaded", "render glossy", "unknown rendering"},
                    BadView{"Preset", "preset ct-angio", "preset ct-glow", "line 11: unknown preset \"ct-glow\""},
                    BadView{"PresetWords", "preset ct-angio", "preset ct angio", "line 11: unknown preset"},
                    BadView{"OutsideBody", "outside-body hidden", "outside-body maybe", "line 12: outside-body"},
                    BadView{"EffectsOff", "colour 300", "effects-off bifocal fog 1\ncolour 300",
                            "line 8: \"effects-off\" needs"},
                    BadView{"Twice", "render shaded\n", "render shaded\ncrop 0 0 0 1 1 1\n", "appears twice"},
                    BadView{"Missing", "opacity ", "opaque ", "has no \"opacity\" line"},
                    BadView{"Projection", "camera perspective", "camera fisheye", "camera projection \"fisheye\""},
                    BadView{"AttenuationFunction", "attenuation off 2", "attenuation off 4", "attenuation \"off 4\""},
                    BadView{"AttenuationMode", "attenuation off", "attenuation fog", "attenuation \"fog 2\""},
                    BadView{"HighlightFunction", "highlight 0 2", "highlight 0 0", "highlight function 0"},
                    BadView{"ZeroOrientation", "camera perspective", "camera perspective 0 0 0 0 0 0 0 100 0.5 100 #",
                            "zero quaternion"},
                    // Numbers no int holds, as a damaged file may give (found by the `view` fuzz target).
                    BadView{"PaneBeyondInt", "layout 3 -1", "layout 4e16 -1", "pane numbers"},
                    BadView{"PaneFraction", "layout 3 -1", "layout 2.5 -1", "pane numbers"},
                    BadView{"AttenuationFunctionBeyondInt", "attenuation off 2", "attenuation off 99999999999",
                            "attenuation \"off 99999999999\""},
                    BadView{"HighlightFunctionBeyondInt", "highlight 0 2", "highlight 0 4e16", "highlight function"},
                    BadView{"MeasurementCountBeyondSize", "layout 3 -1", "layout 3 -1\nmeasurements 8.9e26 1 2 3 4 5 6",
                            "six numbers per measurement"},
                    // Whole words only, and no locale's decimal comma: strtod read "2x" as 2 where
                    // it was not checked and, under de_DE, "300,5" as 300.5.
                    BadView{"Suffix", "colour 300", "colour 1.5x", "\"1.5x\" is not a finite number"},
                    BadView{"DecimalComma", "colour 300", "colour 300,5", "\"300,5\" is not a finite number"},
                    BadView{"AttenuationFunctionSuffix", "attenuation off 2", "attenuation off 2x",
                            "line 6: \"2x\" is not a finite number"},
                    BadView{"MeasurementSuffix", "layout 3 -1", "layout 3 -1\nmeasurements 1 1 2 3 4 5 6x",
                            "\"6x\" is not a finite number"}),
    [](const auto& param) { return std::string(param.param.name); });
