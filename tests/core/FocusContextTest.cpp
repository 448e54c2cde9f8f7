#include "core/FocusContext.h"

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

} // namespace
} // namespace volfocus
