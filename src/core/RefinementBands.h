#pragma once
// The full-quality 3D view drawn over several frames, in bands of rows,
// each frame drawing what fits its budget, so that the devices are read
// between the bands and no input waits behind the whole picture. A ray's
// pixel does not depend on the band it is drawn in, so the finished picture
// is the one-shot one.

namespace volfocus {

struct RowBand {
    int first = 0;  // rows from the bottom of the target, as GL counts them
    int count = 0;  // 0: none this frame
};

// How much of the picture a frame may draw.
struct RefineBudget {
    // Live: the frame's time for the bands. An input waits for them, the
    // rest of the frame and its own frame at the interaction level (40 ms):
    // within 100 ms where the rest takes 15 ms; and the picture finishes
    // in (45 + 15) / 45 = 1.33 times its one-shot time.
    double ms = 45.0;
    // > 0: exactly this many rows a frame, whatever they take, so that
    // headless runs (the fixed clock) and tests draw the same frames on any
    // machine; a picture's row count or more finishes it in one frame.
    int rowsPerFrame = 0;
};

class RefinementBands {
public:
    // A new picture of `rows` rows, from its first.
    void start(int rows);
    bool done() const { return next_ >= rows_; }
    int rows() const { return rows_; }
    int rowsDone() const { return next_; }

    // The band to draw next with `budgetMs` of the frame left, after
    // `bandsThisFrame` bands: by the time per row the last band took, as
    // many rows as fit, but at most twice the last band's and a
    // kBandShare-th of the picture (rows cost unevenly: a band of cheap rows
    // above the head must not predict the rows through it), and none when
    // not one row fits and the frame has drawn a band already.
    RowBand next(double budgetMs, int bandsThisFrame) const;
    // By the count, whatever the time (RefineBudget::rowsPerFrame).
    RowBand nextRows(int rows) const;
    // A band was drawn, in `ms`.
    void rendered(RowBand band, double ms);

    // The largest band, and the first when none has been timed yet: a 64th
    // of the picture, 17 rows at 1080 (68 ms where the one-shot picture
    // takes 4.3 s, llvmpipe's lens), which a GPU draws in well under a
    // millisecond.
    static constexpr int kBandShare = 64;

private:
    int rows_ = 0, next_ = 0;
    int lastCount_ = 0;      // rows of the last band drawn, kept across pictures; 0 before the first
    double msPerRow_ = 0.0;  // its time per row
};

}  // namespace volfocus
