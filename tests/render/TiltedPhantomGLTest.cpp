// The real CT of ../shared/data/dicom/phantom-tilt (gantry tilt, resampled
// by the importer onto a regular grid), through DCMTK, rendered by the GPU
// and by the CPU reference with the same samples.
#include "RenderTestSupport.h"

#include "io/DicomImport.h"
#include "io/DicomScan.h"
#include "render/RenderTarget.h"
#include "render/SceneSetup.h"
#include "render/SliceRenderer.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <memory>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

const Volume& tiltedPhantom() {
    static std::unique_ptr<Volume> volume;
    if (!volume) {
        auto scan = scanDicom(std::filesystem::path(VOLFOCUS_SHARED_DATA_DIR) / "dicom" / "phantom-tilt");
        if (!scan) {
            ADD_FAILURE() << scan.error().message;
            std::abort();
        }
        std::vector<std::string> notes;
        auto series = chooseSeries(*scan, std::nullopt, notes);
        if (!series) {
            ADD_FAILURE() << series.error().message;
            std::abort();
        }
        auto imported = importDicomSeries(**series);
        if (!imported) {
            ADD_FAILURE() << imported.error().message;
            std::abort();
        }
        volume = std::make_unique<Volume>(std::move(imported->volume));
    }
    return *volume;
}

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
        auto effects = focusContextForCamera(v.geometry(), {0.5 * v.geometry().extentMm(), glm::dvec3(15.0)}, fp,
                                             params.camera);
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

} // namespace
} // namespace volfocus::test
