#include "core/FocusContext.h"
#include "core/EffectLut.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

NormalizedFocus cubeFocus(glm::dvec3 c, double h) {
    NormalizedFocus f;
    for (int a = 0; a < 3; ++a) f.axis[a] = {c[a], h};
    return f;
}

FocusContext make(const FocusContextParams& p, const NormalizedFocus& f, glm::dvec3 gaze) {
    auto c = makeFocusContext(p, f, gaze);
    EXPECT_TRUE(c.ok()) << (c.ok() ? "" : c.error().message);
    return c.ok() ? *c : FocusContext{};
}

TEST(FocusContextTest, LensIsContinuousAcrossTheFacesOfItsBox) {
    // 6.8 multiplies each axis' offset by the other axes' masks. With a binary
    // mask the image tears where a line leaves the lens box through a face of
    // another axis; the smooth lens weight makes the crossing continuous.
    FocusContextParams p;
    p.mapping = {MappingKind::VolumeLens, 4.0, 0, 0.25};
    const FocusContext ctx = make(p, cubeFocus({0.5, 0.5, 0.5}, 0.06), {0, 0, 1});
    const double h = 1e-5;
    double maxJump = 0.0;
    // March along y at an x inside the magnified region, through the y faces.
    for (double y = 0.2; y < 0.8; y += h) {
        const auto a = evaluateEffects(ctx, glm::dvec3(0.55, y, 0.5));
        const auto b = evaluateEffects(ctx, glm::dvec3(0.55, y + h, 0.5));
        maxJump = std::max(maxJump, std::abs(b.original.x - a.original.x));
    }
    EXPECT_LT(maxJump, 50 * h);
}

TEST(FocusContextTest, LensLeavesEverythingOutsideItsBoxUntouched) {
    FocusContextParams p;
    p.mapping = {MappingKind::VolumeLens, 4.0, 0, 0.25};
    const FocusContext ctx = make(p, cubeFocus({0.5, 0.5, 0.5}, 0.06), {0, 0, 1});
    const glm::dvec3 outside(0.55, 0.9, 0.5);
    const auto s = evaluateEffects(ctx, outside);
    EXPECT_DOUBLE_EQ(s.original.x, outside.x);
    EXPECT_DOUBLE_EQ(s.original.y, outside.y);
    const auto centre = evaluateEffects(ctx, glm::dvec3(0.52, 0.5, 0.5));
    EXPECT_NEAR(centre.original.x, 0.5 + 0.02 / 4.0, 1e-12) << "uniform magnification inside";
}

TEST(FocusContextTest, GazeAlongOneAxisAttenuatesOnlyThatAxis) {
    FocusContextParams p;
    p.attenuation = {AttenuationMode::Viewpoint, EffectFunction::Linear, 8.0, 0.0};
    for (int axis = 0; axis < 3; ++axis) {
        glm::dvec3 gaze(0.0);
        gaze[axis] = -250.0;  // viewer 250 mm away on the low side
        const FocusContext ctx = make(p, cubeFocus({0.5, 0.5, 0.5}, 0.1), gaze);
        glm::dvec3 front(0.5), side(0.5);
        front[axis] = 0.1;
        side[(axis + 1) % 3] = 0.1;
        EXPECT_LT(evaluateEffects(ctx, front).attenuation, 0.01) << "axis " << axis;
        EXPECT_EQ(evaluateEffects(ctx, side).attenuation, 1.0) << "axis " << axis;
    }
}

TEST(FocusContextTest, ViewerOnTheFocusCentreAttenuatesNothing) {
    FocusContextParams p;
    p.attenuation = {AttenuationMode::Viewpoint, EffectFunction::Linear, 8.0, 0.0};
    const FocusContext ctx = make(p, cubeFocus({0.5, 0.5, 0.5}, 0.1), {0, 0, 0});
    EXPECT_EQ(ctx.gaze, glm::dvec3(0.0));
    EXPECT_EQ(evaluateEffects(ctx, glm::dvec3(0.05, 0.05, 0.05)).attenuation, 1.0);
}

TEST(FocusContextTest, CombinedValuesAreProductsOverTheAxes) {
    FocusContextParams p;
    p.mapping = {MappingKind::Bifocal, 2.0, 0, 0.25};
    p.attenuation = {AttenuationMode::Distance, EffectFunction::Linear, 8.0, 0.0};
    p.highlight = {true, EffectFunction::Linear, false, {0, 1, 0}};
    const FocusContext ctx = make(p, cubeFocus({0.5, 0.5, 0.5}, 0.1), {0, 0, 1});
    const glm::dvec3 x(0.1, 0.5, 0.9);
    const auto s = evaluateEffects(ctx, x);
    double atten = 1, lite = 1;
    for (int a = 0; a < 3; ++a) {
        const auto t = evaluateAxis(ctx, a, x[a]);
        atten *= t.attenuation;
        lite *= t.highlight;
        EXPECT_NEAR(s.original[a], inverseMap(ctx.axes[a], x[a]), 1e-15);
    }
    EXPECT_DOUBLE_EQ(s.attenuation, atten);
    EXPECT_DOUBLE_EQ(s.highlight, lite);
}

TEST(FocusContextTest, RejectsBadParametersOfAnyEffect) {
    FocusContextParams p;
    p.highlight.colour = {0, 1, -1};
    EXPECT_FALSE(makeFocusContext(p, cubeFocus({0.5, 0.5, 0.5}, 0.1), {0, 0, 1}).ok());
    FocusContextParams q;
    EXPECT_FALSE(makeFocusContext(q, cubeFocus({0.5, 0.5, 0.5}, 0.1), {NAN, 0, 1}).ok());
}

}  // namespace
}  // namespace volfocus

namespace volfocus {
namespace {

// The hard volumes of DESIGN.md: 1, 2 and 3 voxels along an axis, with
// 0.45 x 0.45 x 5 mm voxels, focus regions set in millimetres at voxel
// centres, faces and a fraction of a voxel inside; every mapping, with every
// effect on, exact and through the LUT.
TEST(FocusContextTest, ThinAnisotropicVolumesGiveFiniteMonotonicEffects) {
    const glm::dvec3 spacing(0.45, 0.45, 5.0);
    const MappingParams mappings[] = {{MappingKind::None, 1, 0, 0.25},
                                      {MappingKind::Bifocal, 10, 0, 0.25},
                                      {MappingKind::Fisheye, 1, 20, 0.25},
                                      {MappingKind::VolumeLens, 50, 0, 0.05}};
    int checked = 0;
    for (int slices : {1, 2, 3}) {
        const auto g = makeAxisAlignedGeometry({64, 64, slices}, spacing);
        const double depth = slices * spacing.z;
        for (double zMm : {0.0, 0.3 * 5.0, depth / 2, depth - 0.3 * 5.0, depth}) {
            for (double halfMm : {0.0, 1.0, 5.0, 50.0}) {
                auto focus = normalizeFocus({{14.4, 14.4, zMm}, glm::dvec3(halfMm)}, g);
                ASSERT_TRUE(focus.ok()) << focus.error().message;
                for (const auto& mapping : mappings) {
                    FocusContextParams p;
                    p.mapping = mapping;
                    p.attenuation = {AttenuationMode::Viewpoint, EffectFunction::Linear, 30.0, 0.9};
                    p.highlight = {true, EffectFunction::Cubic, false, {1, 0, 0}};
                    auto ctx = makeFocusContext(p, *focus, {0.0, 0.0, -1.0});
                    ASSERT_TRUE(ctx.ok()) << ctx.error().message;
                    auto lut = buildEffectLut(*ctx, kDefaultEffectLutSize);
                    ASSERT_TRUE(lut.ok());
                    double previousZ = -1.0;
                    for (int i = 0; i <= 1000; ++i) {
                        const double z = i / 1000.0;
                        const glm::dvec3 at(0.5, 0.5, z);
                        for (const auto& s : {evaluateEffects(*ctx, at), evaluateFromLut(*lut, at, 8)}) {
                            for (double v : {s.original.x, s.original.y, s.original.z, s.attenuation, s.highlight}) {
                                ASSERT_TRUE(std::isfinite(v));
                                ASSERT_GE(v, 0.0);
                                ASSERT_LE(v, 1.0);
                            }
                        }
                        const double oz = evaluateEffects(*ctx, at).original.z;
                        ASSERT_GE(oz, previousZ) << slices << " slices, z = " << z;
                        previousZ = oz;
                    }
                    EXPECT_EQ(evaluateEffects(*ctx, glm::dvec3(0.5, 0.5, 0.0)).original.z, 0.0);
                    EXPECT_EQ(evaluateEffects(*ctx, glm::dvec3(0.5, 0.5, 1.0)).original.z, 1.0);
                    ++checked;
                }
            }
        }
    }
    EXPECT_EQ(checked, 3 * 5 * 4 * 4);
}

TEST(FocusContextTest, NonFiniteCoordinatesGiveFiniteEffects) {
    FocusContextParams p;
    p.mapping = {MappingKind::Fisheye, 1, 3, 0.25};
    p.attenuation = {AttenuationMode::Distance, EffectFunction::Linear, 8, 0.0};
    NormalizedFocus f;
    for (auto& a : f.axis) a = {0.5, 0.1};
    const auto ctx = makeFocusContext(p, f, {1, 0, 0});
    ASSERT_TRUE(ctx.ok());
    const auto lut = buildEffectLut(*ctx, 64);
    ASSERT_TRUE(lut.ok());
    for (double bad : {double(NAN), double(INFINITY), -double(INFINITY), -3.0, 7.0}) {
        const glm::dvec3 at(bad, 0.5, bad);
        for (const auto& s : {evaluateEffects(*ctx, at), evaluateFromLut(*lut, at)}) {
            EXPECT_TRUE(std::isfinite(s.original.x) && std::isfinite(s.original.z)) << bad;
            EXPECT_TRUE(std::isfinite(s.attenuation) && std::isfinite(s.highlight)) << bad;
        }
    }
}

}  // namespace
}  // namespace volfocus
