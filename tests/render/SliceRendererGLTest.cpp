// The slice views against the CPU reference and the radiological convention.
#include "RenderTestSupport.h"

#include "core/CtaPhantom.h"
#include "render/RenderTarget.h"
#include "render/SliceRenderer.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

constexpr int kSize = 64;

Result<Image> renderGpu(const Volume& volume, const SliceRenderParams& params) {
    auto gpu = GpuVolume::create(glContext().info(), volume);
    if (!gpu) return gpu.error();
    auto renderer = SliceRenderer::create();
    if (!renderer) return renderer.error();
    auto target = RenderTarget::create(kSize, kSize);
    if (!target) return target.error();
    if (auto r = renderer->render(*gpu, params, *target); !r) return r.error();
    return target->read();
}

std::optional<FocusContext> lensAroundAneurysm(bool highlight) {
    const CtaPhantom& p = tinyPhantom();
    FocusContextParams fp;
    fp.mapping.kind = MappingKind::Bifocal;
    fp.highlight.enabled = highlight;
    auto focus = normalizeFocus(p.defaultFocus, p.volume.geometry());
    if (!focus) return std::nullopt;
    auto context = makeFocusContext(fp, *focus, glm::dvec3(0.0, -1.0, 0.0));
    if (!context) return std::nullopt;
    return *context;
}

struct SliceCase {
    const char* name;
    SliceOrientation orientation;
    bool effects;
};

const SliceCase kCases[] = {
    {"Axial", SliceOrientation::Axial, false},           {"Coronal", SliceOrientation::Coronal, false},
    {"Sagittal", SliceOrientation::Sagittal, false},     {"AxialBifocal", SliceOrientation::Axial, true},
    {"CoronalBifocal", SliceOrientation::Coronal, true}, {"SagittalBifocal", SliceOrientation::Sagittal, true},
};

class SliceRendererGLTest : public ::testing::TestWithParam<SliceCase> {};

TEST_P(SliceRendererGLTest, MatchesTheCpuReference) {
    const SliceCase& c = GetParam();
    const CtaPhantom& p = tinyPhantom();
    SliceRenderParams params;
    params.view = frameSlice(p.volume.geometry(), c.orientation, p.aneurysmCentreLps);
    params.transfer.colour = {100.0, 700.0};
    if (c.effects) {
        params.effects = lensAroundAneurysm(true);
        ASSERT_TRUE(params.effects.has_value());
    }
    auto gpu = renderGpu(p.volume, params);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto reference = renderReferenceSlice(p.volume, params, kSize, kSize);
    ASSERT_TRUE(reference.ok()) << reference.error().message;
    writeImage(std::string("slice-") + c.name, *gpu);
    // One sample per pixel on both sides: what differs is float against
    // double at voxel edges, and the LUTs against the exact ramp and effects.
    EXPECT_TRUE(matchesReference(std::string("slice-") + c.name, *gpu, *reference,
                                 {0.004, 0.06, "float32 and LUTs against double at sharp bone edges"}));
}

INSTANTIATE_TEST_SUITE_P(Views, SliceRendererGLTest, ::testing::ValuesIn(kCases),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

// A colour map in the thesis' .lut form over the volume's value range:
// transparent below 300 HU, bone and contrast red and opaque above.
std::vector<glm::vec4> redAbove300Hu(const Volume& volume) {
    const HuRange range = volume.huRange();
    std::vector<glm::vec4> entries(256);
    for (std::size_t i = 0; i < entries.size(); ++i) {
        const double hu = range.min + (range.max - range.min) * static_cast<double>(i) / 255.0;
        entries[i] = hu > 300.0 ? glm::vec4(1.0f, 0.2f, 0.1f, 1.0f) : glm::vec4(0.0f, 0.0f, 0.0f, 0.0f);
    }
    return entries;
}

TEST(SliceColourMapGLTest, MatchesTheCpuReference) {
    const CtaPhantom& p = tinyPhantom();
    for (const bool effects : {false, true}) {
        SliceRenderParams params;
        params.view = frameSlice(p.volume.geometry(), SliceOrientation::Axial, p.aneurysmCentreLps);
        params.transfer.colour = {100.0, 700.0};
        params.colourMap = redAbove300Hu(p.volume);
        if (effects) {
            params.effects = lensAroundAneurysm(true);
            ASSERT_TRUE(params.effects.has_value());
        }
        auto gpu = renderGpu(p.volume, params);
        ASSERT_TRUE(gpu.ok()) << gpu.error().message;
        auto reference = renderReferenceSlice(p.volume, params, kSize, kSize);
        ASSERT_TRUE(reference.ok()) << reference.error().message;
        const std::string name = effects ? "slice-colour-map-bifocal" : "slice-colour-map";
        writeImage(name, *gpu);
        EXPECT_TRUE(
            matchesReference(name, *gpu, *reference,
                             {0.006, 0.1, "float32 and LUTs against double; the map's edge at 300 HU is sharp"}));
    }
}

// What a user checks: bone turns the map's red, the soft tissue the map
// leaves transparent keeps the grey of the window.
TEST(SliceColourMapGLTest, ColoursWhatTheMapShowsAndLeavesTheRestGrey) {
    const CtaPhantom& p = tinyPhantom();
    SliceRenderParams params;
    params.view = frameSlice(p.volume.geometry(), SliceOrientation::Axial, p.aneurysmCentreLps);
    params.transfer.colour = {100.0, 700.0};  // 300 HU shows as grey 0.79
    auto grey = renderGpu(p.volume, params);
    params.colourMap = redAbove300Hu(p.volume);
    auto mapped = renderGpu(p.volume, params);
    ASSERT_TRUE(grey.ok() && mapped.ok());
    int red = 0, bone = 0;
    for (int y = 0; y < kSize; ++y) {
        for (int x = 0; x < kSize; ++x) {
            const std::uint8_t* g = grey->row(y) + x * 4;
            const std::uint8_t* m = mapped->row(y) + x * 4;
            if (g[0] < 170) {
                for (int c = 0; c < 3; ++c) EXPECT_NEAR(m[c], g[c], 2) << "soft tissue at (" << x << ", " << y << ")";
            } else if (g[0] > 235) {
                ++bone;
                EXPECT_GT(m[0] - m[1], 150) << "bone at (" << x << ", " << y << ") is not red";
            }
            if (m[0] - m[1] > 150) ++red;
        }
    }
    EXPECT_GT(bone, 20) << "the slice must cut bone";
    EXPECT_GE(red, bone);
}

// The phantom's left half gets a bright marker; in axial and coronal views
// it must appear on screen right, in sagittal views anterior on screen left.
TEST(SliceConventionGLTest, PatientLeftIsOnScreenRightAndAnteriorOnSagittalLeft) {
    const glm::ivec3 n(32, 32, 32);
    std::vector<int16_t> voxels(static_cast<std::size_t>(n.x * n.y * n.z), -1000);
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                // i grows to the patient's left, j to posterior, k to superior.
                const bool left = i >= 24, anterior = j < 8, superior = k >= 24;
                if (left || anterior || superior) voxels[static_cast<std::size_t>(i + n.x * (j + n.y * k))] = 1000;
            }
    auto volume = Volume::create(makeAxisAlignedGeometry(n, glm::dvec3(1.0)), std::move(voxels));
    ASSERT_TRUE(volume.ok());
    const glm::dvec3 centre = volumeCentreLps(volume->geometry());
    auto brightAt = [&](SliceOrientation o, int x, int y) {
        SliceRenderParams params;
        params.view = frameSlice(volume->geometry(), o, centre);
        params.transfer.colour = {0.0, 100.0};
        auto image = renderGpu(*volume, params);
        EXPECT_TRUE(image.ok());
        return image.ok() && image->row(y)[x * 4] > 128;
    };
    const int lo = 6, hi = kSize - 7, mid = kSize / 2;
    // Axial (from the feet): left on the right, anterior at the top.
    EXPECT_TRUE(brightAt(SliceOrientation::Axial, hi, mid + 10));
    EXPECT_FALSE(brightAt(SliceOrientation::Axial, lo, mid + 10));
    EXPECT_TRUE(brightAt(SliceOrientation::Axial, mid - 10, lo));
    EXPECT_FALSE(brightAt(SliceOrientation::Axial, mid - 10, hi));
    // Coronal (from the front): left on the right, superior at the top.
    EXPECT_TRUE(brightAt(SliceOrientation::Coronal, hi, mid + 10));
    EXPECT_FALSE(brightAt(SliceOrientation::Coronal, lo, mid + 10));
    EXPECT_TRUE(brightAt(SliceOrientation::Coronal, mid - 10, lo));
    // Sagittal (from the left): anterior on the left, superior at the top.
    EXPECT_TRUE(brightAt(SliceOrientation::Sagittal, lo, mid + 10));
    EXPECT_FALSE(brightAt(SliceOrientation::Sagittal, hi, mid + 10));
    EXPECT_TRUE(brightAt(SliceOrientation::Sagittal, mid + 10, lo));
    EXPECT_FALSE(brightAt(SliceOrientation::Sagittal, mid + 10, hi));

    const EdgeLetters axial = sliceEdgeLetters(SliceOrientation::Axial);
    EXPECT_EQ(axial.left + axial.right + axial.top + axial.bottom, "RLAP");
    const EdgeLetters coronal = sliceEdgeLetters(SliceOrientation::Coronal);
    EXPECT_EQ(coronal.left + coronal.right + coronal.top + coronal.bottom, "RLSI");
    const EdgeLetters sagittal = sliceEdgeLetters(SliceOrientation::Sagittal);
    EXPECT_EQ(sagittal.left + sagittal.right + sagittal.top + sagittal.bottom, "APSI");
}

}  // namespace
}  // namespace volfocus::test
