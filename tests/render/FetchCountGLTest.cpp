// The 3D view's texture fetches counted per ray by kind
// (GpuRaycastOptions::countFetches, shaders/raycast.frag.glsl VF_FETCH_*),
// checked pixel by pixel against the rules the shader states, on scenes of
// the tiny CTA phantom where each rule is exact.
#include "RenderTestSupport.h"

#include "core/BodyMask.h"
#include "core/CtaPhantom.h"
#include "core/EmptySpaceMap.h"
#include "core/Format.h"
#include "core/SceneSetup.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <memory>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

constexpr int kWidth = 64;
constexpr int kHeight = 64;

const BodyMask& phantomBodyMask() {
    static const auto m = std::make_unique<BodyMask>(std::move(*computeBodyMask(tinyPhantom().volume)));
    return *m;
}

// Vessels and bone show; brain and scalp (about 40 HU) are transparent, so
// some samples in occupied blocks composite nothing.
TransferFunction angioTransfer() { return {{400.0, 1000.0}, {300.0, 300.0}}; }

// Every value of the phantom a little opaque (0.013 at -1024 HU, 0.05 at
// 3000 HU): every sample composites something.
TransferFunction everythingFaintlyVisible() { return {{400.0, 1000.0}, {48000.0, 100600.0}}; }

// One pixel's counts: its ray's samples and its fetches of each kind.
struct Pixel {
    long long samples = 0;
    std::map<FetchKind, long long> fetches;
    long long operator[](FetchKind kind) const { return fetches.at(kind); }
};

std::vector<long long> countsPerPixel(const Image& image) {
    std::vector<long long> counts;
    for (std::size_t i = 0; i + 4 <= image.pixels.size(); i += 4) {
        counts.push_back(image.pixels[i] + 256LL * image.pixels[i + 1] + 65536LL * image.pixels[i + 2]);
    }
    return counts;
}

struct Scene {
    VolumeRenderParams params;
    GpuVolumeOptions volumeOptions;
    GpuRaycastOptions options;
};

// The scene rendered once per count: the samples, then each kind.
Result<std::vector<Pixel>> countPixels(GpuVolume& gpu, const Scene& scene) {
    VOLFOCUS_TRY(auto renderer, VolumeRenderer::create());
    VOLFOCUS_TRY(auto target, RenderTarget::create(kWidth, kHeight));
    auto pass = [&](GpuRaycastOptions counting) -> Result<std::vector<long long>> {
        VOLFOCUS_TRY(renderer.render(gpu, scene.params, target, counting));
        VOLFOCUS_TRY(auto image, target.read());
        return countsPerPixel(image);
    };
    GpuRaycastOptions counting = scene.options;
    counting.countSamples = true;
    VOLFOCUS_TRY(auto samples, pass(counting));
    std::vector<Pixel> pixels(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) pixels[i].samples = samples[i];
    counting.countSamples = false;
    for (const FetchKind kind : kFetchKinds) {
        counting.countFetches = kind;
        VOLFOCUS_TRY(auto fetches, pass(counting));
        for (std::size_t i = 0; i < fetches.size(); ++i) pixels[i].fetches[kind] = fetches[i];
    }
    return pixels;
}

Result<std::vector<Pixel>> countPixels(const Scene& scene) {
    VOLFOCUS_TRY(auto gpu, GpuVolume::create(glContext().info(), tinyPhantom().volume, scene.volumeOptions));
    return countPixels(gpu, scene);
}

Scene plainScene() {
    Scene s;
    s.params.camera = frameVolume(tinyPhantom().volume.geometry(), Projection::Perspective);
    s.params.transfer = angioTransfer();
    return s;
}

void addEffects(Scene& s, MappingKind mapping) {
    FocusContextParams effects;
    effects.mapping.kind = mapping;
    effects.attenuation.mode = AttenuationMode::Viewpoint;
    effects.highlight.enabled = true;
    const VolumeGeometry& g = tinyPhantom().volume.geometry();
    const FocusRegion& focus = tinyPhantom().defaultFocus;
    const glm::dvec3 centreLps = glm::dvec3(textureToLps(g) * glm::dvec4(focus.centreMm / g.extentMm(), 1.0));
    s.params.effects = *makeFocusContext(effects, *normalizeFocus(focus, g),
                                         viewerDirectionInVolume(g, s.params.camera, centreLps), s.params.raycast.crop);
}

// A rule the counts of every pixel keep, as the shader states it.
struct PixelRule {
    const char* statement;
    std::function<bool(const Pixel&)> holds;
};

struct FetchCase {
    const char* name;
    std::function<Scene()> scene;
    std::vector<PixelRule> rules;
    // Kinds that some pixel must fetch: a rule such as "volume = samples"
    // says nothing where nothing is sampled, or a kind nowhere read.
    std::vector<FetchKind> fetchedSomewhere;
};

const PixelRule kOneVoxelReadPerSample{"volume = samples",
                                       [](const Pixel& p) { return p[FetchKind::Volume] == p.samples; }};
const PixelRule kOneClassificationPerSample{"transfer = samples",
                                            [](const Pixel& p) { return p[FetchKind::Transfer] == p.samples; }};
PixelRule none(FetchKind kind) {
    static const std::map<FetchKind, const char*> statements = {
        {FetchKind::Gradient, "gradient = 0"},  {FetchKind::EffectLut, "effect-lut = 0"},
        {FetchKind::Jacobian, "jacobian = 0"},  {FetchKind::BodyMask, "body-mask = 0"},
        {FetchKind::LeapGrid, "leap-grid = 0"},
    };
    return {statements.at(kind), [kind](const Pixel& p) { return p[kind] == 0; }};
}

const FetchCase kFetchCases[] = {
    // Unshaded, no effects, no body mask, empty space skipped: a sample
    // reads its voxel and classifies it, and the leaps read their map.
    {"Plain",
     plainScene,
     {kOneVoxelReadPerSample, kOneClassificationPerSample, none(FetchKind::Gradient), none(FetchKind::EffectLut),
      none(FetchKind::Jacobian), none(FetchKind::BodyMask)},
     {FetchKind::Volume, FetchKind::LeapGrid}},
    {"PlainWithoutLeaps",
     [] {
         Scene s = plainScene();
         s.options.blockLeaping = false;
         return s;
     },
     {kOneVoxelReadPerSample, kOneClassificationPerSample, none(FetchKind::LeapGrid)},
     {FetchKind::Volume}},
    // Lit on the fly: six neighbours per sample that composites anything
    // (aSeg > 0), so a multiple of 6 and never more than 6 per sample; the
    // sample's own read stays one.
    {"ShadedOnTheFly",
     [] {
         Scene s = plainScene();
         s.params.lighting = Lighting{};
         return s;
     },
     {kOneVoxelReadPerSample,
      kOneClassificationPerSample,
      {"gradient = 6 x composited samples <= 6 x samples",
       [](const Pixel& p) { return p[FetchKind::Gradient] % 6 == 0 && p[FetchKind::Gradient] <= 6 * p.samples; }},
      none(FetchKind::Jacobian),
      none(FetchKind::EffectLut)},
     {FetchKind::Gradient}},
    // With every value faintly opaque every sample composites, so every
    // sample is lit; the first segment of an unjittered ray is a full step,
    // and only its last, cut at the exit, may be too short to add opacity.
    {"ShadedEverythingVisible",
     [] {
         Scene s = plainScene();
         s.params.transfer = everythingFaintlyVisible();
         s.params.raycast.jitter = false;
         s.params.lighting = Lighting{};
         return s;
     },
     {{"gradient = 6 x samples, or 6 x (samples - 1)",
       [](const Pixel& p) {
           return p[FetchKind::Gradient] == 6 * p.samples ||
                  (p.samples > 0 && p[FetchKind::Gradient] == 6 * (p.samples - 1));
       }}},
     {FetchKind::Gradient}},
    // The body mask is read for each sample whose classification shows
    // anything (opacity or colour), here every sample, unless the sub-block
    // (MIP: block) whose leap code the ray read last is wholly inside the
    // body and the sample's cell overlaps it (TheSubBlocksInsideTheBody...
    // below).
    {"BodyMaskEverythingVisible",
     [] {
         Scene s = plainScene();
         s.params.transfer = everythingFaintlyVisible();
         s.params.bodyMask = &phantomBodyMask();
         return s;
     },
     {kOneVoxelReadPerSample,
      kOneClassificationPerSample,
      {"body-mask <= samples", [](const Pixel& p) { return p[FetchKind::BodyMask] <= p.samples; }}},
     {FetchKind::BodyMask}},
    // Without leaps no leap code is read: every sample reads the mask.
    {"BodyMaskEverythingVisibleWithoutLeaps",
     [] {
         Scene s = plainScene();
         s.params.transfer = everythingFaintlyVisible();
         s.params.bodyMask = &phantomBodyMask();
         s.options.blockLeaping = false;
         return s;
     },
     {kOneVoxelReadPerSample,
      kOneClassificationPerSample,
      {"body-mask = samples", [](const Pixel& p) { return p[FetchKind::BodyMask] == p.samples; }}},
     {FetchKind::BodyMask}},
    {"BodyMaskAngiography",
     [] {
         Scene s = plainScene();
         s.params.bodyMask = &phantomBodyMask();
         return s;
     },
     {kOneVoxelReadPerSample,
      {"body-mask <= samples", [](const Pixel& p) { return p[FetchKind::BodyMask] <= p.samples; }}},
     {FetchKind::BodyMask}},
    // A MIP is never lit; each leap test reads the block's largest value and
    // classifies it, one leap-grid and one transfer fetch.
    {"MipLit",
     [] {
         Scene s = plainScene();
         s.params.raycast.mode = CompositeMode::Mip;
         s.params.lighting = Lighting{};
         return s;
     },
     {kOneVoxelReadPerSample,
      {"transfer = samples + leap-grid",
       [](const Pixel& p) { return p[FetchKind::Transfer] == p.samples + p[FetchKind::LeapGrid]; }},
      none(FetchKind::Gradient)},
     {FetchKind::LeapGrid}},
    // All effects under the volume lens, lit, as the product draws them:
    // the formulas evaluated, the mapping's Jacobian included, read nothing.
    {"LensEffectsShadedFromTheFormulas",
     [] {
         Scene s = plainScene();
         addEffects(s, MappingKind::VolumeLens);
         s.params.lighting = Lighting{};
         return s;
     },
     {kOneVoxelReadPerSample, kOneClassificationPerSample, none(FetchKind::EffectLut), none(FetchKind::Jacobian)},
     {FetchKind::Gradient, FetchKind::LeapGrid}},
    // The same read from the LUTs (GpuRaycastOptions::directEffects off) at
    // every point (no support skipping), one segment per step (no adaptive
    // step, no refinement) and no leaps: the LUTs are read at the ray's
    // entry and at each sample's segment end, 3 texels each, and again with
    // the 3 slopes for each lit sample's Jacobian, where the gradient reads 6.
    {"LensEffectsShadedEveryLutRead",
     [] {
         Scene s = plainScene();
         addEffects(s, MappingKind::VolumeLens);
         s.params.lighting = Lighting{};
         s.params.raycast.adaptiveStep = false;
         s.params.raycast.refinePieces = 1;
         s.options.directEffects = false;
         s.options.emptySpaceSkipping = false;
         s.options.effectSupportSkipping = false;
         return s;
     },
     {kOneVoxelReadPerSample,
      kOneClassificationPerSample,
      none(FetchKind::LeapGrid),
      {"jacobian = gradient / 2", [](const Pixel& p) { return 2 * p[FetchKind::Jacobian] == p[FetchKind::Gradient]; }},
      {"effect-lut = 3 (samples + 1) + jacobian, a ray that samples nothing 0 or 3",
       [](const Pixel& p) {
           const long long segmentEnds = p[FetchKind::EffectLut] - p[FetchKind::Jacobian];
           return p.samples > 0 ? segmentEnds == 3 * (p.samples + 1) : segmentEnds == 0 || segmentEnds == 3;
       }}},
     {FetchKind::EffectLut, FetchKind::Jacobian}},
};

// gtest names the case instead of printing its bytes.
void PrintTo(const FetchCase& c, std::ostream* out) { *out << c.name; }

class FetchCountGLTest : public ::testing::TestWithParam<FetchCase> {};

TEST_P(FetchCountGLTest, EveryPixelKeepsTheShadersFetchRules) {
    const FetchCase& c = GetParam();
    auto pixels = countPixels(c.scene());
    ASSERT_TRUE(pixels.ok()) << pixels.error().message;
    long long samples = 0;
    std::map<FetchKind, long long> totals;
    for (const Pixel& p : *pixels) {
        samples += p.samples;
        for (const auto& [kind, n] : p.fetches) totals[kind] += n;
    }
    ASSERT_GT(samples, 0) << c.name << " samples nothing";
    for (const FetchKind kind : c.fetchedSomewhere) EXPECT_GT(totals[kind], 0) << toString(kind) << " is never read";
    for (const PixelRule& rule : c.rules) {
        int broken = 0;
        std::string first;
        for (std::size_t i = 0; i < pixels->size(); ++i) {
            const Pixel& p = (*pixels)[i];
            if (rule.holds(p)) continue;
            if (broken++ == 0) {
                first = format("pixel ({}, {}): {} samples", i % kWidth, i / kWidth, p.samples);
                for (const auto& [kind, n] : p.fetches) first += format(", {} {}", toString(kind), n);
            }
        }
        EXPECT_EQ(broken, 0) << rule.statement << " fails at " << broken << " of " << pixels->size()
                             << " pixels, first at " << first;
    }
}

INSTANTIATE_TEST_SUITE_P(Scenes, FetchCountGLTest, ::testing::ValuesIn(kFetchCases),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

// The gradient texture holds what the six neighbours give: the same samples
// are lit, one texel each instead of six, and only the composited ones.
TEST(FetchCountGLTest, TheGradientTextureReadsOneTexelWhereTheNeighboursReadSix) {
    Scene onTheFly = plainScene();
    onTheFly.params.lighting = Lighting{};
    Scene precomputed = onTheFly;
    precomputed.volumeOptions.precomputedGradients = true;
    auto six = countPixels(onTheFly);
    auto one = countPixels(precomputed);
    ASSERT_TRUE(six.ok() && one.ok());
    long long samples = 0, lit = 0;
    int differing = 0;
    for (std::size_t i = 0; i < six->size(); ++i) {
        const Pixel& a = (*six)[i];
        const Pixel& b = (*one)[i];
        samples += b.samples;
        lit += b[FetchKind::Gradient];
        if (a.samples != b.samples || a[FetchKind::Gradient] != 6 * b[FetchKind::Gradient]) ++differing;
    }
    EXPECT_EQ(differing, 0) << "pixels whose gradient texture reads are not a sixth of the neighbours' reads";
    EXPECT_GT(lit, 0);
    // Transparent samples (brain, scalp) in occupied blocks are not lit.
    EXPECT_LT(lit, samples);
}

// core/EmptySpaceMap.h, BlockRanges::insideBody: the same mask with and
// without its sub-blocks (MIP: blocks) wholly inside the body marked. Marked,
// the rays take the same samples and draw the same picture to the bit, and
// read the mask less.
TEST(FetchCountGLTest, TheSubBlocksInsideTheBodySkipTheirMaskReadsAndChangeNoPixel) {
    const BodyMask& mask = phantomBodyMask();
    const EmptySpaceRanges marked = hideOutsideBody(computeEmptySpaceRanges(tinyPhantom().volume), mask);
    ASSERT_FALSE(marked.subBlocks.insideBody.empty());
    EmptySpaceRanges unmarked = marked;
    unmarked.blocks.insideBody.clear();
    unmarked.subBlocks.insideBody.clear();
    Scene lens = plainScene();
    addEffects(lens, MappingKind::VolumeLens);
    lens.params.lighting = Lighting{};
    Scene everything = plainScene();
    everything.params.transfer = everythingFaintlyVisible();
    Scene mip = plainScene();
    mip.params.raycast.mode = CompositeMode::Mip;
    const std::pair<const char*, Scene> scenes[] = {
        {"angiography", plainScene()}, {"everything visible", everything}, {"lens, all effects", lens}, {"MIP", mip}};
    for (const auto& [name, sceneOfName] : scenes) {
        // A copy the lambda below captures (clang refuses a structured binding there).
        Scene scene = sceneOfName;
        scene.params.bodyMask = &mask;
        auto withMarks = GpuVolume::create(glContext().info(), tinyPhantom().volume);
        auto withoutMarks = GpuVolume::create(glContext().info(), tinyPhantom().volume);
        auto renderer = VolumeRenderer::create();
        auto target = RenderTarget::create(kWidth, kHeight);
        ASSERT_TRUE(withMarks.ok() && withoutMarks.ok() && renderer.ok() && target.ok());
        ASSERT_TRUE(withMarks->prepareBodyMask(mask, marked).ok());
        ASSERT_TRUE(withoutMarks->prepareBodyMask(mask, unmarked).ok());
        const auto picture = [&](GpuVolume& gpu) {
            EXPECT_TRUE(renderer->render(gpu, scene.params, *target, scene.options).ok());
            auto image = target->read();
            EXPECT_TRUE(image.ok());
            return image.ok() ? image->pixels : std::vector<std::uint8_t>{};
        };
        EXPECT_EQ(picture(*withMarks), picture(*withoutMarks)) << name << ": the marks changed a pixel";
        auto fewer = countPixels(*withMarks, scene);
        auto all = countPixels(*withoutMarks, scene);
        ASSERT_TRUE(fewer.ok() && all.ok()) << name;
        long long readsMarked = 0, readsUnmarked = 0;
        int differing = 0;
        for (std::size_t i = 0; i < all->size(); ++i) {
            const Pixel& a = (*all)[i];
            const Pixel& f = (*fewer)[i];
            readsUnmarked += a[FetchKind::BodyMask];
            readsMarked += f[FetchKind::BodyMask];
            if (a.samples != f.samples || f[FetchKind::BodyMask] > a[FetchKind::BodyMask]) ++differing;
        }
        EXPECT_EQ(differing, 0) << name << ": pixels whose samples differ or that read the mask more";
        EXPECT_GT(readsUnmarked, 0) << name;
        EXPECT_LT(readsMarked, readsUnmarked) << name;
    }
}

TEST(FetchCountGLTest, CountingSamplesAndFetchesInOnePassIsRefusedNamingTheKind) {
    auto gpu = GpuVolume::create(glContext().info(), tinyPhantom().volume);
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(8, 8);
    ASSERT_TRUE(gpu.ok() && renderer.ok() && target.ok());
    const auto r = renderer->render(*gpu, plainScene().params, *target,
                                    {.countSamples = true, .countFetches = FetchKind::Gradient});
    ASSERT_FALSE(r.ok());
    EXPECT_NE(r.error().message.find("the samples and the gradient fetches in one pass"), std::string::npos)
        << r.error().message;
}

}  // namespace
}  // namespace volfocus::test
