#include "io/SnapshotFile.h"

#include "TempDir.h"

#include <gtest/gtest.h>

#include <functional>

namespace volfocus::io {
namespace {

bool mentions(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// A snapshot as the thesis' VolFocus wrote one (listing B.3).
constexpr const char* kThesisSnapshot = "SNAPSHOT\n"
                                        "volume = datasets/aneurysm/img_000.dcm\n"
                                        "multi = 4\n"
                                        "focus = 1\n"
                                        "rendering = 1\n"
                                        "distmode = 2\n"
                                        "roi = 100 140 90 130 40 60\n"
                                        "mag = 3\n"
                                        "axis = 1\n"
                                        "planes = 50 120 110\n"
                                        "background = 0.1 0.2 0.3\n"
                                        "thickness = 0.7\n"
                                        "orthocolour = 1\n"
                                        "highlighting = 2\n"
                                        "attenuation = 3\n"
                                        "attendist = 4\n"
                                        "viewatten = 8\n"
                                        "ramps = 100 300 150 250\n"
                                        "colourmap maps/vessels.lut\n";

TEST(SnapshotFileTest, ReadsTheThesisListingOntoTheFrameworkParameters) {
    auto read = parseSnapshot(kThesisSnapshot, "case.sna");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_TRUE(read->warnings.empty()) << read->warnings.front();
    const Snapshot& s = read->snapshot;
    EXPECT_EQ(s.volumeFile, "datasets/aneurysm/img_000.dcm");
    EXPECT_EQ(s.layout, ViewLayout::Volume);
    EXPECT_TRUE(s.effectsEnabled);
    EXPECT_EQ(s.rendering, RenderMode::Composite);
    EXPECT_EQ(s.effects.mapping.kind, MappingKind::VolumeLens);
    EXPECT_EQ(s.roi, (std::array<int, 6>{100, 140, 90, 130, 40, 60}));
    EXPECT_DOUBLE_EQ(s.effects.mapping.magnification, 3.0);
    EXPECT_TRUE(s.showAxes);
    EXPECT_EQ(s.planes, glm::ivec3(50, 120, 110));
    EXPECT_EQ(s.background, glm::dvec3(0.1, 0.2, 0.3));
    EXPECT_DOUBLE_EQ(s.sliceThicknessMm, 0.7);
    EXPECT_TRUE(s.colourInSliceViews);
    EXPECT_TRUE(s.effects.highlight.enabled);
    EXPECT_EQ(s.effects.highlight.function, EffectFunction::Quadratic);
    EXPECT_EQ(s.effects.attenuation.mode, AttenuationMode::Viewpoint);
    EXPECT_EQ(s.effects.attenuation.function, EffectFunction::Cubic);
    EXPECT_DOUBLE_EQ(s.effects.attenuation.viewpointPower, 8.0);
    EXPECT_DOUBLE_EQ(s.effects.attenuation.regionFraction, 0.4);
    EXPECT_DOUBLE_EQ(s.transfer.colour.centre, 200.0);
    EXPECT_DOUBLE_EQ(s.transfer.colour.width, 200.0);
    EXPECT_DOUBLE_EQ(s.transfer.opacity.centre, 200.0);
    EXPECT_DOUBLE_EQ(s.transfer.opacity.width, 100.0);
    EXPECT_EQ(s.colourMapFile, "maps/vessels.lut");
    EXPECT_TRUE(validateMappingParams(s.effects.mapping).ok());
    EXPECT_TRUE(validateAttenuationParams(s.effects.attenuation).ok());
    EXPECT_TRUE(validateTransferFunction(s.transfer).ok());
}

TEST(SnapshotFileTest, KeysAreReadWithOrWithoutEqualsAndAColourMapNameMayHoldOne) {
    auto read = parseSnapshot("SNAPSHOT\nmag 2\nthickness=0.5\ncolourmap = maps/a=b.lut\n", "keys.sna");
    ASSERT_TRUE(read.ok()) << read.error().message;
    EXPECT_TRUE(read->warnings.empty()) << read->warnings.front();
    EXPECT_DOUBLE_EQ(read->snapshot.effects.mapping.magnification, 2.0);
    EXPECT_DOUBLE_EQ(read->snapshot.sliceThicknessMm, 0.5);
    EXPECT_EQ(read->snapshot.colourMapFile, "maps/a=b.lut");
}

TEST(SnapshotFileTest, TheThesisEffectLevelsBecomeTheFrameworksParameters) {
    // Attenuation without a viewpoint power is the distance attenuation
    // (eq. 5.1-5.2); the fisheye's distortion follows its magnification
    // (5.3.1.2: m = d + 1).
    auto distance = parseSnapshot("SNAPSHOT\ndistmode = 1\nmag = 4\nattenuation = 1\nattendist = 9\n", "a.sna");
    ASSERT_TRUE(distance.ok());
    const Snapshot& d = distance->snapshot;
    EXPECT_EQ(d.effects.attenuation.mode, AttenuationMode::Distance);
    EXPECT_EQ(d.effects.attenuation.function, EffectFunction::Linear);
    EXPECT_DOUBLE_EQ(d.effects.attenuation.regionFraction, 0.9);
    EXPECT_FALSE(d.effects.highlight.enabled);
    EXPECT_EQ(d.effects.mapping.kind, MappingKind::Fisheye);
    EXPECT_DOUBLE_EQ(d.effects.mapping.distortion, 3.0);

    auto off = parseSnapshot("SNAPSHOT\nattenuation = 0\nviewatten = 8\nhighlighting = 3\n", "b.sna");
    ASSERT_TRUE(off.ok());
    EXPECT_EQ(off->snapshot.effects.attenuation.mode, AttenuationMode::Off);
    EXPECT_DOUBLE_EQ(off->snapshot.effects.attenuation.viewpointPower, 8.0);
    EXPECT_EQ(off->snapshot.effects.highlight.function, EffectFunction::Cubic);
}

TEST(SnapshotFileTest, WritesWhatItReadsAndReadsWhatItWrites) {
    testing::TempDir dir;
    auto first = parseSnapshot(kThesisSnapshot, "a");
    ASSERT_TRUE(first.ok());
    ASSERT_TRUE(writeSnapshotFile(dir / "saved.sna", first->snapshot).ok());
    auto again = readSnapshotFile(dir / "saved.sna");
    ASSERT_TRUE(again.ok()) << again.error().message;
    EXPECT_TRUE(again->warnings.empty());
    EXPECT_EQ(formatSnapshot(again->snapshot), formatSnapshot(first->snapshot));
    EXPECT_EQ(again->snapshot.roi, first->snapshot.roi);
    EXPECT_EQ(again->snapshot.effects.attenuation.mode, AttenuationMode::Viewpoint);

    // Fisheye keeps its distortion through the file's single "mag".
    Snapshot fisheye = first->snapshot;
    fisheye.effects.mapping.kind = MappingKind::Fisheye;
    fisheye.effects.mapping.distortion = 4.5;
    auto back = parseSnapshot(formatSnapshot(fisheye), "f");
    ASSERT_TRUE(back.ok());
    EXPECT_EQ(back->snapshot.effects.mapping.kind, MappingKind::Fisheye);
    EXPECT_DOUBLE_EQ(back->snapshot.effects.mapping.distortion, 4.5);
}

TEST(SnapshotFileTest, UnknownKeysAndBadValuesAreReportedNotFatal) {
    struct Row {
        const char* line;
        const char* warning;
        std::function<bool(const Snapshot&)> holds;
    };
    const Row rows[] = {
        {"zoom = 2", "the key 'zoom' is not part of a snapshot", [](const Snapshot&) { return true; }},
        {"multi = 7", "clamped to 4", [](const Snapshot& s) { return s.layout == ViewLayout::Volume; }},
        {"mag = 0.5", "clamped to 1", [](const Snapshot& s) { return s.effects.mapping.magnification == 1.0; }},
        {"mag = huge", "'mag' needs 1 number",
         [](const Snapshot& s) { return s.effects.mapping.magnification == 2.5; }},
        {"attendist = 12", "clamped to 9",
         [](const Snapshot& s) { return s.effects.attenuation.regionFraction == 0.9; }},
        {"viewatten = 100", "clamped to 64",
         [](const Snapshot& s) { return s.effects.attenuation.viewpointPower == 64.0; }},
        {"distmode = -1", "clamped to 0",
         [](const Snapshot& s) { return s.effects.mapping.kind == MappingKind::Bifocal; }},
        {"roi = 10 5 0 4 0 4", "swapped", [](const Snapshot& s) { return s.roi[0] == 5 && s.roi[1] == 10; }},
        {"ramps = 300 100 0 50", "swapped",
         [](const Snapshot& s) { return s.transfer.colour.centre == 200.0 && s.transfer.colour.width == 200.0; }},
        {"background = 255 128 0", "",
         [](const Snapshot& s) { return s.background.x == 1.0 && s.background.z == 0.0; }},
        {"focus = 0.5", "not a whole number", [](const Snapshot&) { return true; }},
        {"planes = 1 2", "'planes' needs 3 numbers", [](const Snapshot& s) { return s.planes == glm::ivec3(0); }},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.line);
        auto read = parseSnapshot(std::string("SNAPSHOT\nvolume = v.vol\n") + row.line + "\n", "s.sna");
        ASSERT_TRUE(read.ok()) << read.error().message;
        if (*row.warning) {
            ASSERT_EQ(read->warnings.size(), 1u);
            EXPECT_TRUE(mentions(read->warnings[0], "s.sna line 3")) << read->warnings[0];
            EXPECT_TRUE(mentions(read->warnings[0], row.warning)) << read->warnings[0];
        } else {
            EXPECT_TRUE(read->warnings.empty());
        }
        EXPECT_TRUE(row.holds(read->snapshot));
        EXPECT_EQ(read->snapshot.volumeFile, "v.vol");
        EXPECT_TRUE(validateMappingParams(read->snapshot.effects.mapping).ok());
        EXPECT_TRUE(validateAttenuationParams(read->snapshot.effects.attenuation).ok());
        EXPECT_TRUE(validateTransferFunction(read->snapshot.transfer).ok());
    }
}

TEST(SnapshotFileTest, AFileThatIsNotASnapshotIsRefused) {
    auto lut = parseSnapshot("256\n0 0 0 0\n", "map.lut");
    ASSERT_FALSE(lut.ok());
    EXPECT_TRUE(mentions(lut.error().message, "map.lut is not a VolFocus snapshot"));
    auto empty = parseSnapshot("", "empty.sna");
    ASSERT_FALSE(empty.ok());
    EXPECT_TRUE(mentions(empty.error().message, "empty.sna is empty"));
    auto missing = readSnapshotFile("/nonexistent/x.sna");
    ASSERT_FALSE(missing.ok());
    EXPECT_TRUE(mentions(missing.error().message, "x.sna"));
}

TEST(SnapshotFileTest, RoiAndFocusRegionConvertBothWaysOnAnisotropicVoxels) {
    const VolumeGeometry g = makeAxisAlignedGeometry({512, 512, 183}, {0.45, 0.45, 0.7});
    const std::array<int, 6> roi{100, 140, 90, 130, 40, 60};
    const FocusRegion f = focusFromRoi(roi, g);
    EXPECT_NEAR(f.centreMm.x, 120.5 * 0.45, 1e-9);  // voxels 100..140, faces 100 to 141
    EXPECT_NEAR(f.halfSizeMm.x, 20.5 * 0.45, 1e-9);
    EXPECT_NEAR(f.halfSizeMm.z, 10.5 * 0.7, 1e-9);
    EXPECT_EQ(roiFromFocus(f, g), roi);
    EXPECT_TRUE(normalizeFocus(f, g).ok());
    // Limits beyond the volume are clipped to it.
    const FocusRegion clipped = focusFromRoi({0, 9000, 0, 10, 0, 10}, g);
    EXPECT_NEAR(clipped.centreMm.x + clipped.halfSizeMm.x, 512 * 0.45, 1e-9);
}

}  // namespace
}  // namespace volfocus::io
