// The GPU ray caster against the CPU reference (core/ReferenceRenderer.h)
// for every effect, mode and option, on the tiny CTA phantom.
#include "RenderTestSupport.h"

#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "core/SceneSetup.h"
#include "core/Shading.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <iostream>
#include <memory>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

constexpr int kWidth = 64;
constexpr int kHeight = 64;

// Vessels and bone: brain and scalp (about 40 HU) are transparent.
TransferFunction angioTransfer() { return {{400.0, 1000.0}, {300.0, 300.0}}; }

struct SceneSetup {
    FocusContextParams effects;
    bool withEffects = false;
    VolumeRenderParams params;
};

using SceneEdit = std::function<void(SceneSetup&)>;

Result<VolumeRenderParams> makeParams(const Volume& volume, const FocusRegion& focus, const SceneEdit& setup) {
    SceneSetup s;
    s.params.camera = frameVolume(volume.geometry(), Projection::Perspective);
    s.params.transfer = angioTransfer();
    setup(s);
    if (s.withEffects) {
        auto normalized = normalizeFocus(focus, volume.geometry());
        if (!normalized) return normalized.error();
        const glm::dvec3 centreLps = glm::dvec3(textureToLps(volume.geometry()) *
                                                glm::dvec4(focus.centreMm / volume.geometry().extentMm(), 1.0));
        auto context = makeFocusContext(s.effects, *normalized,
                                        viewerDirectionInVolume(volume.geometry(), s.params.camera, centreLps),
                                        s.params.raycast.crop);
        if (!context) return context.error();
        s.params.effects = *context;
    }
    return s.params;
}

Result<Image> renderGpu(const Volume& volume, const VolumeRenderParams& params, GpuVolumeOptions volumeOptions = {},
                        GpuRaycastOptions options = {}, int width = kWidth, int height = kHeight) {
    const GlInfo& info = glContext().info();
    auto gpu = GpuVolume::create(info, volume, volumeOptions);
    if (!gpu) return gpu.error();
    auto renderer = VolumeRenderer::create();
    if (!renderer) return renderer.error();
    auto target = RenderTarget::create(width, height);
    if (!target) return target.error();
    if (auto r = renderer->render(*gpu, params, *target, options); !r) return r.error();
    return target->read();
}

struct VolumeCase {
    const char* name;
    SceneEdit setup;
    Tolerance tolerance;
};

// Both renderers step 0.25 voxel, so they take the same samples: what is
// left is float32 against double, the 1024-texel effect LUTs against the
// analytic effects and the 4096-entry colour LUT against the exact ramps.
constexpr double kStepVoxels = 0.25;
// Measured on llvmpipe: RMSE <= 0.0011, max <= 0.03 (fisheye, whose
// continuous stretch puts a few adaptive-step choices on either side of a
// level); everything else RMSE <= 0.0006, max <= 0.02.
const Tolerance kStepTolerance{0.002, 0.04, "same samples; float32 rays and LUT effects against double"};

const VolumeCase kCases[] = {
    {"NoEffect", [](SceneSetup&) {}, kStepTolerance},
    {"Bifocal",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::Bifocal;
     },
     kStepTolerance},
    {"Fisheye",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::Fisheye;
     },
     kStepTolerance},
    {"VolumeLens",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::VolumeLens;
     },
     kStepTolerance},
    {"DistanceAttenuation",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.attenuation.mode = AttenuationMode::Distance;
     },
     kStepTolerance},
    {"ViewpointAttenuation",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.attenuation.mode = AttenuationMode::Viewpoint;
     },
     kStepTolerance},
    {"Highlight",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.highlight.enabled = true;
     },
     kStepTolerance},
    {"AllCombined",
     [](SceneSetup& s) {
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::VolumeLens;
         s.effects.attenuation.mode = AttenuationMode::Viewpoint;
         s.effects.highlight.enabled = true;
     },
     kStepTolerance},
    {"Mip", [](SceneSetup& s) { s.params.raycast.mode = CompositeMode::Mip; }, kStepTolerance},
    {"MipBifocal",
     [](SceneSetup& s) {
         s.params.raycast.mode = CompositeMode::Mip;
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::Bifocal;
     },
     kStepTolerance},
    {"CropBox",
     [](SceneSetup& s) {
         s.params.raycast.crop.min = {0.2, 0.0, 0.3};
         s.params.raycast.crop.max = {0.7, 0.6, 1.0};
     },
     kStepTolerance},
    {"CropBoxBifocal",
     [](SceneSetup& s) {
         s.params.raycast.crop.min = {0.2, 0.0, 0.3};
         s.params.raycast.crop.max = {0.7, 0.6, 1.0};
         s.withEffects = true;
         s.effects.mapping.kind = MappingKind::Bifocal;
     },
     kStepTolerance},
    {"Orthographic", [](SceneSetup& s) { s.params.camera.projection = Projection::Orthographic; }, kStepTolerance},
    {"NoJitter", [](SceneSetup& s) { s.params.raycast.jitter = false; }, kStepTolerance},
    {"RotatedZoomed",
     [](SceneSetup& s) {
         s.params.camera = zoom(trackball(s.params.camera, {0.0, 0.0}, {0.5, 0.3}), 1.6);
     },
     kStepTolerance},
};

class VolumeRendererGLTest : public ::testing::TestWithParam<VolumeCase> {};

TEST_P(VolumeRendererGLTest, MatchesTheCpuReference) {
    const VolumeCase& c = GetParam();
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, c.setup);
    ASSERT_TRUE(params.ok()) << params.error().message;
    params->raycast.stepVoxels = kStepVoxels;
    auto gpu = renderGpu(p.volume, *params);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, sameSamples(*params));
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    writeImage(std::string("volume-") + c.name, *gpu);
    EXPECT_TRUE(matchesReference(std::string("volume-") + c.name, *gpu, *reference, c.tolerance));
}

// Lit (core/Shading.h): the same samples, each lit by its gradient through
// the mapping's Jacobian, evaluated from the formulas on the GPU and taken
// exactly by the reference; at least 40 dB, with the gradients of either
// source: the six neighbours, or the texture the kiosk and the CLI make
// where it fits (GpuVolumeOptions::precomputedGradients, halves of the
// voxels' central differences, filtered). Measured: neighbours 60-79 dB,
// RMSE <= 0.001, max <= 0.028 (the bifocal's knots); texture 45.7-79 dB.
const Tolerance kShadedTolerance{0.003, 0.06, "same samples lit; float32 gradients and LUT slopes against double"};

void expectLitLikeTheReference(const VolumeCase& c, bool precomputed) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, c.setup);
    ASSERT_TRUE(params.ok()) << params.error().message;
    params->raycast.stepVoxels = kStepVoxels;
    params->lighting = Lighting{};
    GpuVolumeOptions volumeOptions;
    volumeOptions.precomputedGradients = precomputed;
    auto gpu = renderGpu(p.volume, *params, volumeOptions);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, sameSamples(*params));
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    const std::string name = std::string(precomputed ? "shaded-precomputed-" : "shaded-") + c.name;
    writeImage(name, *gpu);
    auto e = compareImages(toRgbaImage(*gpu), *reference);
    ASSERT_TRUE(e.ok());
    std::cout << name << ": " << e->psnr << " dB, max " << e->maxAbs << "\n";
    EXPECT_GE(e->psnr, 40.0);
    if (!precomputed) {
        EXPECT_TRUE(matchesReference(name, *gpu, *reference, kShadedTolerance));
    }
}

TEST_P(VolumeRendererGLTest, ShadedMatchesTheShadedCpuReference) { expectLitLikeTheReference(GetParam(), false); }

TEST_P(VolumeRendererGLTest, PrecomputedGradientsLightAsTheShadedCpuReference) {
    expectLitLikeTheReference(GetParam(), true);
}

// The kiosk uploads the gradient texture a slab of slices a frame
// (GpuVolume::startGradients); lighting reads the neighbours until the last
// slab is in, and then draws what the texture uploaded whole draws.
TEST(GradientUploadGLTest, ASlabAtATimeLightsAsTheWholeUpload) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) { s.withEffects = true; });
    ASSERT_TRUE(params.ok()) << params.error().message;
    params->lighting = Lighting{};
    GpuVolumeOptions whole;
    whole.precomputedGradients = true;
    auto expected = renderGpu(p.volume, *params, whole);
    auto neighbours = renderGpu(p.volume, *params);
    ASSERT_TRUE(expected.ok() && neighbours.ok());

    auto gpu = GpuVolume::create(glContext().info(), p.volume);
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(kWidth, kHeight);
    ASSERT_TRUE(gpu.ok() && renderer.ok() && target.ok());
    const glm::ivec3 n = p.volume.dimensions();
    ASSERT_TRUE(gpu->startGradients(packGradients(p.volume)).ok());
    const std::size_t twoSlices = 2 * static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) * 6;
    int slabs = 0;
    for (bool done = false; !done; ++slabs) {
        // Until the last slab the picture is the neighbours'.
        ASSERT_TRUE(renderer->render(*gpu, *params, *target).ok());
        auto during = target->read();
        ASSERT_TRUE(during.ok());
        EXPECT_EQ(during->pixels, neighbours->pixels) << "after " << slabs << " slabs";
        auto next = gpu->continueGradients(twoSlices);
        ASSERT_TRUE(next.ok()) << next.error().message;
        done = *next;
    }
    EXPECT_EQ(slabs, (n.z + 1) / 2);
    EXPECT_FALSE(gpu->gradientsPending());
    ASSERT_TRUE(renderer->render(*gpu, *params, *target).ok());
    auto after = target->read();
    ASSERT_TRUE(after.ok());
    EXPECT_EQ(after->pixels, expected->pixels);
    EXPECT_NE(after->pixels, neighbours->pixels) << "the texture's halves light a little differently";
}

TEST(GradientUploadGLTest, GradientsOfTheWrongSizeAreRefusedWithTheirCount) {
    auto gpu = GpuVolume::create(glContext().info(), tinyPhantom().volume);
    ASSERT_TRUE(gpu.ok());
    auto r = gpu->startGradients(std::vector<std::uint16_t>(30));
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("hold 30 values"), std::string::npos) << r.error().message;
    EXPECT_FALSE(gpu->gradientsPending());
    EXPECT_FALSE(gpu->hasGradientTexture());
}

INSTANTIATE_TEST_SUITE_P(Cases, VolumeRendererGLTest, ::testing::ValuesIn(kCases),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

const SceneEdit kBifocal = [](SceneSetup& s) {
    s.withEffects = true;
    s.effects.mapping.kind = MappingKind::Bifocal;
};
const SceneEdit kFisheye = [](SceneSetup& s) {
    s.withEffects = true;
    s.effects.mapping.kind = MappingKind::Fisheye;
};
const SceneEdit kMipBifocal = [](SceneSetup& s) {
    s.params.raycast.mode = CompositeMode::Mip;
    kBifocal(s);
};

// Two renderings of one scene with other options: the largest channel
// difference between them and the samples each took.
struct OptionsComparison {
    double maxAbs = 0.0;
    long long samplesA = 0;
    long long samplesB = 0;
};

Result<OptionsComparison> compareOptions(const Volume& volume, const VolumeRenderParams& params, GpuRaycastOptions a,
                                         GpuRaycastOptions b) {
    auto imageA = renderGpu(volume, params, {}, a);
    auto imageB = renderGpu(volume, params, {}, b);
    if (!imageA || !imageB) return Error{"A rendering failed."};
    auto e = compareImages(toRgbaImage(*imageA), toRgbaImage(*imageB));
    if (!e) return e.error();
    a.countSamples = b.countSamples = true;
    auto countA = renderGpu(volume, params, {}, a);
    auto countB = renderGpu(volume, params, {}, b);
    if (!countA || !countB) return Error{"A sample count failed."};
    return OptionsComparison{e->maxAbs, samplesPerImage(*countA), samplesPerImage(*countB)};
}

const SceneEdit kAllEffects = [](SceneSetup& s) {
    s.withEffects = true;
    s.effects.mapping.kind = MappingKind::VolumeLens;
    s.effects.attenuation.mode = AttenuationMode::Viewpoint;
    s.effects.highlight.enabled = true;
};

TEST(VolumeOptionsGLTest, FullQualityStepConvergesOnTheFineReference) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, kAllEffects);
    ASSERT_TRUE(params.ok()) << params.error().message;
    auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, {0.125});
    ASSERT_TRUE(reference.ok());
    double previousRmse = 1.0;
    for (const double step : {1.0, 0.5, 0.25}) {
        params->raycast.stepVoxels = step;
        auto gpu = renderGpu(p.volume, *params);
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        auto e = compareImages(toRgbaImage(*gpu), *reference);
        ASSERT_TRUE(e.ok());
        std::cout << "step " << step << " voxel: RMSE " << e->rmse << ", PSNR " << e->psnr << " dB\n";
        if (step < 1.0) {
            // Full quality (0.5) and finer: the 40 dB.
            EXPECT_GE(e->psnr, 40.0) << "step " << step;
        }
        EXPECT_LT(e->rmse, std::max(previousRmse, 0.002)) << "a finer step must not move away from the reference";
        previousRmse = e->rmse;
    }
}

// The effects read from their LUTs (the benchmark's comparison, and what
// the slices read) match the reference as closely as the formulas the
// product evaluates do.
TEST(VolumeOptionsGLTest, EffectLutsMatchTheCpuReference) {
    const CtaPhantom& p = tinyPhantom();
    for (const VolumeCase& c : kCases) {
        auto params = makeParams(p.volume, p.defaultFocus, c.setup);
        ASSERT_TRUE(params.ok());
        if (!params->effects) continue;
        params->raycast.stepVoxels = kStepVoxels;
        GpuRaycastOptions options;
        options.directEffects = false;
        auto gpu = renderGpu(p.volume, *params, {}, options);
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, sameSamples(*params));
        ASSERT_TRUE(reference.ok());
        EXPECT_TRUE(matchesReference(std::string("lut-") + c.name, *gpu, *reference, kStepTolerance));
    }
}

// The 3D view is composited over black: the picture a viewer sees.
Image opaque(Image image) {
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) image.row(y)[x * 4 + 3] = 255;
    return image;
}

// Wood grain: rays that all start on the volume's face sample the unshaded
// skull at equal depths, so the error against the fine reference is a set of
// concentric rings. The ray start jitter turns them into pixel noise: the
// error of the image's structures (5 x 5 low-pass, uniform offset removed)
// drops, and the plain RMSE does not grow by much. Zoomed in so that the
// rings are wider than the filter, as they are on the kiosk's screen.
TEST(VolumeOptionsGLTest, RayStartJitterTurnsTheWoodGrainRingsIntoNoise) {
    const CtaPhantom& p = tinyPhantom();
    auto params =
        makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) { s.params.camera = zoom(s.params.camera, 6.0); });
    ASSERT_TRUE(params.ok());
    constexpr int kSize = 96;
    auto reference = renderReferenceVolume(p.volume, *params, kSize, kSize, {0.125});
    ASSERT_TRUE(reference.ok());
    writeImage("jitter-reference", opaque(toImage(*reference)));
    // Measured on llvmpipe: structure RMSE 0.0070 -> 0.0038 (step 0.5) and
    // 0.046 -> 0.011 (step 1); RMSE 0.026 -> 0.028 and 0.089 -> 0.072.
    for (const double step : {0.5, 1.0}) {
        ImageError e[2];
        for (const bool jitter : {false, true}) {
            params->raycast.stepVoxels = step;
            params->raycast.jitter = jitter;
            auto gpu = renderGpu(p.volume, *params, {}, {}, kSize, kSize);
            ASSERT_TRUE(gpu.ok()) << gpu.error().message;
            const std::string name = format("jitter-{}-step-{}", jitter ? "on" : "off", step);
            writeImage(name, opaque(*gpu));
            auto error = compareImages(toRgbaImage(*gpu), *reference);
            ASSERT_TRUE(error.ok());
            e[jitter ? 1 : 0] = *error;
            std::cout << name << ": RMSE " << error->rmse << ", structure RMSE " << error->structureRmse
                      << ", mean difference " << error->meanDiff << ", PSNR " << error->psnr << " dB\n";
        }
        EXPECT_LT(e[1].structureRmse, 0.7 * e[0].structureRmse) << "step " << step << ": the rings stay";
        EXPECT_LT(e[1].rmse, 1.2 * e[0].rmse) << "step " << step << ": the jitter's noise costs too much";
    }
}

TEST(VolumeOptionsGLTest, RefiningOpaqueSegmentsBringsACoarseStepCloserToTheFineReference) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup&) {});
    ASSERT_TRUE(params.ok());
    params->raycast.stepVoxels = 0.5;
    auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, {0.125});
    ASSERT_TRUE(reference.ok());
    double rmse[2] = {0.0, 0.0};
    for (const int pieces : {1, 4}) {
        params->raycast.refinePieces = pieces;
        auto gpu = renderGpu(p.volume, *params);
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        auto e = compareImages(toRgbaImage(*gpu), *reference);
        ASSERT_TRUE(e.ok());
        std::cout << "step 0.5, " << pieces << " pieces: RMSE " << e->rmse << ", PSNR " << e->psnr << " dB\n";
        rmse[pieces == 1 ? 0 : 1] = e->rmse;
    }
    EXPECT_LT(rmse[1], 0.7 * rmse[0]) << "refinement must find the skull's surface closer to where it is";
}

// Skipping clips rays to the blocks that can show anything and leaps over
// empty blocks inside them (a MIP over blocks no brighter than its maximum
// so far); it must change no pixel by more than one level (it takes exactly
// the samples that matter, so it changes none) and must really take fewer
// samples, for every kind of ray: unmapped, through each mapping (the
// volume lens moves original points across axes), cropped, MIP.
TEST(VolumeOptionsGLTest, EmptySpaceSkippingChangesNoPixelAndTakesFewerSamples) {
    const CtaPhantom& p = tinyPhantom();
    const std::pair<const char*, SceneEdit> scenes[] = {
        {"plain", [](SceneSetup&) {}},
        {"orthographic", [](SceneSetup& s) { s.params.camera.projection = Projection::Orthographic; }},
        {"crop box",
         [](SceneSetup& s) {
             s.params.raycast.crop.min = {0.2, 0.0, 0.3};
             s.params.raycast.crop.max = {0.7, 0.6, 1.0};
         }},
        {"bifocal", kBifocal},
        {"fisheye", kFisheye},
        {"volume lens",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.mapping.kind = MappingKind::VolumeLens;
         }},
        {"all effects", kAllEffects},
        {"MIP", [](SceneSetup& s) { s.params.raycast.mode = CompositeMode::Mip; }},
        {"MIP, bifocal", kMipBifocal},
    };
    for (const auto& [name, setup] : scenes) {
        auto params = makeParams(p.volume, p.defaultFocus, setup);
        ASSERT_TRUE(params.ok());
        auto c = compareOptions(p.volume, *params, {.emptySpaceSkipping = true}, {.emptySpaceSkipping = false});
        ASSERT_TRUE(c.ok()) << c.error().message;
        std::cout << name << ": " << c->samplesA << " of " << c->samplesB << " samples, largest change "
                  << c->maxAbs * 255.0 << "/255\n";
        EXPECT_LE(c->maxAbs, 1.0 / 255.0 + 1e-9) << name;
        EXPECT_GT(c->samplesA, 0) << name;
        EXPECT_LT(double(c->samplesA), 0.8 * double(c->samplesB))
            << name << ": the brain and the air around the head are empty";
    }
}

// Through the bifocal and fisheye mappings a ray leaps on the displayed
// block grid (core/DisplayedBlockGrid.h) as far as the empty cube really
// is displayed; the speed bound leaps 1 / max|dG/dx'| of that everywhere
// (0.4x in a 2.5x focus). Same picture, fewer samples.
TEST(VolumeOptionsGLTest, LeapingOnTheDisplayedBlockGridTakesFewerSamplesThanTheSpeedBound) {
    const CtaPhantom& p = tinyPhantom();
    const std::pair<const char*, SceneEdit> scenes[] = {
        {"bifocal", kBifocal},
        {"fisheye", kFisheye},
        {"bifocal, viewpoint attenuation, highlight",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.mapping.kind = MappingKind::Bifocal;
             s.effects.attenuation.mode = AttenuationMode::Viewpoint;
             s.effects.highlight.enabled = true;
         }},
        {"MIP, bifocal", kMipBifocal},
    };
    for (const auto& [name, setup] : scenes) {
        auto params = makeParams(p.volume, p.defaultFocus, setup);
        ASSERT_TRUE(params.ok());
        auto c = compareOptions(p.volume, *params, {.displayedBlockGrid = true}, {.displayedBlockGrid = false});
        ASSERT_TRUE(c.ok()) << c.error().message;
        std::cout << name << ": " << c->samplesA << " samples on the grid, " << c->samplesB << " by the speed bound\n";
        EXPECT_LE(c->maxAbs, 1.0 / 255.0 + 1e-9) << name;
        EXPECT_LT(double(c->samplesA), 0.95 * double(c->samplesB)) << name;
    }
}

// The crop box is the effects' domain: a mapping magnifies within what is
// kept, keeps all of it in view and never moves cropped-away tissue into
// it. Removing that tissue from the volume (all but the voxel layer a sample
// at the box's face reads) must change no pixel, whatever the mapping, and
// a wall of bone just inside the box's face must still show (with the
// effects spanning the whole volume the magnification pushed it out of the
// box, where the crop cut it away).
TEST(VolumeOptionsGLTest, MappingsKeepTheCropBoxWholeAndWhatIsCroppedAway) {
    const CtaPhantom& p = tinyPhantom();
    const CropBox crop{{0.25, 0.0, 0.2}, {0.8, 0.7, 1.0}};
    const glm::ivec3 n = p.volume.dimensions();
    std::vector<std::int16_t> voxels(p.volume.voxels().begin(), p.volume.voxels().end());
    std::size_t removed = 0;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                const glm::dvec3 voxel = glm::dvec3(i, j, k) + 0.5;
                if (glm::all(glm::greaterThan(voxel, crop.min * glm::dvec3(n) - 1.0)) &&
                    glm::all(glm::lessThan(voxel, crop.max * glm::dvec3(n) + 1.0)))
                    continue;
                std::int16_t& v = voxels[static_cast<std::size_t>((k * n.y + j) * n.x + i)];
                removed += v > 150 ? 1 : 0;
                v = -1000;
            }
    ASSERT_GT(removed, 1000u) << "bone and vessels must lie outside the box";
    // The same value range, so that the colour LUT's texels stay where they were.
    const HuRange range = p.volume.huRange();
    voxels[0] = static_cast<std::int16_t>(range.max);
    voxels[1] = static_cast<std::int16_t>(range.min);
    std::vector<std::int16_t> walled = voxels;
    const int faceX = static_cast<int>(std::ceil(crop.min.x * n.x));
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = faceX + 1; i < faceX + 3; ++i)
                walled[static_cast<std::size_t>((k * n.y + j) * n.x + i)] = 1000;
    auto croppedVolume = Volume::create(p.volume.geometry(), std::move(voxels));
    auto walledVolume = Volume::create(p.volume.geometry(), std::move(walled));
    ASSERT_TRUE(croppedVolume.ok() && walledVolume.ok());
    for (const MappingKind kind : {MappingKind::Bifocal, MappingKind::Fisheye, MappingKind::VolumeLens}) {
        auto params = makeParams(p.volume, p.defaultFocus, [&](SceneSetup& s) {
            s.params.raycast.crop = crop;
            s.withEffects = true;
            s.effects.mapping.kind = kind;
            s.effects.mapping.magnification = 3.0;
        });
        ASSERT_TRUE(params.ok()) << params.error().message;
        auto whole = renderGpu(p.volume, *params);
        auto without = renderGpu(*croppedVolume, *params);
        ASSERT_TRUE(whole.ok() && without.ok());
        auto e = compareImages(toRgbaImage(*whole), toRgbaImage(*without));
        ASSERT_TRUE(e.ok());
        EXPECT_LE(e->maxAbs, 1.0 / 255.0 + 1e-9) << toString(kind) << ": cropped-away tissue shows";
        auto wall = renderGpu(*walledVolume, *params);
        ASSERT_TRUE(wall.ok());
        auto shown = compareImages(toRgbaImage(*wall), toRgbaImage(*without));
        ASSERT_TRUE(shown.ok());
        EXPECT_GT(shown->maxAbs, 0.3) << toString(kind) << ": the wall inside the crop box's face is gone";
        writeImage(std::string("crop-") + toString(kind), *whole);
        writeImage(std::string("crop-wall-") + toString(kind), *wall);
    }
}

TEST(VolumeOptionsGLTest, ATransferFunctionThatShowsNothingDrawsBlackWithoutSampling) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) {
        s.params.transfer.opacity = {30000.0, 10.0};
    });
    ASSERT_TRUE(params.ok());
    auto counts = renderGpu(p.volume, *params, {}, {.countSamples = true});
    ASSERT_TRUE(counts.ok());
    EXPECT_EQ(samplesPerImage(*counts), 0);
    auto image = renderGpu(p.volume, *params);
    ASSERT_TRUE(image.ok());
    EXPECT_TRUE(std::all_of(image->pixels.begin(), image->pixels.end(), [](std::uint8_t v) { return v == 0; }));
}

// Samples where the LUTs hold the identity skip their fetches
// (EffectSupport); the image must not change, for every effect whose support
// leaves part of the volume alone, and the boxes must really leave it.
TEST(VolumeOptionsGLTest, SkippingTheIdentityOfTheEffectLutsChangesNoPixel) {
    const CtaPhantom& p = tinyPhantom();
    struct SupportCase {
        const char* name;
        SceneEdit setup;
    };
    const SupportCase cases[] = {
        {"volume lens",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.mapping.kind = MappingKind::VolumeLens;
         }},
        {"distance attenuation",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.attenuation.mode = AttenuationMode::Distance;
         }},
        {"viewpoint attenuation",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.attenuation.mode = AttenuationMode::Viewpoint;
         }},
        {"restricted highlight",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.highlight.enabled = true;
             s.effects.highlight.restrictToFocus = true;
         }},
        {"lens and highlight",
         [](SceneSetup& s) {
             s.withEffects = true;
             s.effects.mapping.kind = MappingKind::VolumeLens;
             s.effects.highlight.enabled = true;
         }},
        {"all effects", kAllEffects},
    };
    for (const SupportCase& c : cases) {
        auto params = makeParams(p.volume, p.defaultFocus, c.setup);
        ASSERT_TRUE(params.ok());
        auto skipped = renderGpu(p.volume, *params, {}, {.effectSupportSkipping = true});
        auto fetched = renderGpu(p.volume, *params, {}, {.effectSupportSkipping = false});
        ASSERT_TRUE(skipped.ok() && fetched.ok());
        auto e = compareImages(toRgbaImage(*skipped), toRgbaImage(*fetched));
        ASSERT_TRUE(e.ok());
        EXPECT_LE(e->maxAbs, 1.0 / 255.0 + 1e-9)
            << c.name << " at pixel (" << e->worstPixel.x << ", " << e->worstPixel.y << ")";
    }
}

TEST(VolumeOptionsGLTest, EffectSupportCoversWhereTheLutsDifferFromTheIdentity) {
    const CtaPhantom& p = tinyPhantom();
    auto supportOf = [&](const SceneEdit& setup) {
        auto params = makeParams(p.volume, p.defaultFocus, setup);
        EXPECT_TRUE(params.ok());
        return effectSupport(*buildEffectLut(*params->effects, kDefaultEffectLutSize));
    };
    // Neutral parameters: identity everywhere, drawn by the plain shader.
    EXPECT_TRUE(supportOf([](SceneSetup& s) { s.withEffects = true; }).none());
    // The volume lens moves only the lens box; the bifocal mapping all of it.
    const EffectSupport lens = supportOf([](SceneSetup& s) {
        s.withEffects = true;
        s.effects.mapping.kind = MappingKind::VolumeLens;
    });
    EXPECT_FALSE(lens.mapping.empty());
    EXPECT_TRUE(lens.highlight.empty());
    double lensVolume = 1.0;
    for (int a = 0; a < 3; ++a) {
        std::cout << "lens box axis " << a << ": " << lens.mapping.min[a] << " to " << lens.mapping.max[a] << "\n";
        lensVolume *= std::clamp(lens.mapping.max[a], 0.0, 1.0) - std::clamp(lens.mapping.min[a], 0.0, 1.0);
        EXPECT_LE(lens.unattenuated.min[a], 0.0);
        EXPECT_GE(lens.unattenuated.max[a], 1.0);
    }
    EXPECT_LT(lensVolume, 0.5) << "the lens leaves most of the volume alone";
    const EffectSupport bifocal = supportOf([](SceneSetup& s) {
        s.withEffects = true;
        s.effects.mapping.kind = MappingKind::Bifocal;
    });
    for (int a = 0; a < 3; ++a) {
        EXPECT_LE(bifocal.mapping.min[a], 0.0);
        EXPECT_GE(bifocal.mapping.max[a], 1.0);
    }
    // Distance attenuation leaves only the focus region unattenuated, and
    // every LUT texel outside the box must be the identity, inside it may not.
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) {
        s.withEffects = true;
        s.effects.attenuation.mode = AttenuationMode::Distance;
    });
    ASSERT_TRUE(params.ok());
    const EffectLut lut = *buildEffectLut(*params->effects, kDefaultEffectLutSize);
    const EffectSupport distance = effectSupport(lut);
    for (int a = 0; a < 3; ++a) {
        EXPECT_GT(distance.unattenuated.min[a], 0.05) << a;
        EXPECT_LT(distance.unattenuated.max[a], 0.95) << a;
        for (int i = 0; i < lut.size; ++i) {
            const double x = i / double(lut.size - 1);
            if (x >= distance.unattenuated.min[a] && x <= distance.unattenuated.max[a]) {
                EXPECT_EQ(lut.texels[a][static_cast<std::size_t>(i)].z, 1.0f) << "axis " << a << ", texel " << i;
            }
        }
    }
}

TEST(VolumeOptionsGLTest, TheVisiblePartIsTheCropBoxCutToTheOccupiedBlocks) {
    EmptySpaceMap emptySpace;
    emptySpace.voxels = {64, 64, 64};
    emptySpace.occupiedVoxels = {{glm::ivec3(16), glm::ivec3(32, 48, 64)}};
    const auto whole = visibleCropBox(CropBox{}, emptySpace, std::nullopt);
    ASSERT_TRUE(whole.has_value());
    EXPECT_EQ(*whole, (CropBox{glm::dvec3(0.25), {0.5, 0.75, 1.0}}));
    const auto cropped = visibleCropBox(CropBox{glm::dvec3(0.4), glm::dvec3(0.9)}, emptySpace, std::nullopt);
    ASSERT_TRUE(cropped.has_value());
    EXPECT_EQ(*cropped, (CropBox{glm::dvec3(0.4), {0.5, 0.75, 0.9}}));
    EXPECT_FALSE(visibleCropBox(CropBox{{0.5, 0.0, 0.0}, glm::dvec3(1.0)}, emptySpace, std::nullopt))
        << "the crop box only touches the occupied blocks";
    emptySpace.occupiedVoxels.reset();
    EXPECT_FALSE(visibleCropBox(CropBox{}, emptySpace, std::nullopt)) << "no block can show anything";
}

TEST(VolumeOptionsGLTest, HalfFloatFallbackMatchesTheNorm16Volume) {
    const CtaPhantom& p = tinyPhantom();
    if (!glContext().info().hasExtension("GL_EXT_texture_norm16"))
        GTEST_SKIP() << "no EXT_texture_norm16 to compare with";
    auto params = makeParams(p.volume, p.defaultFocus, kAllEffects);
    ASSERT_TRUE(params.ok());
    auto norm16 = renderGpu(p.volume, *params, {.encoding = VolumeEncoding::Snorm16});
    auto half = renderGpu(p.volume, *params, {.encoding = VolumeEncoding::Half16});
    ASSERT_TRUE(norm16.ok() && half.ok()) << (norm16.ok() ? half.error().message : norm16.error().message);
    auto e = compareImages(toRgbaImage(*half), toRgbaImage(*norm16));
    ASSERT_TRUE(e.ok());
    // Half floats hold the phantom's HU within 1 HU (bone up to 1750 HU).
    EXPECT_LE(e->maxAbs, 2.0 / 255.0 + 1e-9);
    EXPECT_LT(e->rmse, 0.001);
}

TEST(VolumeOptionsGLTest, EveryEffectLutFormatStaysCloseToTheReference) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) {
        s.withEffects = true;
        s.effects.mapping.kind = MappingKind::Bifocal;
        s.effects.attenuation.mode = AttenuationMode::Viewpoint;
        s.effects.highlight.enabled = true;
    });
    ASSERT_TRUE(params.ok());
    params->raycast.stepVoxels = kStepVoxels;
    auto reference = renderReferenceVolume(p.volume, *params, kWidth, kHeight, sameSamples(*params));
    ASSERT_TRUE(reference.ok());
    struct FormatCase {
        LutFormat format;
        int size;
        Tolerance tolerance;
    };
    // 8-bit offsets quantize the mapping to 1/255 of its range, which moves
    // bone edges by a voxel; float16 is exact to 1/2048 near 0.5.
    const FormatCase cases[] = {
        {LutFormat::Float32, 1024, kStepTolerance},
        {LutFormat::Float16, 1024, {0.004, 0.1, "float16 offsets"}},
        {LutFormat::Unorm8, 1024, {0.02, 0.3, "8-bit offsets move bone edges by up to a voxel"}},
        {LutFormat::Float32, 64, {0.02, 0.3, "64 texels cannot follow the bifocal knee"}},
    };
    for (const FormatCase& c : cases) {
        auto gpu = renderGpu(p.volume, *params,
                             {.encoding = std::nullopt,
                              .effectFormat = supportedLutFormat(glContext().info(), c.format),
                              .effectLutSize = c.size});
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        EXPECT_TRUE(matchesReference(std::string("lut-") + toString(c.format) + "-" + std::to_string(c.size), *gpu,
                                     *reference, c.tolerance));
    }
}

// Opacity under magnification (core/ReferenceRenderer.h): opacity follows
// the length in the original volume, so magnifying a homogeneous block
// changes nothing a viewer could see along axis-aligned rays.
TEST(VolumeOptionsGLTest, MagnificationKeepsTheOpacityOfTissue) {
    const glm::ivec3 n(32, 32, 32);
    auto volume = Volume::create(makeAxisAlignedGeometry(n, glm::dvec3(1.0)),
                                 std::vector<int16_t>(static_cast<std::size_t>(n.x * n.y * n.z), 300));
    ASSERT_TRUE(volume.ok());
    VolumeRenderParams plain;
    plain.camera = frameVolume(volume->geometry(), Projection::Orthographic);
    // 300 HU: opacity 0.05 per voxel, so a ray through 32 voxels is far from opaque.
    plain.transfer = {{300.0, 200.0}, {750.5, 1001.0}};
    plain.raycast.earlyTerminationAlpha = 1.0;
    VolumeRenderParams magnified = plain;
    FocusContextParams fp;
    fp.mapping.kind = MappingKind::Bifocal;
    fp.mapping.magnification = 3.0;
    NormalizedFocus focus;
    for (auto& a : focus.axis) a = {0.5, 0.1};
    auto context = makeFocusContext(fp, focus, glm::dvec3(0.0, -1.0, 0.0));
    ASSERT_TRUE(context.ok()) << context.error().message;
    magnified.effects = *context;
    auto a = renderGpu(*volume, plain);
    auto b = renderGpu(*volume, magnified);
    ASSERT_TRUE(a.ok() && b.ok());
    const std::uint8_t* centre = a->row(kHeight / 2) + (kWidth / 2) * 4;
    EXPECT_GT(centre[3], 20) << "the block must be visible";
    EXPECT_LT(centre[3], 240) << "and not opaque";
    auto e = compareImages(toRgbaImage(*b), toRgbaImage(*a));
    ASSERT_TRUE(e.ok());
    EXPECT_LE(e->maxAbs, 2.0 / 255.0 + 1e-9)
        << "magnification changed the opacity at pixel (" << e->worstPixel.x << ", " << e->worstPixel.y << ")";
}

TEST(VolumeOptionsGLTest, EffectLutsAreRebuiltOnlyWhenTheirParametersChange) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, kAllEffects);
    ASSERT_TRUE(params.ok());
    auto gpu = GpuVolume::create(glContext().info(), p.volume);
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(kWidth, kHeight);
    ASSERT_TRUE(gpu.ok() && renderer.ok() && target.ok());
    ASSERT_TRUE(renderer->render(*gpu, *params, *target).ok());
    ASSERT_TRUE(renderer->render(*gpu, *params, *target).ok());
    EXPECT_EQ(gpu->effectLutBuilds(), 1);
    EXPECT_EQ(gpu->attenuationRefreshes(), 0);
    // A camera turn changes only the gaze: the attenuation channel is redone.
    VolumeRenderParams turned = *params;
    turned.camera = orbit(params->camera, {0.0, 0.0, 1.0}, 0.4);
    FocusContextParams fp = params->effects->params;
    auto turnedContext = focusContextForCamera(p.volume.geometry(), p.defaultFocus, fp, turned.camera);
    ASSERT_TRUE(turnedContext.ok());
    turned.effects = *turnedContext;
    ASSERT_TRUE(renderer->render(*gpu, turned, *target).ok());
    EXPECT_EQ(gpu->effectLutBuilds(), 1);
    EXPECT_EQ(gpu->attenuationRefreshes(), 1);
    auto refreshed = target->read();
    auto fresh = renderGpu(p.volume, turned);
    ASSERT_TRUE(refreshed.ok() && fresh.ok());
    EXPECT_EQ(refreshed->pixels, fresh->pixels) << "a refreshed LUT must give the image of a fresh one";
    // Any other parameter rebuilds.
    fp.mapping.magnification = 3.0;
    auto magnified = focusContextForCamera(p.volume.geometry(), p.defaultFocus, fp, turned.camera);
    ASSERT_TRUE(magnified.ok());
    turned.effects = *magnified;
    ASSERT_TRUE(renderer->render(*gpu, turned, *target).ok());
    EXPECT_EQ(gpu->effectLutBuilds(), 2);
}

TEST(VolumeOptionsGLTest, EmptySpaceRangesComputedBeforehandDrawTheSameImage) {
    // The kiosk computes the ranges on its loading thread.
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, kAllEffects);
    ASSERT_TRUE(params.ok());
    auto gpu = GpuVolume::create(glContext().info(), p.volume, computeEmptySpaceRanges(p.volume));
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(kWidth, kHeight);
    ASSERT_TRUE(gpu.ok() && renderer.ok() && target.ok()) << (gpu.ok() ? "" : gpu.error().message);
    ASSERT_TRUE(renderer->render(*gpu, *params, *target).ok());
    auto given = target->read();
    auto computed = renderGpu(p.volume, *params);
    ASSERT_TRUE(given.ok() && computed.ok());
    EXPECT_EQ(given->pixels, computed->pixels);

    // Ranges of another volume would skip what this one shows.
    const Volume other = makeOneSliceVolume();
    auto wrong = GpuVolume::create(glContext().info(), p.volume, computeEmptySpaceRanges(other));
    ASSERT_FALSE(wrong.ok());
    const glm::ivec3 n = p.volume.dimensions();
    EXPECT_NE(wrong.error().message.find(format("this volume has {} x {} x {} voxels", n.x, n.y, n.z)),
              std::string::npos)
        << wrong.error().message;
}

TEST(VolumeOptionsGLTest, OneSliceVolumeMatchesTheReference) {
    const Volume volume = makeOneSliceVolume();
    VolumeRenderParams params;
    params.camera = frameVolume(volume.geometry(), Projection::Perspective);
    params.transfer = {{400.0, 1000.0}, {300.0, 300.0}};
    params.raycast.stepVoxels = kStepVoxels;
    auto gpu = renderGpu(volume, params);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto reference = renderReferenceVolume(volume, params, kWidth, kHeight, sameSamples(params));
    ASSERT_TRUE(reference.ok());
    writeImage("volume-OneSlice", *gpu);
    EXPECT_TRUE(matchesReference("volume-OneSlice", *gpu, *reference, kStepTolerance));
}

TEST(VolumeOptionsGLTest, RejectsAnEmptyCropBoxWithAClearMessage) {
    const CtaPhantom& p = tinyPhantom();
    auto params = makeParams(p.volume, p.defaultFocus, [](SceneSetup& s) {
        s.params.raycast.crop.min = {0.5, 0.0, 0.0};
        s.params.raycast.crop.max = {0.5, 1.0, 1.0};
    });
    ASSERT_TRUE(params.ok());
    auto gpu = renderGpu(p.volume, *params);
    ASSERT_FALSE(gpu.ok());
    EXPECT_NE(gpu.error().message.find("crop box"), std::string::npos) << gpu.error().message;
}

}  // namespace
}  // namespace volfocus::test
