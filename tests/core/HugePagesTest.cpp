#include "core/HugePages.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>

namespace volfocus {
namespace {

struct BufferCase {
    const char* name;
    std::size_t count;
};

// Below, at and well above the size that gets the advice, and sizes that
// are not whole huge pages (the advice covers only the pages inside).
constexpr BufferCase kBuffers[] = {
    {"empty", 0},
    {"oneElement", 1},
    {"justBelowTheAdvice", kHugePageAdviceBytes / sizeof(std::int16_t) - 1},
    {"theAdviceSize", kHugePageAdviceBytes / sizeof(std::int16_t)},
    {"aFullPhantomSliceStackOddSized", (std::size_t{512} * 512 * 183) + 3},
};

TEST(HugePagesTest, ZeroedVectorsHoldZerosAndFilledVectorsTheirValueAtEverySize) {
    for (const BufferCase& c : kBuffers) {
        SCOPED_TRACE(c.name);
        const auto zeros = zeroedVector<std::int16_t>(c.count);
        ASSERT_EQ(zeros.size(), c.count);
        EXPECT_TRUE(std::all_of(zeros.begin(), zeros.end(), [](std::int16_t v) { return v == 0; }));
        const auto filled = filledVector<float>(c.count, -7.5f);
        ASSERT_EQ(filled.size(), c.count);
        EXPECT_TRUE(std::all_of(filled.begin(), filled.end(), [](float v) { return v == -7.5f; }));
    }
}

TEST(HugePagesTest, AdviceOnRangesWithoutAWholeHugePageIsHarmless) {
    std::vector<std::uint8_t> small(100, 9);
    adviseHugePages(small.data(), small.size());
    adviseHugePages(small.data(), 0);
    EXPECT_TRUE(std::all_of(small.begin(), small.end(), [](std::uint8_t v) { return v == 9; }));
}

}  // namespace
}  // namespace volfocus
