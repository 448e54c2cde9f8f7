#pragma once
// The full-quality 3D view drawn over several frames, in pieces, each frame
// drawing what fits its budget, so that the devices are read between the
// pieces and no input waits behind the whole picture. A ray's pixel does
// not depend on the piece it is drawn in, so the finished picture is the
// one-shot one.
//
// The picture is cut into bands of kBandRows rows, from its bottom row as GL
// counts them; a piece is one or more whole bands, or a span of a band's
// columns, kSpanColumns at a time. A GPU shades pixels in blocks (quads of
// 2 x 2, warps of 8 x 4; llvmpipe blocks of 4 x 4 in tiles of 64 x 64, a
// tile to a thread): a piece cut across a block pays for the whole block,
// and a piece of few tiles leaves threads idle. Bands of one row cost
// llvmpipe 4.9 times a full picture's time per row (38 ms for a 1920-pixel
// row of phantom-tilt with every effect, against 7.7 ms), and refinement
// then took 2.3 times the one-shot picture. The shape was chosen on that
// scene (llvmpipe, 2 cores, 1920 x 938, a second process loading the
// machine; one shot 8.5 s; frames of 45 ms): pieces of 11 ms in bands of 8
// rows and spans of 64 columns took 21.2 s; of 22 ms in bands of 4 rows and
// spans of 64, 128 or 256 columns 15.7, 13.4-17.7 and 13.7 s; of 45 ms,
// 4 x 256, 12.5 s, but a piece took 79 ms. With frames of 200 ms that end
// for input (RefineBudget), spans of 256 columns kept the noisy phantom's
// picture to 1.15 times its one-shot time but a span in its centre took
// 60 ms, past the latency; of 64 columns (one tile, one thread) 1.66
// times; of 128, 1.21 times, no input waiting over 86 ms.

#include <cstdint>
#include <vector>

namespace volfocus {

// A rectangle of the picture's pixels; GL's window coordinates (y from the
// bottom row).
struct RefinePiece {
    int x = 0, y = 0;
    int width = 0, height = 0;  // 0: none this frame
    std::int64_t pixels() const { return static_cast<std::int64_t>(width) * height; }
};

// How much of the picture a frame may draw.
struct RefineBudget {
    // Live: the frame's time for the pieces, and a piece's. The devices are
    // asked between the pieces, and input ends the frame
    // (render/ProgressiveView.h, ViewFrame::inputWaiting), so an input waits
    // for the piece in flight, the rest of its frame (the other panes and
    // the swap: 7 ms at 1920 x 1080 on llvmpipe) and its own frame at the
    // interaction level (40 ms): 72 ms, within 100 ms even where the piece
    // takes twice its prediction (a frame that took input draws one piece:
    // its swap answers it). The frame's budget only sets how often the rest
    // of the frame is paid while nothing moves: 4 % of the time at 200 ms
    // (where the progress bar moves five times a second).
    double ms = 200.0;
    double pieceMs = 25.0;
    // > 0: this many rows' worth of pixels a frame, whatever they take, so
    // that headless runs (the fixed clock) and tests draw the same frames on
    // any machine; a picture's row count or more finishes it in one frame.
    int rowsPerFrame = 0;
};

class RefinementBands {
public:
    // A new picture of `width` x `height` pixels, from its first band.
    void start(int width, int height);
    bool done() const { return y_ >= height_; }
    std::int64_t pixels() const { return static_cast<std::int64_t>(width_) * height_; }
    std::int64_t pixelsDone() const;

    // The piece to draw next in a frame of `budget` that has drawn
    // `piecesThisFrame` pieces in `spentMs`: as many pixels as are
    // predicted to take the budget's pieceMs and the frame has left, at
    // most a kPieceShare-th of the picture or one span (the first piece,
    // untimed, is one span of a band); at least one span in a frame's
    // first piece, and none when not one span fits and the frame has drawn
    // a piece already. A pixel is predicted to cost what the pixels of its
    // span (its kSpanColumns columns) cost in the last piece that covered
    // them: a pixel costs about what the one below it did, and two columns
    // of one row differ by far more (sky beside the head: 0.3 ms against
    // 35 ms a span of phantom-tilt with every effect, llvmpipe). A piece
    // that costs more than predicted overruns the frame by its own error
    // only.
    RefinePiece next(const RefineBudget& budget, double spentMs, int piecesThisFrame) const;
    // By the count, whatever the time (RefineBudget::rowsPerFrame).
    RefinePiece nextRows(int rows) const;
    // A piece was drawn, in `ms`.
    void rendered(RefinePiece piece, double ms);

    static constexpr int kBandRows = 4;
    static constexpr int kSpanColumns = 128;
    // The largest piece: a 64th of the picture, 32,400 pixels at 1920 x
    // 1080 (about 130 ms where the one-shot picture takes 8.3 s, llvmpipe's
    // lens with every effect), which a GPU draws in well under a
    // millisecond. Not the first: untimed, a 64th of the noisy phantom's
    // head took 1.4 s (bench/kiosk/README.md).
    static constexpr int kPieceShare = 64;

private:
    // The piece of at most `pixels` pixels from where the last one ended:
    // whole bands where they fit and the band is not begun, else a span.
    RefinePiece shaped(std::int64_t pixels, bool atLeastOneSpan) const;
    // The predicted time of `rows` rows of columns [x, x + width).
    double predictedMs(int x, int width, int rows) const;
    static std::size_t spanCount(int width) {
        return static_cast<std::size_t>((width + kSpanColumns - 1) / kSpanColumns);
    }

    int width_ = 0, height_ = 0;
    int y_ = 0;  // the first row of the band to draw
    int x_ = 0;  // the first column of it not drawn
    // Per span of columns, the time per pixel of the last piece that covered
    // it; kept across pictures of the same width, empty before the first.
    std::vector<double> spanMsPerPixel_;
};

}  // namespace volfocus
