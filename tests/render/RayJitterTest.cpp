// The ray start jitter (core/RayModel.h, rayStartJitter): a
// fraction of a step, spread evenly over [0, 1) and between neighbours, so
// that the wood-grain rings become noise a small neighbourhood averages out.
#include "core/RayModel.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>

namespace volfocus::test {
namespace {

TEST(RayJitterTest, IsAFractionOfAStepSpreadEvenly) {
    std::array<int, 10> histogram{};
    constexpr int n = 256;
    for (int y = 0; y < n; ++y) {
        for (int x = 0; x < n; ++x) {
            const double j = rayStartJitter(x, y);
            ASSERT_GE(j, 0.0) << x << ", " << y;
            ASSERT_LT(j, 1.0) << x << ", " << y;
            ++histogram[static_cast<std::size_t>(j * 10.0)];
        }
    }
    for (std::size_t b = 0; b < histogram.size(); ++b) {
        EXPECT_NEAR(histogram[b], n * n / 10, n * n / 50) << "bin " << b;
    }
}

TEST(RayJitterTest, NeighboursDifferAndBlocksAverageToHalfAStep) {
    // Every 3 x 3 block of pixels averages close to 0.5, the property that
    // makes the noise vanish at a distance; white noise would not.
    double worst = 0.0;
    double neighbourDifference = 0.0;
    int count = 0;
    for (int y = 1; y < 200; y += 3) {
        for (int x = 1; x < 200; x += 3) {
            double sum = 0.0;
            for (int v = -1; v <= 1; ++v)
                for (int u = -1; u <= 1; ++u) sum += rayStartJitter(x + u, y + v);
            worst = std::max(worst, std::abs(sum / 9.0 - 0.5));
            neighbourDifference += std::abs(rayStartJitter(x + 1, y) - rayStartJitter(x, y)) +
                                   std::abs(rayStartJitter(x, y + 1) - rayStartJitter(x, y));
            count += 2;
        }
    }
    EXPECT_LT(worst, 0.2);
    EXPECT_GT(neighbourDifference / count, 0.25);
}

TEST(RayJitterTest, LargeScreensDoNotWrapIntoAPattern) {
    // 8K pixels: the 32-bit products wrap, the values must stay spread.
    double sum = 0.0;
    for (int x = 7000; x < 8192; ++x) sum += rayStartJitter(x, 4321);
    EXPECT_NEAR(sum / 1192.0, 0.5, 0.05);
}

}  // namespace
}  // namespace volfocus::test
