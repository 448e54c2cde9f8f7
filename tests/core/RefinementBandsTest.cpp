// The pieces a refinement draws per frame (synthetic times: no wall clock).

#include "core/RefinementBands.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace volfocus {
namespace {

constexpr int kWidth = 1920, kHeight = 1080;
constexpr int kBand = RefinementBands::kBandRows, kSpan = RefinementBands::kSpanColumns;

using PixelMs = double (*)(int x, int y);

double msOf(RefinePiece p, PixelMs msOfPixel) {
    double ms = 0.0;
    for (int y = p.y; y < p.y + p.height; ++y)
        for (int x = p.x; x < p.x + p.width; ++x) ms += msOfPixel(x, y);
    return ms;
}

// Rows of `ms` each, their pixels alike.
constexpr double rowOf(double ms) { return ms / kWidth; }

struct Frame {
    int firstRow = 0;
    std::int64_t pixels = 0;
    double ms = 0.0;
};

// Frames of 25 ms with pieces of up to the whole frame, and of 12.5 ms.
constexpr RefineBudget kFrame{.ms = 25.0, .pieceMs = 25.0};
constexpr RefineBudget kHalves{.ms = 25.0, .pieceMs = 12.5};

// Draws frames of `budget` until done and checks that the pieces tile the
// picture once, in order, cut on the bands and spans (the pixel blocks a
// GPU shades together): whole bands, or a span of one band.
std::vector<Frame> refine(RefinementBands& bands, RefineBudget budget, PixelMs msOfPixel) {
    bands.start(kWidth, kHeight);
    std::vector<int> drawn(static_cast<std::size_t>(kWidth) * kHeight, 0);
    std::vector<Frame> frames;
    std::int64_t before = 0;
    for (int f = 0; !bands.done() && f < 100000; ++f) {
        Frame frame;
        for (int n = 0;; ++n) {
            const RefinePiece p = bands.next(budget, frame.ms, n);
            if (p.pixels() == 0) break;
            if (n == 0) frame.firstRow = p.y;
            EXPECT_EQ(p.y % kBand, 0);
            EXPECT_EQ(p.x % kSpan, 0);
            EXPECT_TRUE(p.width == kWidth || p.height == std::min(kBand, kHeight - p.y)) << p.x << "," << p.y;
            EXPECT_TRUE(p.x + p.width == kWidth || p.width % kSpan == 0) << p.x << "," << p.y;
            for (int y = p.y; y < p.y + p.height; ++y)
                for (int x = p.x; x < p.x + p.width; ++x) ++drawn[static_cast<std::size_t>(y) * kWidth + x];
            const double ms = msOf(p, msOfPixel);
            bands.rendered(p, ms);
            EXPECT_EQ(bands.pixelsDone(), before + p.pixels()) << "in order, from the bottom left";
            before = bands.pixelsDone();
            frame.pixels += p.pixels();
            frame.ms += ms;
        }
        frames.push_back(frame);
    }
    EXPECT_EQ(std::count(drawn.begin(), drawn.end(), 1), static_cast<std::ptrdiff_t>(drawn.size()))
        << "every pixel drawn once";
    return frames;
}

TEST(RefinementBandsTest, EvenPixelsFillEachFrameToItsBudget) {
    RefinementBands bands;
    // Rows of 4 ms (4.3 s in one shot), 25 ms a frame. The first piece, not
    // yet timed, is one span of a band; the frame goes on by its time.
    const std::vector<Frame> frames = refine(bands, kFrame, [](int, int) { return rowOf(4.0); });
    // Each frame fills its budget to within a span of a band.
    const double spanMs = 4.0 * kBand * kSpan / kWidth;
    for (std::size_t f = 0; f + 1 < frames.size(); ++f) {
        EXPECT_LE(frames[f].ms, 25.0 + 1e-9) << "frame " << f;
        EXPECT_GT(frames[f].ms, 25.0 - 2 * spanMs) << "frame " << f;
    }
    // A second picture starts from the time per pixel it measured.
    const std::vector<Frame> again = refine(bands, kFrame, [](int, int) { return rowOf(4.0); });
    EXPECT_LE(again.front().ms, 25.0 + 1e-9);
}

// A new view (a case shown, the kiosk's panes drawn anew) knows nothing of
// its pixels: its first piece is the smallest, so that a head that fills
// the top of the picture is not taken a 64th at a time untimed.
TEST(RefinementBandsTest, TheFirstPieceUntimedIsOneSpanOfABand) {
    RefinementBands bands;
    bands.start(kWidth, kHeight);
    const RefinePiece first = bands.next(kFrame, 0.0, 0);
    EXPECT_EQ(first.pixels(), kBand * kSpan);
    // Rows of 800 ms: the span takes 213 ms, then the frame has no room left.
    const double spanMs = rowOf(800.0) * kBand * kSpan;
    bands.rendered(first, spanMs);
    EXPECT_EQ(bands.next(kFrame, spanMs, 1).pixels(), 0);
}

TEST(RefinementBandsTest, CheapSkyBelowTheHeadDoesNotTakeAllTheHeadInOnePiece) {
    RefinementBands bands;
    // Empty sky (0.01 ms a row) below a head (4 ms a row) from row 300.
    const std::vector<Frame> frames =
        refine(bands, kFrame, [](int, int y) { return y < 300 ? rowOf(0.01) : rowOf(4.0); });
    // The piece that crosses into the head holds at most a 64th of the
    // picture, 16 rows; by the sky's time per pixel it would be all.
    double worst = 0.0;
    for (const Frame& f : frames) worst = std::max(worst, f.ms);
    EXPECT_LE(worst, 25.0 + kHeight / RefinementBands::kPieceShare * 4.0) << worst;
}

TEST(RefinementBandsTest, TheSkyBesideTheHeadIsNotTakenForIt) {
    RefinementBands bands;
    // The left half sky (a span of a band 0.03 ms), the right half the head
    // (1 ms). Each span is predicted by the band below, and a piece that
    // spans both is timed as a whole: the head's spans then look cheaper
    // than they are. Once the profile has seen two bands, a frame overruns
    // by its last piece's error only, here at most half a piece (30.5 ms).
    // By the last piece's time per pixel alone, a piece begun in the sky
    // would run on into the head: up to a 64th of the picture, 130 ms.
    const std::vector<Frame> frames = refine(bands, kHalves, [](int x, int) { return x < 960 ? 1e-4 : 4e-3; });
    for (std::size_t f = 0; f < frames.size(); ++f) {
        if (frames[f].firstRow < 16 + 2 * kBand) continue;
        EXPECT_LE(frames[f].ms, kHalves.ms + kHalves.pieceMs / 2) << "frame " << f;
    }
}

struct DearRowsCase {
    const char* name;
    double rowMs;
};

// Rows of 80 ms: a band of 4 rows would take 320 ms, a span of 128 columns
// 21.3 ms, and a frame of 25 ms holds one. Rows of 800 ms: a span takes
// 213 ms, and still each frame draws one, not none.
const DearRowsCase kDearRows[] = {{"ASpanFits", 80.0}, {"NoSpanFits", 800.0}};

TEST(RefinementBandsTest, WhereNoBandFitsEachFrameDrawsOneSpan) {
    for (const DearRowsCase& c : kDearRows) {
        static double rowMs;
        rowMs = c.rowMs;
        RefinementBands bands;
        const std::vector<Frame> frames = refine(bands, kFrame, [](int, int) { return rowOf(rowMs); });
        // The first piece, untimed, is a span too: 15 spans a band.
        const int spansPerBand = (kWidth + kSpan - 1) / kSpan;
        EXPECT_EQ(frames.size(), static_cast<std::size_t>(kHeight / kBand * spansPerBand)) << c.name;
        for (std::size_t f = 0; f < frames.size(); ++f) {
            EXPECT_TRUE(frames[f].pixels == kBand * kSpan || frames[f].pixels == kBand * (kWidth % kSpan))
                << c.name << " frame " << f << ": " << frames[f].pixels;
        }
    }
}

TEST(RefinementBandsTest, AFastGpuFinishesInOneFrame) {
    RefinementBands bands;
    EXPECT_EQ(refine(bands, kFrame, [](int, int) { return 0.0; }).size(), 1u);
}

struct FixedRowsCase {
    const char* name;
    int width, height, rows;
    std::vector<RefinePiece> pieces;
};

const FixedRowsCase kFixedRows[] = {
    // Whole bands: 30 rows' pixels are 7 bands, and the 16 rows left one piece.
    {"WholeBands", 64, 100, 30, {{0, 0, 64, 28}, {0, 28, 64, 28}, {0, 56, 64, 28}, {0, 84, 64, 16}}},
    // A row's pixels fit no band of 4, nor a span of it: a span of 128
    // columns a frame, then the 44 left; the last band has 2 rows.
    {"SpansOfABand",
     300,
     6,
     1,
     {{0, 0, 128, 4}, {128, 0, 128, 4}, {256, 0, 44, 4}, {0, 4, 128, 2}, {128, 4, 128, 2}, {256, 4, 44, 2}}},
};

TEST(RefinementBandsTest, AFixedRowCountIsTheSameOnAnyMachine) {
    for (const FixedRowsCase& c : kFixedRows) {
        RefinementBands bands;
        bands.start(c.width, c.height);
        std::vector<RefinePiece> drawn;
        while (!bands.done() && drawn.size() < 100) {
            const RefinePiece p = bands.nextRows(c.rows);
            bands.rendered(p, 1e3 * static_cast<double>(drawn.size()));  // any time
            drawn.push_back(p);
        }
        ASSERT_EQ(drawn.size(), c.pieces.size()) << c.name;
        for (std::size_t i = 0; i < drawn.size(); ++i) {
            const RefinePiece& a = drawn[i];
            const RefinePiece& e = c.pieces[i];
            EXPECT_TRUE(a.x == e.x && a.y == e.y && a.width == e.width && a.height == e.height)
                << c.name << " piece " << i << ": " << a.x << "," << a.y << " " << a.width << "x" << a.height;
        }
    }
}

TEST(RefinementBandsTest, AnEmptyPictureIsDone) {
    RefinementBands bands;
    bands.start(kWidth, 0);
    EXPECT_TRUE(bands.done());
    EXPECT_EQ(bands.next({}, 0.0, 0).pixels(), 0);
    bands.start(0, kHeight);
    EXPECT_TRUE(bands.done());
}

}  // namespace
}  // namespace volfocus
