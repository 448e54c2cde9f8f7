#include "core/RenderPreset.h"

#include "core/AtomicFile.h"
#include "core/CtaPhantom.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace volfocus {
namespace {

// A preset with point curves whose windows differ from the defaults, so that
// a mix-up between the nominal and the current windows shows.
RenderPreset curvePreset() {
    RenderPreset p;
    p.name = "test";
    p.title = "Test";
    p.lighting = Lighting{};
    p.window = {{200.0, 600.0}, {150.0, 100.0}};
    p.colour = {{-500.0, {0.0, 0.0, 0.0}}, {100.0, {1.0, 0.0, 0.0}}, {400.0, {1.0, 1.0, 0.5}}};
    p.opacity = {{0.0, 0.0}, {100.0, 0.2}, {200.0, 0.8}, {1000.0, 0.4}};
    return p;
}

TEST(RenderPresetTest, WithoutPointsClassifyIsTheWindowRampModel) {
    RenderPreset p = curvePreset();
    p.colour.clear();
    p.opacity.clear();
    const TransferFunction tfs[] = {{}, {{40.0, 80.0}, {300.0, 1.0}}, {{-600.0, 1500.0}, {1200.0, 3000.0}}};
    for (const auto& tf : tfs) {
        for (double hu = -1100.0; hu <= 3100.0; hu += 12.5) {
            const glm::dvec4 c = classify(p, tf, hu);
            const double grey = rampValue(tf.colour, hu);
            EXPECT_EQ(c.r, grey);
            EXPECT_EQ(c.g, grey);
            EXPECT_EQ(c.b, grey);
            EXPECT_EQ(c.a, rampValue(tf.opacity, hu)) << hu;
        }
    }
}

TEST(RenderPresetTest, WithoutPointsTheLutEqualsTheWindowRampLut) {
    RenderPreset p = curvePreset();
    p.colour.clear();
    p.opacity.clear();
    const TransferFunction tf{{120.0, 900.0}, {310.0, 450.0}};
    const auto ramps = buildColourLut(tf, -1024.0, 3071.0, 4096);
    const auto preset = buildColourLut(p, tf, -1024.0, 3071.0, 4096);
    ASSERT_TRUE(ramps.ok() && preset.ok());
    ASSERT_EQ(preset->entries.size(), ramps->entries.size());
    for (std::size_t i = 0; i < ramps->entries.size(); ++i) ASSERT_EQ(preset->entries[i], ramps->entries[i]) << i;
}

TEST(RenderPresetTest, ItsOwnWindowsGiveExactlyItsPoints) {
    const RenderPreset p = curvePreset();
    for (const auto& c : p.colour) {
        const glm::dvec4 v = classify(p, p.window, c.hu);
        EXPECT_EQ(glm::dvec3(v), c.rgb) << c.hu;
    }
    for (const auto& o : p.opacity) EXPECT_EQ(classify(p, p.window, o.hu).a, o.alpha) << o.hu;
    // Linear between points, the end values beyond them.
    EXPECT_DOUBLE_EQ(classify(p, p.window, 150.0).a, 0.5);
    EXPECT_DOUBLE_EQ(classify(p, p.window, 600.0).a, 0.6);
    EXPECT_DOUBLE_EQ(classify(p, p.window, 250.0).g, 0.5);
    EXPECT_EQ(classify(p, p.window, -1000.0).a, 0.0);
    EXPECT_EQ(classify(p, p.window, 3000.0).a, 0.4);
    EXPECT_EQ(glm::dvec3(classify(p, p.window, 3000.0)), glm::dvec3(1.0, 1.0, 0.5));
}

TEST(RenderPresetTest, MovingTheOpacityWindowMovesOnlyTheOpacityCurve) {
    const RenderPreset p = curvePreset();
    TransferFunction moved = p.window;
    moved.opacity.centre += 250.0;
    for (double hu = -200.0; hu <= 1200.0; hu += 10.0) {
        EXPECT_NEAR(classify(p, moved, hu + 250.0).a, classify(p, p.window, hu).a, 1e-12) << hu;
        EXPECT_EQ(glm::dvec3(classify(p, moved, hu)), glm::dvec3(classify(p, p.window, hu))) << hu;
    }
}

TEST(RenderPresetTest, WideningAWindowStretchesItsCurveAboutTheWindowCentre) {
    const RenderPreset p = curvePreset();
    TransferFunction wide = p.window;
    wide.colour.width *= 2.0;
    wide.opacity.width *= 3.0;
    const double cc = p.window.colour.centre;
    const double oc = p.window.opacity.centre;
    for (double hu = -700.0; hu <= 1200.0; hu += 10.0) {
        const glm::dvec3 rgb(classify(p, wide, cc + 2.0 * (hu - cc)));
        const glm::dvec3 nominal(classify(p, p.window, hu));
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(rgb[c], nominal[c], 1e-12) << hu;
        EXPECT_NEAR(classify(p, wide, oc + 3.0 * (hu - oc)).a, classify(p, p.window, hu).a, 1e-12) << hu;
    }
    // The curve's first opacity point (0 HU, 150 below the centre) now lies
    // 450 below it.
    EXPECT_NEAR(classify(p, wide, oc - 450.0 + 1e-9).a, 0.0, 1e-9);
    EXPECT_GT(classify(p, wide, oc - 400.0).a, 0.0);
}

TEST(RenderPresetTest, LutEntriesAreClassifySamplesOverTheRange) {
    const RenderPreset p = curvePreset();
    const TransferFunction current{{260.0, 500.0}, {100.0, 180.0}};
    const auto lut = buildColourLut(p, current, -1024.0, 3071.0, 1000);
    ASSERT_TRUE(lut.ok()) << lut.error().message;
    ASSERT_EQ(lut->entries.size(), 1000u);
    EXPECT_EQ(lut->huMin, -1024.0);
    EXPECT_EQ(lut->huMax, 3071.0);
    for (int i = 0; i < 1000; ++i) {
        const double hu = -1024.0 + 4095.0 * i / 999;
        EXPECT_EQ(lut->entries[static_cast<std::size_t>(i)], glm::vec4(classify(p, current, hu))) << i;
    }
}

TEST(RenderPresetTest, LutRefusesAnInvalidPresetAWindowOrARange) {
    RenderPreset unsorted = curvePreset();
    std::swap(unsorted.opacity[1], unsorted.opacity[2]);
    const auto a = buildColourLut(unsorted, unsorted.window, -1000.0, 1000.0, 256);
    ASSERT_FALSE(a.ok());
    EXPECT_NE(a.error().message.find("Preset 'test': the opacity point at 100 HU does not come after the one "
                                     "at 200 HU"),
              std::string::npos)
        << a.error().message;
    const RenderPreset p = curvePreset();
    EXPECT_FALSE(buildColourLut(p, {{0.0, 0.5}, {0.0, 10.0}}, -1000.0, 1000.0, 256).ok());
    EXPECT_FALSE(buildColourLut(p, p.window, 100.0, 100.0, 256).ok());
    EXPECT_FALSE(buildColourLut(p, p.window, -1000.0, 1000.0, 1).ok());
}

TEST(RenderPresetTest, FormatThenParseGivesTheSamePreset) {
    RenderPreset awkward = curvePreset();
    awkward.title = "Awkward  numbers";
    awkward.values = ValueKind::Unsigned8;
    awkward.mode = CompositeMode::Mip;
    awkward.colour = {{0.1 + 0.2, {1.0 / 3.0, 2.0 / 3.0, 1e-7}}, {254.999, {1.0, 0.0, 0.5}}};
    awkward.opacity = {{1.0 / 7.0, 0.1}, {255.0, 1.0}};
    awkward.lighting->gateStartHuPerMm = 0.0;
    awkward.lighting->gateFullHuPerMm = 1.0 / 3.0;
    ASSERT_TRUE(validateRenderPreset(awkward).ok()) << validateRenderPreset(awkward).error().message;
    const std::string text = formatRenderPreset(awkward);
    const auto back = parseRenderPreset(text, "formatted.preset");
    ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
    EXPECT_EQ(*back, awkward) << text;
}

TEST(RenderPresetTest, ParsesCommentsTabsCrlfAndATitleWithSpaces) {
    const auto p = parseRenderPreset("# a comment line\r\n"
                                     "name  vessels-2   # trailing comment\r\n"
                                     "\ttitle  CT  angiography, thin \r\n"
                                     "\n"
                                     "values hu\n"
                                     "mode mip\n"
                                     "shading 0.2 0.8 0.3 20\n"
                                     "window 300 800\n"
                                     "opacity-window\t250\t500\n"
                                     "opacity -1000 0\n"
                                     "opacity 2.5e2 1\n"
                                     "gate 10 40",
                                     "example.preset");
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_EQ(p->name, "vessels-2");
    EXPECT_EQ(p->title, "CT  angiography, thin");
    EXPECT_EQ(p->mode, CompositeMode::Mip);
    ASSERT_TRUE(p->lighting.has_value());
    EXPECT_EQ(*p->lighting, (Lighting{0.2, 0.8, 0.3, 20.0, 10.0, 40.0}));
    EXPECT_EQ(p->window, (TransferFunction{{300.0, 800.0}, {250.0, 500.0}}));
    EXPECT_TRUE(p->colour.empty());
    ASSERT_EQ(p->opacity.size(), 2u);
    EXPECT_EQ(p->opacity[1], (OpacityPoint{250.0, 1.0}));
}

TEST(RenderPresetTest, WithoutAGateTheLightingKeepsTheDefaultGate) {
    const auto p = parseRenderPreset("name a\ntitle A\nvalues hu\nmode composite\nshading 0 1 0 1\n"
                                     "window 0 10\nopacity-window 0 10\n",
                                     "a.preset");
    ASSERT_TRUE(p.ok()) << p.error().message;
    EXPECT_EQ(p->lighting->gateStartHuPerMm, Lighting{}.gateStartHuPerMm);
    EXPECT_EQ(p->lighting->gateFullHuPerMm, Lighting{}.gateFullHuPerMm);
}

// A valid preset of 7 lines; cases replace one line or add lines after it.
constexpr const char* kHead[] = {"name test",
                                 "title Test",
                                 "values hu",
                                 "mode composite",
                                 "shading 0.1 0.9 0.2 10",
                                 "window 300 800",
                                 "opacity-window 250 500"};

std::string head(int replacedLine = 0, const char* with = "") {
    std::string out;
    for (int i = 0; i < 7; ++i) {
        out += i + 1 == replacedLine ? with : kHead[i];
        out += '\n';
    }
    return out;
}

struct BadPreset {
    const char* name;
    std::string text;
    int line;  // 0: the error is about the whole file
    std::vector<std::string> words;
};

class RenderPresetRejectsTest : public ::testing::TestWithParam<BadPreset> {};

TEST_P(RenderPresetRejectsTest, WithTheFileTheLineAndTheBadValue) {
    const auto p = parseRenderPreset(GetParam().text, "bad.preset");
    ASSERT_FALSE(p.ok()) << GetParam().text;
    const std::string& m = p.error().message;
    const std::string where =
        GetParam().line > 0 ? "'bad.preset' line " + std::to_string(GetParam().line) + ": " : "'bad.preset' has ";
    EXPECT_EQ(m.rfind(where, 0), 0u) << m;
    for (const auto& w : GetParam().words) EXPECT_NE(m.find(w), std::string::npos) << "'" << w << "' in: " << m;
    EXPECT_EQ(m.back(), '.') << m;
}

INSTANTIATE_TEST_SUITE_P(
    RenderPresetBadFiles, RenderPresetRejectsTest,
    ::testing::Values(
        BadPreset{"Empty", "", 0, {"no name line"}}, BadPreset{"NoName", head(1, "# no name"), 0, {"no name line"}},
        BadPreset{"NoTitle", head(2, ""), 0, {"no title line"}}, BadPreset{"NoMode", head(4, ""), 0, {"no mode line"}},
        BadPreset{"NoValues", head(3, ""), 0, {"no values line"}},
        BadPreset{"NoShading", head(5, ""), 0, {"no shading line"}},
        BadPreset{"NoOpacityWindow", head(7, ""), 0, {"no opacity-window line"}},
        BadPreset{"UnknownKey", head() + "colour-window 300 800\n", 8, {"'colour-window' is not a preset key"}},
        BadPreset{"KeyInCapitals", head(4, "Mode composite"), 4, {"'Mode' is not a preset key"}},
        BadPreset{"DuplicateMode", head() + "mode mip\n", 8, {"mode is given again", "line 4"}},
        BadPreset{"DuplicateWindow", head() + "\nwindow 40 400\n", 9, {"window is given again", "line 6"}},
        BadPreset{"OpacityAboveOne", head() + "opacity 300 1.4\n", 8, {"the opacity 1.4 at 300 HU is outside [0, 1]"}},
        BadPreset{
            "NegativeGreen", head() + "colour 100 0.5 -0.1 0\n", 8, {"the green -0.1 at 100 HU is outside [0, 1]"}},
        BadPreset{"OpacityGoingBack",
                  head() + "opacity 150 0\nopacity 100 0.5\n",
                  9,
                  {"opacity point at 100 HU does not come after the one at 150 HU on line 8"}},
        BadPreset{"ColourTwiceAtOneValue",
                  head() + "colour 150 0 0 0\n\ncolour 150 1 1 1\n",
                  10,
                  {"colour point at 150 HU does not come after the one at 150 HU on line 8"}},
        BadPreset{"DecimalComma", head() + "opacity 1,5 0\n", 8, {"'1,5' is not a finite number"}},
        BadPreset{"Hexadecimal", head() + "opacity 0x10 0\n", 8, {"'0x10' is not a finite number"}},
        BadPreset{"NotANumber", head() + "opacity nan 0\n", 8, {"'nan' is not a finite number"}},
        BadPreset{"Infinite", head() + "colour inf 0 0 0\n", 8, {"'inf' is not a finite number"}},
        BadPreset{
            "OpacityMissingAlpha", head() + "opacity 100\n", 8, {"opacity takes 2 numbers (value alpha)", "has 1"}},
        BadPreset{"ColourWithAlpha", head() + "colour 100 1 1 1 1\n", 8, {"colour takes 4 numbers", "has 5"}},
        BadPreset{"BeyondInt16", head() + "opacity 40000 0\n", 8, {"opacity point at 40000 HU lies outside"}},
        BadPreset{"EightBitPointAbove255",
                  head(3, "values u8") + "opacity 300 0.5\n",
                  8,
                  {"opacity point at value 300 lies outside the 8-bit values 0 to 255"}},
        BadPreset{"EightBitNegativeColour", head(3, "values u8") + "colour -5 0 0 0\n", 8, {"value -5"}},
        BadPreset{"UnknownValues", head(3, "values ct"), 3, {"the values are 'ct'"}},
        BadPreset{"UnknownMode", head(4, "mode dvr"), 4, {"the mode is 'dvr'"}},
        BadPreset{"ModeTwoWords", head(4, "mode composite mip"), 4, {"mode takes one word", "has 2"}},
        BadPreset{"BadName", head(1, "name CT_Angio"), 1, {"the name 'CT_Angio'"}},
        BadPreset{"EmptyTitle", head(2, "title   "), 2, {"the title ''"}},
        BadPreset{"NarrowWindow", head(6, "window 300 0.5"), 6, {"window (centre 300, width 0.5)", "at least 1 HU"}},
        BadPreset{"NarrowOpacityWindow", head(7, "opacity-window 250 0"), 7, {"opacity window", "width 0"}},
        BadPreset{"ShadingTwoNumbers", head(5, "shading 0.1 0.9"), 5, {"shading takes 4 numbers", "or off"}},
        BadPreset{"SpecularPowerZero", head(5, "shading 0.1 0.9 0.2 0"), 5, {"the specular power is 0"}},
        BadPreset{"NegativeAmbient", head(5, "shading -0.1 0.9 0.2 10"), 5, {"ambient -0.1"}},
        BadPreset{"GateBackwards", head() + "gate 80 20\n", 8, {"the shading gate runs from 80 to 20"}},
        BadPreset{"GateWithoutShading",
                  head(5, "shading off") + "gate 20 80\n",
                  8,
                  {"a gate needs shading; line 5 turns it off"}}),
    [](const auto& p) { return std::string(p.param.name); });

TEST(RenderPresetTest, ValidateRejectsWhatTheParserRejects) {
    RenderPreset p = curvePreset();
    ASSERT_TRUE(validateRenderPreset(p).ok());
    p.opacity[2].alpha = 1.5;
    const auto v = validateRenderPreset(p);
    ASSERT_FALSE(v.ok());
    EXPECT_EQ(v.error().message, "Preset 'test': the opacity 1.5 at 200 HU is outside [0, 1].");
    p = curvePreset();
    p.lighting->specularPower = 0.0;
    EXPECT_FALSE(validateRenderPreset(p).ok());
    p = curvePreset();
    p.name = "Test";
    EXPECT_FALSE(validateRenderPreset(p).ok());
    p = curvePreset();
    p.title = "A # B";
    EXPECT_FALSE(validateRenderPreset(p).ok()) << "'#' would start a comment in the file";
    p = curvePreset();
    p.values = ValueKind::Unsigned8;
    EXPECT_FALSE(validateRenderPreset(p).ok()) << "points at -500 HU are no 8-bit values";
}

// The built-in presets: each shows what its file says it shows, on the
// phantom's tissues where it is a CT preset.

const RenderPreset& builtIn(std::string_view name) {
    const RenderPreset* p = findPreset(name);
    if (!p) throw std::runtime_error("no built-in preset " + std::string(name));
    return *p;
}

TEST(RenderPresetTest, EveryBuiltInFileParsesAndIsNamedAfterItsPreset) {
    const auto presets = loadBuiltInPresets();
    ASSERT_TRUE(presets.ok()) << presets.error().message;
    EXPECT_EQ(presets->size(), embeddedPresetSources().size());
    EXPECT_EQ(builtInPresets().size(), presets->size()) << "the viewer's list left none out";
    std::set<std::string> names;
    for (const auto& p : *presets) names.insert(p.name);
    for (const char* required : {"ct-angio", "ct-bone", "ct-skin", "mip", "angio-8bit"}) {
        EXPECT_EQ(names.count(required), 1u) << required;
    }
}

TEST(RenderPresetTest, TheEmbeddedTextsAreThePresetFilesOfTheRepository) {
    std::map<std::string, std::string> files;
    for (const auto& entry : std::filesystem::directory_iterator(VOLFOCUS_SOURCE_DIR "/src/core/presets")) {
        const auto text = readFile(entry.path(), 1u << 20);
        ASSERT_TRUE(text.ok()) << text.error().message;
        files[entry.path().filename().string()] = *text;
    }
    std::map<std::string, std::string> embedded;
    for (const auto& source : embeddedPresetSources()) embedded[std::string(source.fileName)] = source.text;
    EXPECT_EQ(embedded, files);
}

TEST(RenderPresetTest, BuiltInPresetsAreValidAndFoundByName) {
    for (const auto& p : builtInPresets()) {
        EXPECT_TRUE(validateRenderPreset(p).ok()) << p.name << ": " << validateRenderPreset(p).error().message;
        EXPECT_EQ(findPreset(p.name), &p);
        EXPECT_FALSE(p.title.empty());
    }
    EXPECT_EQ(findPreset("as-is"), nullptr) << "unshaded rendering is a switch, not a preset";
    EXPECT_EQ(findPreset(""), nullptr);
}

TEST(RenderPresetTest, CtAngioShowsThePhantomsVesselsAndAneurysmOverDimBone) {
    const RenderPreset& p = builtIn("ct-angio");
    EXPECT_EQ(p.values, ValueKind::Hounsfield);
    EXPECT_EQ(p.mode, CompositeMode::Composite);
    EXPECT_TRUE(p.lighting.has_value());
    using H = CtaPhantomHu;
    // The phantom's vessels lie at 380-420 HU; its noise is 8 HU.
    for (double hu : {H::aneurysm, 400.0, 420.0}) {
        const glm::dvec4 c = classify(p, p.window, hu);
        EXPECT_GE(c.a, 0.7) << hu;
        EXPECT_GT(c.r, 2.0 * c.g) << "red to orange at " << hu;
        EXPECT_GT(c.g, c.b) << hu;
    }
    const double vesselAlpha = classify(p, p.window, H::aneurysm).a;
    for (double hu : {H::diploe, H::skullBase, H::corticalBone}) {
        const glm::dvec4 c = classify(p, p.window, hu);
        EXPECT_LT(c.a, vesselAlpha / 8.0) << "bone at " << hu << " is fainter than the vessels";
        EXPECT_LT(std::max({c.r, c.g, c.b}), 0.85) << "dim at " << hu;
        EXPECT_LT(c.r - c.b, 0.2) << "ivory, not red, at " << hu;
    }
    for (double hu : {H::air, H::sinusAir, H::brain, H::softTissue, H::softTissue + 4 * 8.0}) {
        EXPECT_EQ(classify(p, p.window, hu).a, 0.0) << hu;
    }
}

// Opacity is per opacityUnitMm, the smallest voxel spacing: 230/512 mm on
// the full phantom. Its skull is 2 mm of cortical bone, 3 mm of diploe and
// 2 mm of cortical bone (CtaPhantom.cpp).
TEST(RenderPresetTest, CtAngioLetsAVesselBehindThePhantomsSkullShowThrough) {
    const RenderPreset& p = builtIn("ct-angio");
    const double unitMm = 230.0 / 512.0;
    const auto transmittance = [&](double hu, double mm) {
        return std::pow(1.0 - classify(p, p.window, hu).a, mm / unitMm);
    };
    using H = CtaPhantomHu;
    const double skull = transmittance(H::corticalBone, 4.0) * transmittance(H::diploe, 3.0);
    EXPECT_GT(skull, 1.0 / 3.0);
    EXPECT_LT(skull, 0.9) << "the skull is still there";
    EXPECT_LT(transmittance(H::aneurysm, 1.0), 0.1) << "1 mm of contrast is a surface";
}

TEST(RenderPresetTest, CtBoneIsOpaqueBoneOverClearSoftTissue) {
    const RenderPreset& p = builtIn("ct-bone");
    using H = CtaPhantomHu;
    EXPECT_GE(classify(p, p.window, H::diploe).a, 0.8);
    EXPECT_GE(classify(p, p.window, H::corticalBone).a, 0.8);
    EXPECT_LT(classify(p, p.window, H::aneurysm).a, 0.5);
    EXPECT_EQ(classify(p, p.window, H::softTissue).a, 0.0);
    const glm::dvec4 bone = classify(p, p.window, H::corticalBone);
    EXPECT_GT(bone.b, 0.8) << "bone is light";
}

TEST(RenderPresetTest, CtSkinShowsTheAirToSkinEdgeInSkinColour) {
    const RenderPreset& p = builtIn("ct-skin");
    EXPECT_EQ(classify(p, p.window, -1000.0).a, 0.0);
    EXPECT_EQ(classify(p, p.window, CtaPhantomHu::sinusAir).a, 0.0);
    for (double hu : {-400.0, -300.0, -200.0, CtaPhantomHu::softTissue}) {
        const glm::dvec4 c = classify(p, p.window, hu);
        EXPECT_GT(c.a, 0.1) << hu;
        EXPECT_LE(c.a, 0.4) << "low-ish at " << hu;
        EXPECT_GT(c.r, c.g) << hu;
        EXPECT_GT(c.g, c.b) << hu;
        EXPECT_GT(c.b, 0.4) << "skin, not red, at " << hu;
    }
}

TEST(RenderPresetTest, EveryBuiltInPresetFormatsAndParsesBack) {
    for (const auto& p : builtInPresets()) {
        const std::string text = formatRenderPreset(p);
        const auto back = parseRenderPreset(text, "formatted.preset");
        ASSERT_TRUE(back.ok()) << back.error().message << "\n" << text;
        EXPECT_EQ(*back, p) << text;
    }
}

TEST(RenderPresetTest, MipIsAnUnshadedGreyWindow) {
    const RenderPreset& p = builtIn("mip");
    EXPECT_EQ(p.mode, CompositeMode::Mip);
    EXPECT_FALSE(p.lighting.has_value());
    EXPECT_TRUE(p.colour.empty());
    const double vessel = classify(p, p.window, CtaPhantomHu::aneurysm).r;
    EXPECT_GT(vessel, 0.5);
    EXPECT_LT(vessel, 0.9);
    EXPECT_EQ(classify(p, p.window, CtaPhantomHu::corticalBone).r, 1.0);
    EXPECT_LT(classify(p, p.window, CtaPhantomHu::brain).r, 0.25);
}

TEST(RenderPresetTest, Angio8BitHidesTheBackgroundAndShowsBrightVessels) {
    const RenderPreset& p = builtIn("angio-8bit");
    EXPECT_EQ(p.values, ValueKind::Unsigned8);
    for (double v = 0.0; v <= 60.0; v += 1.0) EXPECT_EQ(classify(p, p.window, v).a, 0.0) << v;
    for (double v : {160.0, 200.0, 255.0}) {
        const glm::dvec4 c = classify(p, p.window, v);
        EXPECT_GE(c.a, 0.8) << v;
        EXPECT_GT(c.r, 0.9) << v;
    }
    // The slices' grey spans exactly the 8-bit range.
    EXPECT_EQ(rampValue(p.window.colour, 0.0), 0.0);
    EXPECT_EQ(rampValue(p.window.colour, 255.0), 1.0);
}

struct DefaultCase {
    const char* name;
    const char* modality;
    double min;
    double max;
    const char* preset;
};

class RenderPresetDefaultTest : public ::testing::TestWithParam<DefaultCase> {};

TEST_P(RenderPresetDefaultTest, FollowsTheModalityAndTheValueRange) {
    const auto& c = GetParam();
    EXPECT_EQ(defaultPreset(c.modality, c.min, c.max).name, c.preset);
}

INSTANTIATE_TEST_SUITE_P(RenderPresetSeries, RenderPresetDefaultTest,
                         ::testing::Values(DefaultCase{"CtAngiography", "CT", -1024.0, 3071.0, "ct-angio"},
                                           DefaultCase{"CtInLowerCase", "ct", -1000.0, 2000.0, "ct-angio"},
                                           DefaultCase{"CtWithPaddingValue", "CT", -3024.0, 2500.0, "ct-angio"},
                                           DefaultCase{"SixteenBitVolInHu", "", -1000.0, 1800.0, "ct-angio"},
                                           DefaultCase{"EightBitVol", "", 0.0, 255.0, "angio-8bit"},
                                           DefaultCase{"EightBitNarrowRange", "", 12.0, 200.0, "angio-8bit"},
                                           DefaultCase{"RotationalAngiogram", "XA", 0.0, 255.0, "angio-8bit"},
                                           DefaultCase{"MrAngiography", "MR", 0.0, 1400.0, "mip"},
                                           DefaultCase{"MrWithNegativeValues", "MR", -500.0, 1000.0, "mip"},
                                           DefaultCase{"CtValuesNotInHu", "CT", 0.0, 4095.0, "mip"},
                                           DefaultCase{"NoModalityNoAir", "", -100.0, 1500.0, "mip"},
                                           DefaultCase{"JustAboveEightBits", "", 0.0, 256.0, "mip"},
                                           DefaultCase{"UnknownModality", "PT", -1000.0, 3000.0, "mip"}),
                         [](const auto& p) { return std::string(p.param.name); });
}  // namespace
}  // namespace volfocus
