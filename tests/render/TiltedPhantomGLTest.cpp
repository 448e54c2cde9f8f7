// The real CT of ../shared/data/dicom/phantom-tilt (gantry tilt, resampled
// by the importer onto a regular grid), through DCMTK, rendered by the GPU
// and by the CPU reference with the same samples.
#include "RenderTestSupport.h"

#include "core/SceneSetup.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <iostream>
#include <memory>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

TEST(TiltedPhantomGLTest, VolumeViewMatchesTheReference) {
    const Volume& v = tiltedPhantom();
    VolumeRenderParams params;
    params.camera = orbit(frameVolume(v.geometry(), Projection::Perspective), {0.0, 0.0, 1.0}, 0.6);
    params.transfer = {{300.0, 1200.0}, {500.0, 600.0}};  // a bone window
    params.raycast.stepVoxels = 1.0;
    constexpr int w = 64, h = 48;
    auto gpu = GpuVolume::create(glContext().info(), v);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(w, h);
    ASSERT_TRUE(renderer.ok() && target.ok());
    ASSERT_TRUE(renderer->render(*gpu, params, *target).ok());
    auto image = target->read();
    ASSERT_TRUE(image.ok());
    auto reference = renderReferenceVolume(v, params, w, h, sameSamples(params));
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    writeImage("tilt-volume", *image);
    // The head must be there: a tenth of the picture or more is not black.
    int covered = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) covered += image->row(y)[x * 4 + 3] > 25 ? 1 : 0;
    EXPECT_GT(covered, w * h / 10);
    EXPECT_TRUE(matchesReference("tilt-volume", *image, *reference,
                                 {0.003, 0.06, "same samples; float32 rays through a 512-voxel volume"}));
}

struct MappedCase {
    const char* name;
    MappingKind mapping;
};

const MappedCase kMappedCases[] = {
    {"tilt-volume-bifocal", MappingKind::Bifocal},
    {"tilt-volume-fisheye", MappingKind::Fisheye},
};

// The bifocal and fisheye mappings displace every axis, so a ray must take
// the mapped point where it enters: the rotated geometry of a tilted series
// puts ray ends a rounding error outside the effects' domain, where the CPU
// reference took the unmapped point and drew bone that is not there.
TEST(TiltedPhantomGLTest, MappedVolumeViewsMatchTheReference) {
    const Volume& v = tiltedPhantom();
    auto gpu = GpuVolume::create(glContext().info(), v);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto renderer = VolumeRenderer::create();
    constexpr int w = 128, h = 96;
    auto target = RenderTarget::create(w, h);
    ASSERT_TRUE(renderer.ok() && target.ok());
    for (const MappedCase& c : kMappedCases) {
        VolumeRenderParams params;
        params.camera = zoom(frameVolume(v.geometry(), Projection::Perspective), 1.3);
        params.transfer = {{400.0, 1000.0}, {300.0, 300.0}};
        FocusContextParams fp;
        fp.mapping.kind = c.mapping;
        auto effects =
            focusContextForCamera(v.geometry(), {0.5 * v.geometry().extentMm(), glm::dvec3(15.0)}, fp, params.camera);
        ASSERT_TRUE(effects.ok()) << effects.error().message;
        params.effects = *effects;
        ASSERT_TRUE(renderer->render(*gpu, params, *target).ok()) << c.name;
        auto image = target->read();
        ASSERT_TRUE(image.ok());
        auto reference = renderReferenceVolume(v, params, w, h, sameSamples(params));
        ASSERT_TRUE(reference.ok()) << reference.error().message;
        writeImage(c.name, *image);
        EXPECT_TRUE(matchesReference(c.name, *image, *reference,
                                     {0.003, 0.06, "same samples; float32 rays and LUT, double exact mapping"}));
    }
}

// A real scanner's noise, its head holder and every effect, lit: the body
// mask hides the holder (a U-shaped shell either side of the head) and its
// taken-out empty space changes no pixel; the GPU's lit image is the
// reference's.
TEST(TiltedPhantomGLTest, LitWithTheBodyMaskTheHolderIsGoneAndTheGpuMatchesTheReference) {
    const Volume& v = tiltedPhantom();
    auto mask = computeBodyMask(v);
    ASSERT_TRUE(mask.ok()) << mask.error().message;
    ASSERT_TRUE(mask->bodyFound);
    auto gpu = GpuVolume::create(glContext().info(), v);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto renderer = VolumeRenderer::create();
    constexpr int w = 128, h = 96;
    auto target = RenderTarget::create(w, h);
    ASSERT_TRUE(renderer.ok() && target.ok());
    VolumeRenderParams params;
    params.camera = frameVolume(v.geometry(), Projection::Perspective);
    params.transfer = {{300.0, 1200.0}, {500.0, 600.0}};
    params.lighting = Lighting{};
    FocusContextParams fp;
    fp.mapping.kind = MappingKind::VolumeLens;
    fp.attenuation.mode = AttenuationMode::Viewpoint;
    fp.highlight.enabled = true;
    auto effects =
        focusContextForCamera(v.geometry(), {0.5 * v.geometry().extentMm(), glm::dvec3(20.0)}, fp, params.camera);
    ASSERT_TRUE(effects.ok()) << effects.error().message;
    params.effects = *effects;
    const auto draw = [&](const VolumeRenderParams& p, GpuRaycastOptions options = {}) {
        EXPECT_TRUE(renderer->render(*gpu, p, *target, options).ok());
        auto image = target->read();
        EXPECT_TRUE(image.ok());
        return *image;
    };
    const Image all = draw(params);
    params.bodyMask = &*mask;
    const Image masked = draw(params);
    GpuRaycastOptions noSkipping;
    noSkipping.emptySpaceSkipping = false;
    const Image maskedUnskipped = draw(params, noSkipping);
    writeImage("tilt-lit-all", all);
    writeImage("tilt-lit-masked", masked);
    int hidden = 0, largest = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            const std::uint8_t* a = all.row(y) + x * 4;
            const std::uint8_t* m = masked.row(y) + x * 4;
            const std::uint8_t* u = maskedUnskipped.row(y) + x * 4;
            hidden += a[3] > 25 && m[3] == 0 ? 1 : 0;
            for (int c = 0; c < 4; ++c) largest = std::max(largest, std::abs(int(m[c]) - int(u[c])));
        }
    // Measured: 646 of the 12,288 pixels showed the holder and nothing else.
    EXPECT_GT(hidden, w * h / 40) << "the holder's pixels";
    EXPECT_LE(largest, 1) << "skipping the hidden blocks moved a pixel";
    auto reference = renderReferenceVolume(v, params, w, h, sameSamples(params));
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    EXPECT_TRUE(matchesReference("tilt-lit-masked", masked, *reference,
                                 {0.004, 0.1, "same samples lit; float32 gradients and LUT slopes, double exact"}));
}

TEST(TiltedPhantomGLTest, SliceViewsMatchTheReference) {
    const Volume& v = tiltedPhantom();
    auto gpu = GpuVolume::create(glContext().info(), v);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto renderer = SliceRenderer::create();
    auto target = RenderTarget::create(64, 64);
    ASSERT_TRUE(renderer.ok() && target.ok());
    for (const SliceOrientation o : {SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal}) {
        SliceRenderParams params;
        params.view = frameSlice(v.geometry(), o, volumeCentreLps(v.geometry()));
        params.transfer.colour = {40.0, 400.0};
        ASSERT_TRUE(renderer->render(*gpu, params, *target).ok());
        auto image = target->read();
        ASSERT_TRUE(image.ok());
        auto reference = renderReferenceSlice(v, params, 64, 64);
        ASSERT_TRUE(reference.ok());
        const std::string name = std::string("tilt-") + toString(o);
        writeImage(name, *image);
        EXPECT_TRUE(matchesReference(name, *image, *reference, {0.004, 0.06, "float32 against double at edges"}));
    }
}

}  // namespace
}  // namespace volfocus::test
