// The bands a refinement draws per frame (synthetic times: no wall clock).

#include "core/RefinementBands.h"

#include <gtest/gtest.h>

#include <vector>

namespace volfocus {
namespace {

// Draws frames until done with `budgetMs` each, where a row costs
// `msOfRow(row)`; returns the rows drawn in each frame and checks that the
// bands tile the picture in order.
std::vector<int> refine(RefinementBands& bands, int rows, double budgetMs, double (*msOfRow)(int)) {
    bands.start(rows);
    std::vector<int> perFrame;
    int expectedFirst = 0;
    for (int frame = 0; !bands.done() && frame < 10000; ++frame) {
        double left = budgetMs;
        int drawn = 0;
        for (int n = 0;; ++n) {
            const RowBand band = bands.next(left, n);
            if (band.count == 0) break;
            EXPECT_EQ(band.first, expectedFirst);
            double ms = 0.0;
            for (int r = band.first; r < band.first + band.count; ++r) ms += msOfRow(r);
            bands.rendered(band, ms);
            expectedFirst += band.count;
            drawn += band.count;
            left -= ms;
        }
        perFrame.push_back(drawn);
    }
    EXPECT_EQ(expectedFirst, rows);
    return perFrame;
}

TEST(RefinementBandsTest, EvenRowsFillEachFrameToItsBudget) {
    RefinementBands bands;
    // 1080 rows of 4 ms (4.3 s in one shot), 25 ms a frame: 6 rows a frame
    // once timed, and no frame over its budget but the first (a 64th,
    // untimed): 16 rows, 64 ms.
    const std::vector<int> frames = refine(bands, 1080, 25.0, [](int) { return 4.0; });
    EXPECT_EQ(frames.front(), 16);
    for (std::size_t f = 1; f + 1 < frames.size(); ++f) EXPECT_EQ(frames[f], 6) << "frame " << f;
    // A second picture starts from the time per row it measured.
    const std::vector<int> again = refine(bands, 1080, 25.0, [](int) { return 4.0; });
    EXPECT_EQ(again.front(), 6);
}

TEST(RefinementBandsTest, CheapRowsBeforeDearOnesGrowTheBandsOnlyTwofold) {
    RefinementBands bands;
    // Empty sky (0.01 ms a row) above a head (4 ms a row) from row 300.
    bands.start(1080);
    double worstFrameMs = 0.0;
    while (!bands.done()) {
        double left = 25.0, spent = 0.0;
        for (int n = 0;; ++n) {
            const RowBand band = bands.next(left, n);
            if (band.count == 0) break;
            double ms = 0.0;
            for (int r = band.first; r < band.first + band.count; ++r) ms += r < 300 ? 0.01 : 4.0;
            bands.rendered(band, ms);
            left -= ms;
            spent += ms;
        }
        worstFrameMs = std::max(worstFrameMs, spent);
    }
    // The band that crosses into the head holds at most a 64th of the
    // picture, 16 rows; by the sky's time per row it would be thousands.
    EXPECT_LE(worstFrameMs, 25.0 + 1080 / RefinementBands::kBandShare * 4.0) << worstFrameMs;
}

TEST(RefinementBandsTest, AFastGpuFinishesInOneFrame) {
    RefinementBands bands;
    const std::vector<int> frames = refine(bands, 1080, 25.0, [](int) { return 0.0; });
    EXPECT_EQ(frames.size(), 1u);
}

TEST(RefinementBandsTest, AFixedRowCountIsTheSameOnAnyMachine) {
    RefinementBands bands;
    bands.start(100);
    std::vector<RowBand> drawn;
    while (!bands.done()) {
        const RowBand band = bands.nextRows(30);
        bands.rendered(band, 1e3 * static_cast<double>(drawn.size()));  // any time
        drawn.push_back(band);
    }
    ASSERT_EQ(drawn.size(), 4u);
    EXPECT_EQ(drawn[3].first, 90);
    EXPECT_EQ(drawn[3].count, 10);
}

TEST(RefinementBandsTest, AnEmptyPictureIsDone) {
    RefinementBands bands;
    bands.start(0);
    EXPECT_TRUE(bands.done());
    EXPECT_EQ(bands.next(25.0, 0).count, 0);
}

}  // namespace
}  // namespace volfocus
