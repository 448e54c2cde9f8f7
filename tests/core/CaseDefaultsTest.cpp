// A case's defaults (core/CaseDefaults.h): the preset it starts with and the
// camera framed on its body, for the kinds of case the kiosk and
// volfocus-render open.
#include "core/CaseDefaults.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <utility>

namespace volfocus {
namespace {

// The small phantom's grid: 230 x 230 x 128 mm.
VolumeGeometry headGeometry() {
    return makeAxisAlignedGeometry({128, 128, 96}, {230.0 / 128, 230.0 / 128, 128.0 / 96},
                                   glm::dvec3(-115.0, -115.0, -64.0));
}

const VoxelBox kHead{glm::ivec3(20, 16, 10), glm::ivec3(107, 100, 90)};
constexpr HuRange kCtValues{-1024, 3071};
constexpr double kInfinity = std::numeric_limits<double>::infinity();

struct DefaultsCase {
    const char* name;
    const char* modality;
    HuRange values;
    const char* storedPreset;  // the importer's choice, "" for none
    std::optional<VoxelBox> body;
    const char* preset;  // the one it starts with
};

const DefaultsCase kCases[] = {
    {"CtAngiographyWithABody", "CT", kCtValues, "", kHead, "ct-angio"},
    {"CtWithoutABody", "CT", kCtValues, "", std::nullopt, "ct-angio"},
    {"CtStoredBonePresetKept", "CT", kCtValues, "ct-bone", kHead, "ct-bone"},
    {"StoredPresetNotBuiltIn", "CT", kCtValues, "no-such-preset", kHead, "ct-angio"},
    {"CtValuesNotInHu", "CT", {0, 4095}, "", kHead, "mip"},
    {"MrAngiography", "MR", {0, 1400}, "", std::nullopt, "mip"},
    {"MrStoredPresetKept", "MR", {0, 1400}, "angio-8bit", std::nullopt, "angio-8bit"},
    {"EightBitVolumeWithoutModality", "", {0, 255}, "", std::nullopt, "angio-8bit"},
};

// gtest names a failing case by this rather than by its bytes.
void PrintTo(const DefaultsCase& c, std::ostream* out) { *out << c.name; }

class CaseDefaultsTest : public ::testing::TestWithParam<DefaultsCase> {};

// The largest distance of the box's corners from the picture's middle, in
// halves of its width or height: 1 is the edge.
double extentOnScreen(const Camera& camera, const VolumeGeometry& g, const VoxelBox& box, int width, int height) {
    double most = 0.0;
    for (const glm::dvec3& corner : voxelBoxCornersLps(g, box.first, box.second)) {
        const auto pixel = projectToScreen(camera, width, height, corner);
        if (!pixel) return kInfinity;
        most = std::max({most, std::abs(pixel->x / (0.5 * width) - 1.0), std::abs(pixel->y / (0.5 * height) - 1.0)});
    }
    return most;
}

TEST_P(CaseDefaultsTest, ThePresetFollowsTheStoredOneElseModalityAndValues) {
    const DefaultsCase& c = GetParam();
    EXPECT_EQ(startingPreset(c.storedPreset, c.modality, c.values).name, c.preset);
}

TEST_P(CaseDefaultsTest, TheBodyElseTheVolumeFillsThePaneUpToTheMargin) {
    const DefaultsCase& c = GetParam();
    const VolumeGeometry g = headGeometry();
    const VoxelBox framed = c.body.value_or(VoxelBox{glm::ivec3(0), g.dimensions - 1});
    for (const Projection projection : {Projection::Perspective, Projection::Orthographic}) {
        for (const auto& [width, height] : {std::pair{1500, 1000}, std::pair{600, 1000}}) {
            const Framing framing{projection, static_cast<double>(width) / height, 0.1};
            const Camera camera = framedCamera(g, c.body, framing);
            EXPECT_EQ(camera.projection, projection);
            // The margin is a tenth of the pane on each side: the edge at 0.8.
            EXPECT_NEAR(extentOnScreen(camera, g, framed, width, height), 0.8, 2e-3)
                << toString(projection) << " " << width << "x" << height;
        }
    }
}

INSTANTIATE_TEST_SUITE_P(CaseSeries, CaseDefaultsTest, ::testing::ValuesIn(kCases),
                         [](const auto& test) { return std::string(test.param.name); });

TEST(CaseDefaultsTest, NoPaneGivesTheVolumesOwnFraming) {
    const VolumeGeometry g = headGeometry();
    for (const double aspect : {0.0, -1.0, kInfinity, std::numeric_limits<double>::quiet_NaN()}) {
        const Camera camera = framedCamera(g, kHead, {Projection::Perspective, aspect, 0.1});
        EXPECT_EQ(camera.viewHeightMm, frameVolume(g, Projection::Perspective).viewHeightMm) << aspect;
    }
}

TEST(CaseDefaultsTest, TheBodyBoxIsTheMasksWhereItFoundABody) {
    EXPECT_FALSE(bodyBox(std::nullopt).has_value());
    BodyMask mask;
    mask.boundsMin = kHead.first;
    mask.boundsMax = kHead.second;
    EXPECT_FALSE(bodyBox(mask).has_value()) << "no body found";
    mask.bodyFound = true;
    EXPECT_EQ(bodyBox(mask), kHead);
}

}  // namespace
}  // namespace volfocus
