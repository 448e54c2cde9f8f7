#include "core/EffectLut.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

FocusContext context(MappingKind kind, AttenuationMode atten = AttenuationMode::Off, glm::dvec3 gaze = {0, 0, 1}) {
    FocusContextParams p;
    p.mapping = {kind, 2.5, 1.5, 0.25};
    p.attenuation = {atten, EffectFunction::Quadratic, 8.0, 0.0};
    p.highlight = {true, EffectFunction::Linear, false, {0, 1, 0}};
    NormalizedFocus f;
    f.axis[0] = {0.4, 0.08};
    f.axis[1] = {0.5, 0.05};
    f.axis[2] = {0.7, 0.1};
    auto c = makeFocusContext(p, f, gaze);
    EXPECT_TRUE(c.ok());
    return *c;
}

EffectLut build(const FocusContext& c, int size, LutFormat format = LutFormat::Float32) {
    auto lut = buildEffectLut(c, size, format);
    EXPECT_TRUE(lut.ok()) << (lut.ok() ? "" : lut.error().message);
    return *lut;
}

// Max |LUT inverse - analytic inverse| along x, in voxels of a 512 axis.
double maxErrorVoxels(const EffectLut& lut, const FocusContext& c, int subtexelBits = 0) {
    double worst = 0;
    for (int i = 0; i <= 20000; ++i) {
        const double x = i / 20000.0;
        const double u = lutTextureCoordinate(lut.size, x);
        const double viaLut = x - sampleLut(lut, 0, u, subtexelBits).x;
        worst = std::max(worst, std::abs(viaLut - inverseMap(c.axes[0], x)));
    }
    return worst * 512;
}

TEST(EffectLutTest, VolumeFacesAreExactTexels) {
    for (auto kind : {MappingKind::Bifocal, MappingKind::Fisheye, MappingKind::VolumeLens}) {
        const FocusContext c = context(kind);
        const EffectLut lut = build(c, 64);
        for (double e : {0.0, 1.0}) {
            const auto s = evaluateFromLut(lut, glm::dvec3(e), 8);
            EXPECT_EQ(s.original, glm::dvec3(e)) << toString(kind);
        }
    }
}

TEST(EffectLutTest, TexelsHoldTheAnalyticEffectAtTheirPositions) {
    const FocusContext c = context(MappingKind::Bifocal, AttenuationMode::Distance);
    const EffectLut lut = build(c, 101);
    for (int a = 0; a < 3; ++a) {
        for (int i = 0; i < 101; ++i) {
            const double x = i / 100.0;
            const auto t = evaluateAxis(c, a, x);
            const glm::dvec4 s = sampleLut(lut, a, lutTextureCoordinate(101, x));
            EXPECT_NEAR(s.x, t.offset, 1e-7);
            EXPECT_NEAR(s.z, t.attenuation, 1e-7);
            EXPECT_NEAR(s.w, t.highlight, 1e-7);
        }
    }
}

TEST(EffectLutTest, SamplerFiltersLinearlyAndClampsToTheEdge) {
    EffectLut lut;
    lut.size = 2;
    lut.texels[0] = {glm::vec4(0.0f), glm::vec4(1.0f)};
    EXPECT_DOUBLE_EQ(sampleLut(lut, 0, 0.25).x, 0.0) << "texel 0 centre";
    EXPECT_DOUBLE_EQ(sampleLut(lut, 0, 0.5).x, 0.5);
    EXPECT_DOUBLE_EQ(sampleLut(lut, 0, 0.0).x, 0.0) << "clamped below";
    EXPECT_DOUBLE_EQ(sampleLut(lut, 0, 1.0).x, 1.0) << "clamped above";
    EXPECT_DOUBLE_EQ(sampleLut(lut, 0, 0.25 + 0.5 / 3, 8).x, 85.0 / 256) << "8-bit filter weight";
}

TEST(EffectLutTest, ErrorFallsWithSizeAndTheDefaultStaysWithinAQuarterVoxel) {
    // Not strictly per step: a bifocal kink that happens to fall on a texel
    // costs nothing. Over the range the error must fall.
    for (auto kind : {MappingKind::Bifocal, MappingKind::Fisheye, MappingKind::VolumeLens}) {
        const FocusContext c = context(kind);
        EXPECT_LT(maxErrorVoxels(build(c, 4096), c), maxErrorVoxels(build(c, 64), c)) << toString(kind);
        EXPECT_LT(maxErrorVoxels(build(c, kDefaultEffectLutSize), c), 0.25) << toString(kind);
    }
}

TEST(EffectLutTest, Float16HasAnErrorFloorThatSizeDoesNotRemove) {
    // Half floats step by 2^-13 at the fisheye's offsets of about 0.1-0.2:
    // 0.03 voxel of a 512-voxel axis however many texels there are.
    const FocusContext c = context(MappingKind::Fisheye);
    const double e16 = maxErrorVoxels(build(c, 4096, LutFormat::Float16), c);
    const double e32 = maxErrorVoxels(build(c, 4096, LutFormat::Float32), c);
    EXPECT_GT(e16, 10 * e32);
    EXPECT_GT(e16, 0.5 * maxErrorVoxels(build(c, 1024, LutFormat::Float16), c));
}

TEST(EffectLutTest, Unorm8StoresEachChannelWithinHalfAStepOfItsRange) {
    const FocusContext c = context(MappingKind::Fisheye, AttenuationMode::Distance);
    const EffectLut exact = build(c, 256);
    const EffectLut bytes = build(c, 256, LutFormat::Unorm8);
    for (int a = 0; a < 3; ++a) {
        for (int i = 0; i < 256; ++i) {
            for (int ch = 0; ch < 4; ++ch) {
                const float step = bytes.scale[a][ch] / 255.0f;
                EXPECT_NEAR(bytes.texels[a][static_cast<std::size_t>(i)][ch],
                            exact.texels[a][static_cast<std::size_t>(i)][ch], 0.5f * step + 1e-7f);
            }
        }
    }
}

TEST(EffectLutTest, RefreshingAttenuationAfterACameraTurnEqualsARebuild) {
    FocusContext c = context(MappingKind::Bifocal, AttenuationMode::Viewpoint, {-1, 0, 0});
    EffectLut lut = build(c, 128);
    ASSERT_TRUE(setGaze(c, {0.3, -1, 0.2}).ok());
    refreshAttenuation(lut, c);
    const EffectLut rebuilt = build(c, 128);
    for (int a = 0; a < 3; ++a) EXPECT_EQ(lut.texels[a], rebuilt.texels[a]);
}

TEST(EffectLutTest, RejectsSizesOutsideTheSupportedRange) {
    const FocusContext c = context(MappingKind::None);
    for (int size : {-1, 0, 1, kMaxEffectLutSize + 1}) {
        auto lut = buildEffectLut(c, size);
        ASSERT_FALSE(lut.ok()) << size;
        EXPECT_NE(lut.error().message.find(std::to_string(size) + " texels"), std::string::npos);
    }
}

// Empty space skipping leaps along a ray by a distance in the original volume
// divided by this bound: it must hold between any two displayed points, for
// every mapping and format, as the GPU's 8-bit filter weights read the LUT
// and as a shader evaluating the formulas does.
TEST(EffectLutTest, OriginalSpeedBoundHoldsBetweenAnyTwoDisplayedPoints) {
    struct Case {
        const char* name;
        MappingKind kind;
        LutFormat format;
        bool diagonal;
    };
    const Case cases[] = {
        {"none", MappingKind::None, LutFormat::Float32, true},
        {"bifocal", MappingKind::Bifocal, LutFormat::Float32, true},
        {"fisheye", MappingKind::Fisheye, LutFormat::Float16, true},
        {"volume lens", MappingKind::VolumeLens, LutFormat::Float32, false},
        {"volume lens, 8-bit", MappingKind::VolumeLens, LutFormat::Unorm8, false},
    };
    for (const Case& c : cases) {
        const FocusContext ctx = context(c.kind);
        const EffectLut lut = build(ctx, 1024, c.format);
        const glm::dmat3 bound = originalSpeedBound(lut);
        EXPECT_EQ(bound[0][1] == 0.0 && bound[1][0] == 0.0 && bound[2][0] == 0.0, c.diagonal) << c.name;
        if (c.kind == MappingKind::Bifocal) {
            EXPECT_GT(bound[0][0], 1.2) << "the squeezed context moves faster than the ray";
        }
        unsigned seed = 11;
        auto next = [&] { return (seed = seed * 1103515245u + 12345u) / 4294967296.0; };
        double worstExcess = -1.0;
        for (int trial = 0; trial < 20000; ++trial) {
            const glm::dvec3 p(next(), next(), next());
            const glm::dvec3 q = glm::clamp(p + (glm::dvec3(next(), next(), next()) - 0.5) * 0.1, 0.0, 1.0);
            const glm::dvec3 moved =
                glm::abs(evaluateFromLut(lut, p, 8).original - evaluateFromLut(lut, q, 8).original);
            const glm::dvec3 allowed = bound * glm::abs(p - q);
            for (int a = 0; a < 3; ++a) worstExcess = std::max(worstExcess, moved[a] - allowed[a]);
            // And as a shader evaluating the formulas in float moves it.
            const glm::dvec3 evaluated = glm::abs(
                glm::dvec3(evaluateEffects(ctx, glm::vec3(p)).original - evaluateEffects(ctx, glm::vec3(q)).original));
            for (int a = 0; a < 3; ++a) worstExcess = std::max(worstExcess, evaluated[a] - allowed[a]);
        }
        // What the 8-bit weights add: a step of 1/256 texel at the steepest slope.
        EXPECT_LT(worstExcess, 12.0 / (256.0 * 1023.0)) << c.name;
    }
}

// Between two texels the formulas' slopes can exceed those at the texels;
// kSpeedBoundMargin covers it, checked at 64 points a texel on lenses whose
// rings are 2 to 40 texels wide (the narrowest a focus of a few voxels gets).
TEST(EffectLutTest, OriginalSpeedBoundHoldsForTheFormulasBetweenTexels) {
    for (double halfSize : {0.004, 0.01, 0.05, 0.15}) {
        FocusContextParams p;
        p.mapping = {MappingKind::VolumeLens, 2.5, 1.5, 0.25};
        NormalizedFocus f;
        for (int a = 0; a < 3; ++a) f.axis[a] = {0.45 + 0.05 * a, halfSize};
        auto ctx = makeFocusContext(p, f, {0, 0, 1});
        ASSERT_TRUE(ctx.ok());
        const EffectLut lut = build(*ctx, 1024);
        const glm::dmat3 bound = originalSpeedBound(lut);
        for (int a = 0; a < 3; ++a) {
            double diagonal = 1.0, maskSlope = 0.0, offset = 0.0;
            for (int i = 0; i <= 1023 * 64; ++i) {
                const double x = i / (1023.0 * 64.0);
                const glm::dvec2 slope = axisSlopes(*ctx, a, x);
                diagonal = std::max(diagonal, std::abs(1.0 - slope.x));
                maskSlope = std::max(maskSlope, std::abs(slope.y));
                offset = std::max(offset, std::abs(evaluateAxis(*ctx, a, x).offset));
            }
            EXPECT_LE(diagonal, bound[a][a]) << "half size " << halfSize << ", axis " << a;
            const int b = (a + 1) % 3;
            EXPECT_LE(offset * maskSlope, bound[a][b] * (1.0 + 1e-12))
                << "half size " << halfSize << ", axes " << a << ", " << b;
        }
    }
}

}  // namespace
}  // namespace volfocus
