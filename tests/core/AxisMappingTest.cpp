#include "core/AxisMapping.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

AxisMapping make(MappingParams p, AxisFocus f) {
    auto m = makeAxisMapping(p, f);
    EXPECT_TRUE(m.ok()) << (m.ok() ? "" : m.error().message);
    return m.ok() ? *m : AxisMapping{};
}

TEST(AxisMappingTest, BifocalMatchesTheThesisWhereTheThesisHolds) {
    // Focus well inside: 5.3.1.1 applies unchanged.
    const double xf = 0.4, s = 0.05, mag = 2.5;
    const AxisMapping m = make({MappingKind::Bifocal, mag, 0, 0.25}, {xf, s});
    EXPECT_FALSE(m.magnificationClamped(mag));
    const double lo = xf - mag * s, hi = xf + mag * s;
    const double scaleMinus = lo / (xf - s);
    const double scalePlus = (1 - hi) / (1 - (xf + s));
    for (double x : {0.0, 0.1, 0.25, 0.27, 0.3, 0.4, 0.45, 0.52, 0.6, 0.9, 1.0}) {
        double expected;
        if (x < lo) expected = x / scaleMinus;
        else if (x > hi) expected = 1 - (1 - x) / scalePlus;
        else expected = (x - xf + mag * xf) / mag;
        EXPECT_NEAR(inverseMap(m, x), expected, 1e-12) << "x' = " << x;
    }
}

TEST(AxisMappingTest, BifocalClampsTheMagnificationOfASideThatDoesNotFit) {
    // mag * s = 0.5 would pass the low edge (x_f = 0.2): eq. 5.3.1.1's scale
    // factor would be negative. The low side gets what fits, the high side all.
    const AxisMapping m = make({MappingKind::Bifocal, 5.0, 0, 0.25}, {0.2, 0.1});
    EXPECT_TRUE(m.magnificationClamped(5.0));
    EXPECT_NEAR(m.magnificationMinus, (0.2 - kMinContextScale * 0.1) / 0.1, 1e-12);
    EXPECT_DOUBLE_EQ(m.magnificationPlus, 5.0);
    EXPECT_NEAR(m.displayedMin, kMinContextScale * 0.1, 1e-12);
}

TEST(AxisMappingTest, FocusTouchingTheEdgeIsNotMagnifiedTowardsIt) {
    const AxisMapping m = make({MappingKind::Bifocal, 3.0, 0, 0.25}, {0.0, 0.1});
    EXPECT_DOUBLE_EQ(m.displayedMin, 0.0);
    EXPECT_DOUBLE_EQ(m.magnificationPlus, 3.0);
    EXPECT_NEAR(inverseMap(m, 0.15), 0.05, 1e-12);
}

TEST(AxisMappingTest, FisheyeMatchesTheThesisFormula) {
    const double xf = 0.3, d = 1.5;
    const AxisMapping m = make({MappingKind::Fisheye, 1, d, 0.25}, {xf, 0.0});
    for (double x : {0.05, 0.2, 0.29, 0.31, 0.6, 0.95}) {
        const double expected =
            x < xf ? xf - xf * (xf - x) / (xf + d * x) : xf + (1 - xf) * (x - xf) / (1 - xf + d * (1 - x));
        EXPECT_NEAR(inverseMap(m, x), expected, 1e-12) << "x' = " << x;
    }
}

TEST(AxisMappingTest, FisheyeMagnifiesByOnePlusDAtTheFocalPoint) {
    const AxisMapping m = make({MappingKind::Fisheye, 1, 4.0, 0.25}, {0.5, 0.0});
    const double h = 1e-6;
    EXPECT_NEAR((inverseMap(m, 0.5 + h) - inverseMap(m, 0.5 - h)) / (2 * h), 1.0 / 5.0, 1e-5);
}

TEST(AxisMappingTest, LensMagnifiesTheFocusRegionUniformlyAndLeavesTheRestAlone) {
    const double xf = 0.5, s = 0.05, mag = 3.0, t = 0.25;
    const AxisMapping m = make({MappingKind::VolumeLens, mag, 0, t}, {xf, s});
    EXPECT_NEAR(m.displayedMax, xf + mag * s, 1e-12);
    EXPECT_NEAR(m.lensMax, xf + mag * s * (1 + t), 1e-12);
    EXPECT_NEAR(inverseMap(m, xf + mag * s), xf + s, 1e-12) << "the boxed region ends magnified";
    EXPECT_NEAR(inverseMap(m, 0.52), xf + 0.02 / mag, 1e-12);
    EXPECT_DOUBLE_EQ(inverseMap(m, 0.8), 0.8);
    EXPECT_DOUBLE_EQ(mappingMask(m, 0.8), 0.0);
    EXPECT_DOUBLE_EQ(mappingMask(m, 0.52), 1.0);
    // In the ring: x = x' - w (x' - x_mag) with the C1 weight (1 - lambda^2)^2.
    const double x = xf + mag * s * (1 + t / 2);
    const double w = (1 - 0.25) * (1 - 0.25);
    const double magnified = xf + (x - xf) / mag;
    EXPECT_NEAR(inverseMap(m, x), x - w * (x - magnified), 1e-12);
    EXPECT_NEAR(mappingMask(m, x), w, 1e-12);
}

TEST(AxisMappingTest, MagnificationOneIsTheIdentityForEveryKind) {
    for (MappingKind k : {MappingKind::Bifocal, MappingKind::VolumeLens}) {
        const AxisMapping m = make({k, 1.0, 0, 0.25}, {0.3, 0.1});
        for (double x = 0; x <= 1.0; x += 0.01) EXPECT_NEAR(inverseMap(m, x), x, 1e-12);
    }
    const AxisMapping f = make({MappingKind::Fisheye, 1.0, 0.0, 0.25}, {0.3, 0.1});
    for (double x = 0; x <= 1.0; x += 0.01) EXPECT_NEAR(inverseMap(f, x), x, 1e-12);
}

struct BadParams {
    const char* name;
    MappingParams params;
    AxisFocus focus;
    const char* messagePart;
};

class AxisMappingRejectsTest : public ::testing::TestWithParam<BadParams> {};

TEST_P(AxisMappingRejectsTest, WithASentenceNamingTheValue) {
    auto m = makeAxisMapping(GetParam().params, GetParam().focus);
    ASSERT_FALSE(m.ok());
    EXPECT_NE(m.error().message.find(GetParam().messagePart), std::string::npos) << m.error().message;
}

INSTANTIATE_TEST_SUITE_P(
    BadInput, AxisMappingRejectsTest,
    ::testing::Values(
        BadParams{"MagnificationBelowOne", {MappingKind::Bifocal, 0.5, 0, 0.25}, {0.5, 0.1}, "magnification is 0.5"},
        BadParams{"MagnificationNaN", {MappingKind::Bifocal, NAN, 0, 0.25}, {0.5, 0.1}, "magnification is nan"},
        BadParams{"MagnificationHuge", {MappingKind::Bifocal, 1e9, 0, 0.25}, {0.5, 0.1}, "between 1 and 1000"},
        BadParams{"NegativeDistortion", {MappingKind::Fisheye, 1, -1, 0.25}, {0.5, 0.1}, "distortion factor is -1"},
        BadParams{"ZeroLensTransition", {MappingKind::VolumeLens, 2, 0, 0}, {0.5, 0.1}, "lens transition is 0"},
        BadParams{"CentreOutside", {MappingKind::Bifocal, 2, 0, 0.25}, {1.5, 0.1}, "centre in [0, 1]"},
        BadParams{"NegativeHalfSize", {MappingKind::Bifocal, 2, 0, 0.25}, {0.5, -0.1}, "half-size of 0 or more"},
        BadParams{"InfiniteCentre", {MappingKind::None, 2, 0, 0.25}, {INFINITY, 0.1}, "centre in [0, 1]"}),
    [](const auto& p) { return std::string(p.param.name); });

}  // namespace
}  // namespace volfocus
