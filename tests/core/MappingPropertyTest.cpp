// Property tests over the hard-case grid of MappingGrid.h (about 2000
// parameter sets): every inverse mapping is finite, stays in [0,1], is
// monotonic and Lipschitz-continuous, fixes 0 and 1, and round-trips with its
// forward; float agrees with double within a stated bound.

#include "MappingGrid.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus {
namespace {

constexpr int kSamples = 20001;

double displayedAt(int i) { return static_cast<double>(i) / (kSamples - 1); }

// Runs `check` on every case of the grid; a failure names its case.
template <typename Check>
void forEveryCase(Check check) {
    const auto grid = test::mappingGrid();
    ASSERT_GT(grid.size(), 1000u);
    for (const auto& c : grid) {
        auto m = makeAxisMapping(c.params, c.focus);
        ASSERT_TRUE(m.ok()) << c.name << ": " << m.error().message;
        SCOPED_TRACE(c.name);
        check(c, *m);
        if (::testing::Test::HasFailure()) return;
    }
}

TEST(MappingPropertyTest, InverseIsFiniteInRangeAndMonotonic) {
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        double previous = -1.0;
        for (int i = 0; i < kSamples; ++i) {
            const double x = inverseMap(m, displayedAt(i));
            ASSERT_TRUE(std::isfinite(x)) << "x' = " << displayedAt(i);
            ASSERT_GE(x, 0.0) << "x' = " << displayedAt(i);
            ASSERT_LE(x, 1.0) << "x' = " << displayedAt(i);
            ASSERT_GE(x, previous) << "not monotonic at x' = " << displayedAt(i);
            previous = x;
        }
    });
}

TEST(MappingPropertyTest, EdgesStayFixed) {
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        EXPECT_EQ(inverseMap(m, 0.0), 0.0);
        EXPECT_EQ(inverseMap(m, 1.0), 1.0);
        EXPECT_EQ(inverseMap(m, 0.0f), 0.0f);
        EXPECT_EQ(inverseMap(m, 1.0f), 1.0f);
        EXPECT_EQ(forwardMap(m, 0.0), 0.0);
        EXPECT_EQ(forwardMap(m, 1.0), 1.0);
    });
}

TEST(MappingPropertyTest, InverseIsLipschitzContinuous) {
    // A tear shows as a jump far larger than the slope bound allows over one
    // small step; the bound is how hard context may be squeezed.
    forEveryCase([](const test::MappingCase& c, const AxisMapping& m) {
        const double bound = test::inverseSlopeBound(c.params) * (1.0 + 1e-6);
        const double h = displayedAt(1);
        for (int i = 1; i < kSamples; ++i) {
            const double jump = inverseMap(m, displayedAt(i)) - inverseMap(m, displayedAt(i - 1));
            ASSERT_LE(jump, bound * h + 1e-12) << "jump at x' = " << displayedAt(i);
        }
    });
}

TEST(MappingPropertyTest, ForwardInvertsInverse) {
    // Tolerance 1e-9: the lens forward is a bisection, the rest closed forms.
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        for (int i = 0; i < kSamples; i += 7) {
            const double xd = displayedAt(i);
            ASSERT_NEAR(forwardMap(m, inverseMap(m, xd)), xd, 1e-9) << "x' = " << xd;
            ASSERT_NEAR(inverseMap(m, forwardMap(m, xd)), xd, 1e-9) << "x = " << xd;
        }
    });
}

TEST(MappingPropertyTest, FloatAgreesWithDouble) {
    // What a shader evaluating the formulas in highp float gets: within
    // 4e-6 of double, i.e. 0.002 voxel on a 512-voxel axis.
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        for (int i = 0; i < kSamples; ++i) {
            const auto xf = static_cast<float>(displayedAt(i));
            const double exact = inverseMap(m, static_cast<double>(xf));
            ASSERT_NEAR(static_cast<double>(inverseMap(m, xf)), exact, 4e-6) << "x' = " << xf;
            ASSERT_TRUE(std::isfinite(mappingMask(m, xf)));
        }
    });
}

TEST(MappingPropertyTest, FocusIntervalMapsToDisplayedInterval) {
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        EXPECT_NEAR(forwardMap(m, m.focusMin), m.displayedMin, 1e-9);
        EXPECT_NEAR(forwardMap(m, m.focusMax), m.displayedMax, 1e-9);
        EXPECT_LE(m.displayedMin, m.centre);
        EXPECT_GE(m.displayedMax, m.centre);
        EXPECT_NEAR(inverseMap(m, m.centre), m.centre, 1e-12) << "the focus centre is a fixed point";
    });
}

TEST(MappingPropertyTest, MaskStaysInUnitRangeAndOffsetIsConsistent) {
    forEveryCase([](const test::MappingCase&, const AxisMapping& m) {
        for (int i = 0; i < kSamples; i += 3) {
            const double xd = displayedAt(i);
            const double w = mappingMask(m, xd);
            ASSERT_GE(w, 0.0);
            ASSERT_LE(w, 1.0);
            ASSERT_NEAR(xd - mappingOffset(m, xd), inverseMap(m, xd), 1e-12);
        }
    });
}

TEST(MappingPropertyTest, ContextIsNeverSqueezedBelowTheMinimumScale) {
    // The clamp that repairs eq. 5.3.1.1 at the edges: what is left of the
    // context on each side keeps at least kMinContextScale of its length.
    forEveryCase([](const test::MappingCase& c, const AxisMapping& m) {
        if (c.params.kind != MappingKind::Bifocal) return;
        EXPECT_GE(m.displayedMin, kMinContextScale * m.focusMin * (1 - 1e-12));
        EXPECT_GE(1.0 - m.displayedMax, kMinContextScale * (1.0 - m.focusMax) * (1 - 1e-12));
        EXPECT_GE(m.magnificationMinus, 1.0);
        EXPECT_LE(m.magnificationMinus, c.params.magnification);
        EXPECT_GE(m.magnificationPlus, 1.0);
        EXPECT_LE(m.magnificationPlus, c.params.magnification);
    });
}

}  // namespace
}  // namespace volfocus
