// The kiosk's 3D view built over frames (render/ProgressiveView.h) on the
// real tilted CT with its body mask, shading and every effect: the picture
// refined in pieces is the one-shot full-quality picture, and a change in the
// middle of a refinement is drawn by the very next frame.
#include "RenderTestSupport.h"

#include "core/BodyMask.h"
#include "core/SceneSetup.h"
#include "render/ProgressiveView.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

// 3 rows' pixels a frame: a band of 4 rows in two frames (a span of 128
// columns, then the 32 left), 48 frames.
constexpr int kWidth = 160, kHeight = 96;
constexpr int kRowsPerFrame = 3;
constexpr int kRefineFrames = 48;
// What the first three frames draw: the first band and a span of the second.
constexpr double kThreeFramesShare = (4.0 * kWidth + 128.0 * 4.0) / (kWidth * kHeight);

const BodyMask& tiltedMask() {
    static const BodyMask mask = [] {
        auto m = computeBodyMask(tiltedPhantom());
        if (!m) {
            ADD_FAILURE() << m.error().message;
            std::abort();
        }
        return std::move(*m);
    }();
    return mask;
}

// The scene the kiosk draws: shaded, the holder hidden, `mapping` with
// viewpoint attenuation and the highlight on the phantom's centre.
VolumeRenderParams sceneWith(MappingKind mapping, double orbitRadians = 0.0) {
    const Volume& v = tiltedPhantom();
    VolumeRenderParams params;
    params.camera = orbit(frameVolume(v.geometry(), Projection::Perspective), {0.0, 0.0, 1.0}, orbitRadians);
    params.transfer = {{300.0, 1200.0}, {500.0, 600.0}};
    params.lighting = Lighting{};
    params.bodyMask = &tiltedMask();
    FocusContextParams fp;
    fp.mapping.kind = mapping;
    fp.attenuation.mode = AttenuationMode::Viewpoint;
    fp.highlight.enabled = true;
    auto effects =
        focusContextForCamera(v.geometry(), {0.5 * v.geometry().extentMm(), glm::dvec3(20.0)}, fp, params.camera);
    EXPECT_TRUE(effects.ok()) << effects.error().message;
    if (effects) params.effects = *effects;
    return params;
}

struct Fixture {
    GpuVolume gpu;
    VolumeRenderer renderer;
};

Fixture& fixture() {
    static Fixture* f = [] {
        auto gpu = GpuVolume::create(glContext().info(), tiltedPhantom());
        auto renderer = VolumeRenderer::create();
        if (!gpu || !renderer) {
            ADD_FAILURE() << "GPU volume or renderer: " << (gpu ? renderer.error().message : gpu.error().message);
            std::abort();
        }
        return new Fixture{std::move(*gpu), std::move(*renderer)};
    }();
    return *f;
}

Image read(const RenderTarget& target) {
    auto image = target.read();
    EXPECT_TRUE(image.ok()) << image.error().message;
    return image ? std::move(*image) : Image{};
}

// The picture of `params` in one draw at `level`, at `width` x `height`.
Image oneShot(VolumeRenderParams params, QualityLevel level, int width, int height) {
    params.raycast.stepVoxels = level.stepVoxels;
    auto target = RenderTarget::create(width, height);
    EXPECT_TRUE(target.ok());
    EXPECT_TRUE(fixture().renderer.render(fixture().gpu, params, *target).ok());
    return read(*target);
}

double psnrOf(const Image& actual, const Image& expected) {
    auto error = compareImages(toRgbaImage(actual), toRgbaImage(expected));
    EXPECT_TRUE(error.ok()) << error.error().message;
    return error ? error->psnr : 0.0;
}

int opaquePixels(const Image& image) {
    int n = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) n += image.row(y)[x * 4 + 3] > 25 ? 1 : 0;
    return n;
}

ViewFrame frameAt(bool changed, bool moving) {
    ViewFrame f;
    f.width = kWidth;
    f.height = kHeight;
    f.changed = changed;
    f.moving = moving;
    f.budget.rowsPerFrame = kRowsPerFrame;
    return f;
}

struct MappingCase {
    const char* name;
    MappingKind kind;
};

const MappingCase kMappings[] = {
    {"None", MappingKind::None},
    {"Bifocal", MappingKind::Bifocal},
    {"Fisheye", MappingKind::Fisheye},
    {"VolumeLens", MappingKind::VolumeLens},
};

class ProgressiveViewMappings : public ::testing::TestWithParam<MappingCase> {};

TEST_P(ProgressiveViewMappings, TheRefinedPictureIsTheOneShotPicture) {
    const VolumeRenderParams params = sceneWith(GetParam().kind);
    ProgressiveView view;
    Fixture& f = fixture();
    // The scene comes to rest: the interaction level at once, refining from 0.
    auto first = view.draw(f.gpu, f.renderer, params, frameAt(true, false));
    ASSERT_TRUE(first.ok()) << first.error().message;
    EXPECT_TRUE(first->interactionMs.has_value());
    ASSERT_EQ(view.refining(), 0.0);
    ASSERT_NE(view.shown(), nullptr);
    EXPECT_EQ(view.shown()->width(), kWidth / qualityLevel(Quality::Interactive).pixelDivisor);
    int frames = 0;
    while (view.refining()) {
        auto work = view.draw(f.gpu, f.renderer, params, frameAt(false, false));
        ASSERT_TRUE(work.ok()) << work.error().message;
        EXPECT_EQ(work->piecesDrawn, 1);
        ++frames;
        ASSERT_LT(frames, 100);
    }
    EXPECT_EQ(frames, kRefineFrames);
    ASSERT_NE(view.shown(), nullptr);
    ASSERT_EQ(view.shown()->width(), kWidth);
    const Image refined = read(*view.shown());
    const Image expected = oneShot(params, qualityLevel(Quality::Full), kWidth, kHeight);
    const std::string name = std::string("progressive-") + GetParam().name;
    writeImage(name + "-refined", refined);
    writeImage(name + "-one-shot", expected);
    // The skull, framed by the height with the table's room around it: 5 %
    // of a square of the picture's height or more.
    EXPECT_GT(opaquePixels(expected), kHeight * kHeight / 20) << "the head is missing";
    const double psnr = psnrOf(refined, expected);
    std::printf("%s: refined in %d pieces of %d rows' pixels vs one shot: %.1f dB\n", GetParam().name, frames,
                kRowsPerFrame, psnr);
    EXPECT_GE(psnr, 50.0);
    // Nothing more to draw until the scene changes.
    auto idle = view.draw(f.gpu, f.renderer, params, frameAt(false, false));
    ASSERT_TRUE(idle.ok());
    EXPECT_EQ(idle->piecesDrawn, 0);
    EXPECT_FALSE(idle->interactionMs);
}

INSTANTIATE_TEST_SUITE_P(EveryMapping, ProgressiveViewMappings, ::testing::ValuesIn(kMappings),
                         [](const auto& p) { return std::string(p.param.name); });

TEST(ProgressiveViewGLTest, AChangeInTheMiddleOfARefinementIsDrawnByTheNextFrame) {
    Fixture& f = fixture();
    const VolumeRenderParams before = sceneWith(MappingKind::Bifocal);
    const VolumeRenderParams turned = sceneWith(MappingKind::Bifocal, 0.5);
    ProgressiveView view;
    ASSERT_TRUE(view.draw(f.gpu, f.renderer, before, frameAt(true, false)).ok());
    for (int i = 0; i < 3; ++i) ASSERT_TRUE(view.draw(f.gpu, f.renderer, before, frameAt(false, false)).ok());
    ASSERT_TRUE(view.refining());
    EXPECT_NEAR(*view.refining(), kThreeFramesShare, 1e-9);
    // The stick moves: this frame, the turned head at the interaction level.
    auto moved = view.draw(f.gpu, f.renderer, turned, frameAt(true, true));
    ASSERT_TRUE(moved.ok()) << moved.error().message;
    EXPECT_TRUE(moved->interactionMs.has_value());
    EXPECT_EQ(moved->piecesDrawn, 0);
    EXPECT_FALSE(view.refining()) << "no refinement while the user moves";
    const QualityLevel interaction = qualityLevel(Quality::Interactive);
    const int w = kWidth / interaction.pixelDivisor, h = kHeight / interaction.pixelDivisor;
    const Image shown = read(*view.shown());
    const Image expected = oneShot(turned, interaction, w, h);
    writeImage("progressive-interrupted-shown", shown);
    EXPECT_TRUE(std::isinf(psnrOf(shown, expected))) << "the next frame shows the turned head";
    // Let go: refining the turned head starts over, from its first piece.
    ASSERT_TRUE(view.draw(f.gpu, f.renderer, turned, frameAt(false, false)).ok());
    EXPECT_NEAR(view.refining().value_or(-1.0), 128.0 * 4.0 / (kWidth * kHeight), 1e-9);
}

TEST(ProgressiveViewGLTest, InputWaitingEndsTheFrameAfterThePieceInFlight) {
    Fixture& f = fixture();
    const VolumeRenderParams params = sceneWith(MappingKind::VolumeLens);
    ProgressiveView view;
    ASSERT_TRUE(view.draw(f.gpu, f.renderer, params, frameAt(true, false)).ok());
    // Live pacing: a frame with all the time there is, in pieces of at most
    // a 64th of the picture.
    ViewFrame frame = frameAt(false, false);
    frame.budget = {.ms = 1e9, .pieceMs = 1e9, .rowsPerFrame = 0};
    frame.inputWaiting = [] { return true; };
    auto interrupted = view.draw(f.gpu, f.renderer, params, frame);
    ASSERT_TRUE(interrupted.ok()) << interrupted.error().message;
    EXPECT_EQ(interrupted->piecesDrawn, 1);
    EXPECT_TRUE(interrupted->interrupted);
    ASSERT_TRUE(view.refining());
    // Nothing waits: the frame draws every piece left.
    frame.inputWaiting = [] { return false; };
    auto rest = view.draw(f.gpu, f.renderer, params, frame);
    ASSERT_TRUE(rest.ok()) << rest.error().message;
    EXPECT_GT(rest->piecesDrawn, 1);
    EXPECT_FALSE(rest->interrupted);
    EXPECT_TRUE(rest->finished);
}

TEST(ProgressiveViewGLTest, ABudgetOfThePicturesRowsFinishesItInOneFrame) {
    Fixture& f = fixture();
    const VolumeRenderParams params = sceneWith(MappingKind::VolumeLens);
    ProgressiveView view;
    ViewFrame frame = frameAt(true, false);
    frame.budget.rowsPerFrame = kHeight;
    auto work = view.draw(f.gpu, f.renderer, params, frame);
    ASSERT_TRUE(work.ok()) << work.error().message;
    // Headless runs: no interaction-level picture drawn to be thrown away.
    EXPECT_FALSE(work->interactionMs);
    EXPECT_TRUE(work->finished);
    EXPECT_FALSE(view.refining());
    EXPECT_TRUE(std::isinf(psnrOf(read(*view.shown()), oneShot(params, qualityLevel(Quality::Full), kWidth, kHeight))));
}

}  // namespace
}  // namespace volfocus::test
