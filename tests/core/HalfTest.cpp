#include "core/Half.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace volfocus {
namespace {

TEST(HalfTest, EveryHalfRoundTripsExactly) {
    for (uint32_t h = 0; h < 65536; ++h) {
        const auto bits = static_cast<uint16_t>(h);
        const float f = halfToFloat(bits);
        if (std::isnan(f)) {
            EXPECT_TRUE(std::isnan(halfToFloat(floatToHalf(f))));
            continue;
        }
        ASSERT_EQ(floatToHalf(f), bits) << "half 0x" << std::hex << h;
    }
}

TEST(HalfTest, KnownValuesAndRounding) {
    EXPECT_EQ(floatToHalf(1.0f), 0x3c00);
    EXPECT_EQ(floatToHalf(-2.0f), 0xc000);
    EXPECT_EQ(floatToHalf(65504.0f), 0x7bff);
    EXPECT_EQ(floatToHalf(65520.0f), 0x7c00) << "rounds up to infinity";
    EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -24)), 0x0001) << "smallest subnormal";
    EXPECT_EQ(floatToHalf(std::ldexp(1.0f, -25)), 0x0000) << "tie rounds to even zero";
    EXPECT_EQ(floatToHalf(std::ldexp(3.0f, -25)), 0x0002) << "tie rounds to even two";
    EXPECT_EQ(floatToHalf(1.0f + std::ldexp(1.0f, -11)), 0x3c00) << "tie to even";
    EXPECT_EQ(floatToHalf(1.0f + std::ldexp(3.0f, -11)), 0x3c02) << "tie to even, upwards";
    EXPECT_EQ(floatToHalf(std::numeric_limits<float>::infinity()), 0x7c00);
    EXPECT_EQ(roundToHalf(0.5f + 1e-4f), 0.5f) << "half steps by 2^-11 near 0.5";
}

}  // namespace
}  // namespace volfocus
