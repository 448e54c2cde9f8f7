#include "core/ReferenceRenderer.h"
#include "UniformVolume.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

using test::transferWithOpacity;
using test::uniformVolume;

VolumeRenderParams orthographicFront(const Volume& v, double opacity) {
    VolumeRenderParams p;
    p.camera = frameVolume(v.geometry(), Projection::Orthographic);
    p.transfer = transferWithOpacity(opacity);
    return p;
}

TEST(ReferenceRendererTest, TrilinearSamplingHitsVoxelCentresAndClampsAtTheEdges) {
    auto v = Volume::create(makeAxisAlignedGeometry({2, 1, 1}, glm::dvec3(1.0)), {100, 300});
    ASSERT_TRUE(v.ok());
    EXPECT_DOUBLE_EQ(sampleTrilinear(*v, {0.25, 0.5, 0.5}), 100.0);
    EXPECT_DOUBLE_EQ(sampleTrilinear(*v, {0.75, 0.5, 0.5}), 300.0);
    EXPECT_DOUBLE_EQ(sampleTrilinear(*v, {0.5, 0.5, 0.5}), 200.0);
    EXPECT_DOUBLE_EQ(sampleTrilinear(*v, {0.0, 0.0, 1.0}), 100.0);
    EXPECT_DOUBLE_EQ(sampleTrilinear(*v, {1.0, 0.5, 0.5}), 300.0);
}

TEST(ReferenceRendererTest, RaysAreClippedToTheBoxFromTheirOriginOn) {
    const CropBox box{glm::dvec3(0.25), glm::dvec3(0.75)};
    const auto through = clipRayToBox({0.5, 0.5, -1.0}, {0.0, 0.0, 2.0}, box);
    ASSERT_TRUE(through.has_value());
    EXPECT_DOUBLE_EQ(through->enter, 0.625);
    EXPECT_DOUBLE_EQ(through->exit, 0.875);
    // From inside the box the ray starts at its origin, not behind it.
    const auto inside = clipRayToBox(glm::dvec3(0.5), {1.0, 0.0, 0.0}, box);
    ASSERT_TRUE(inside.has_value());
    EXPECT_DOUBLE_EQ(inside->enter, 0.0);
    EXPECT_DOUBLE_EQ(inside->exit, 0.25);
    EXPECT_FALSE(clipRayToBox({0.5, 0.5, -1.0}, {0.0, 0.0, -1.0}, box)) << "the box is behind the ray";
    EXPECT_FALSE(clipRayToBox({0.1, 0.5, -1.0}, {0.0, 0.0, 1.0}, box)) << "parallel to a face, outside it";
    EXPECT_FALSE(clipRayToBox({0.5, -0.25, -0.75}, {0.0, 1.0, 1.0}, box)) << "touching an edge is no crossing";
}

TEST(ReferenceRendererTest, StretchedFullStepsAreCutIntoPowerOfTwoSegments) {
    EXPECT_EQ(adaptiveSegmentUnits(0.25), kAdaptiveSubdivision) << "magnified focus keeps the full step";
    EXPECT_EQ(adaptiveSegmentUnits(1.0), kAdaptiveSubdivision);
    EXPECT_EQ(adaptiveSegmentUnits(1.005), kAdaptiveSubdivision) << "rounding must not halve an unmapped step";
    EXPECT_EQ(adaptiveSegmentUnits(1.5), kAdaptiveSubdivision / 2);
    EXPECT_EQ(adaptiveSegmentUnits(2.0), kAdaptiveSubdivision / 2);
    EXPECT_EQ(adaptiveSegmentUnits(3.0), kAdaptiveSubdivision / 4);
    EXPECT_EQ(adaptiveSegmentUnits(10.0), 1) << "kMinContextScale's stretch of 10: step / 16";
    EXPECT_EQ(adaptiveSegmentUnits(1000.0), 1);
}

TEST(ReferenceRendererTest, OpacityFollowsTheLengthThroughTheTissueForAnyStep) {
    // Eq. 2.3 with opacity correction: a ray through L voxels of opacity a
    // per voxel ends with 1 - (1 - a)^L, whatever the step.
    const Volume v = uniformVolume({16, 20, 16}, 300);
    const VolumeRenderParams p = orthographicFront(v, 0.05);
    for (const double step : {0.5, 0.25, 0.1}) {
        auto image = renderReferenceVolume(v, p, 8, 8, {step});
        ASSERT_TRUE(image.ok()) << image.error().message;
        EXPECT_NEAR(image->at(4, 4).a, 1.0 - std::pow(0.95, 20.0), 1e-9) << "step " << step;
        EXPECT_NEAR(image->at(4, 4).r, image->at(4, 4).a * rampValue(p.transfer.colour, 300.0), 1e-9);
    }
}

TEST(ReferenceRendererTest, OpacityIsPerSmallestVoxelSpacing) {
    const Volume v = uniformVolume({16, 10, 16}, 300, {0.5, 2.0, 0.5});
    auto image = renderReferenceVolume(v, orthographicFront(v, 0.05), 8, 8, {0.25});
    ASSERT_TRUE(image.ok());
    // 10 voxels of 2 mm are 40 units of 0.5 mm.
    EXPECT_NEAR(image->at(4, 4).a, 1.0 - std::pow(0.95, 40.0), 1e-9);
}

TEST(ReferenceRendererTest, MagnificationDoesNotThickenTissue) {
    const Volume v = uniformVolume({24, 24, 24}, 300);
    VolumeRenderParams plain = orthographicFront(v, 0.05);
    VolumeRenderParams magnified = plain;
    FocusContextParams fp;
    fp.mapping.kind = MappingKind::Bifocal;
    fp.mapping.magnification = 4.0;
    NormalizedFocus focus;
    for (auto& a : focus.axis) a = {0.5, 0.1};
    auto context = makeFocusContext(fp, focus, {0.0, -1.0, 0.0});
    ASSERT_TRUE(context.ok()) << context.error().message;
    magnified.effects = *context;
    auto a = renderReferenceVolume(v, plain, 12, 12, {0.25});
    auto b = renderReferenceVolume(v, magnified, 12, 12, {0.25});
    ASSERT_TRUE(a.ok() && b.ok());
    for (int y = 0; y < 12; ++y) {
        for (int x = 0; x < 12; ++x) EXPECT_NEAR(a->at(x, y).a, b->at(x, y).a, 1e-6) << x << ", " << y;
    }
}

TEST(ReferenceRendererTest, MipShowsTheBrightestSampleAndMissesAreTransparent) {
    std::vector<int16_t> voxels(8 * 8 * 8, -1000);
    voxels[4 + 8 * (4 + 8 * 4)] = 1000;
    auto v = Volume::create(makeAxisAlignedGeometry({8, 8, 8}, glm::dvec3(1.0)), std::move(voxels));
    ASSERT_TRUE(v.ok());
    VolumeRenderParams p;
    p.camera = frameVolume(v->geometry(), Projection::Orthographic);
    p.camera.viewHeightMm = 8.0;  // one pixel per voxel
    p.transfer.colour = {0.0, 2000.0};
    p.raycast.mode = CompositeMode::Mip;
    auto image = renderReferenceVolume(*v, p, 8, 8, {0.125});
    ASSERT_TRUE(image.ok());
    // Voxel (4, *, 4) lies right of the centre and above it: column 4, row 3.
    // Samples sit at segment midpoints, at most 1/16 voxel from its centre.
    EXPECT_GE(image->at(4, 3).r, rampValue(p.transfer.colour, 1000.0 - 2000.0 / 16.0) - 1e-9);
    EXPECT_LT(image->at(3, 3).r, 0.6);
    EXPECT_NEAR(image->at(0, 0).r, rampValue(p.transfer.colour, -1000.0), 1e-9);
    p.camera = zoom(p.camera, 0.1);
    auto wide = renderReferenceVolume(*v, p, 8, 8, {0.5});
    ASSERT_TRUE(wide.ok());
    EXPECT_EQ(wide->at(0, 0).a, 0.0) << "a ray that misses the volume stays transparent";
}

TEST(ReferenceRendererTest, CropBoxRemovesWhatLiesOutsideIt) {
    const Volume v = uniformVolume({16, 16, 16}, 300);
    VolumeRenderParams p = orthographicFront(v, 0.05);
    p.raycast.crop.max.y = 0.5;
    auto image = renderReferenceVolume(v, p, 8, 8, {0.25});
    ASSERT_TRUE(image.ok());
    EXPECT_NEAR(image->at(4, 4).a, 1.0 - std::pow(0.95, 8.0), 1e-9);
    p.raycast.crop.min.x = 0.9;
    p.raycast.crop.max.x = 0.8;
    auto bad = renderReferenceVolume(v, p, 8, 8);
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("crop box"), std::string::npos);
}

TEST(ReferenceRendererTest, SlicesShowTheWindowedValueAndBlackOutsideTheVolume) {
    const Volume v = uniformVolume({10, 10, 10}, 300);
    SliceRenderParams p;
    p.view = frameSlice(v.geometry(), SliceOrientation::Axial, volumeCentreLps(v.geometry()));
    p.view.viewHeightMm = 20.0;
    p.transfer.colour = {300.0, 201.0};
    auto image = renderReferenceSlice(v, p, 20, 20);
    ASSERT_TRUE(image.ok());
    EXPECT_NEAR(image->at(10, 10).r, rampValue(p.transfer.colour, 300.0), 1e-12);
    EXPECT_EQ(image->at(0, 0).r, 0.0);
    EXPECT_EQ(image->at(0, 0).a, 1.0);
}

TEST(ReferenceRendererTest, ImageErrorsAreInFullScaleUnits) {
    RgbaImage a{2, 1, {glm::dvec4(0.0), glm::dvec4(0.0)}};
    RgbaImage b = a;
    auto same = compareImages(a, b);
    ASSERT_TRUE(same.ok());
    EXPECT_EQ(same->rmse, 0.0);
    EXPECT_TRUE(std::isinf(same->psnr));
    b.at(1, 0) = glm::dvec4(0.1, 0.0, 0.0, 1.0);  // shown as 26/255
    auto diff = compareImages(a, b);
    ASSERT_TRUE(diff.ok());
    EXPECT_NEAR(diff->maxAbs, 26.0 / 255.0, 1e-12);
    EXPECT_NEAR(diff->rmse, std::sqrt((26.0 / 255.0) * (26.0 / 255.0) / 6.0), 1e-12);
    EXPECT_EQ(diff->worstPixel, glm::ivec2(1, 0));
    RgbaImage c{1, 1, {glm::dvec4(0.0)}};
    EXPECT_FALSE(compareImages(a, c).ok());
}

}  // namespace
}  // namespace volfocus
