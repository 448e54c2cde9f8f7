#include "core/RefinementBands.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

void RefinementBands::start(int width, int height) {
    width_ = std::max(width, 0);
    height_ = width_ > 0 ? std::max(height, 0) : 0;
    y_ = 0;
    x_ = 0;
}

std::int64_t RefinementBands::pixelsDone() const {
    if (done()) return pixels();
    return static_cast<std::int64_t>(y_) * width_ + static_cast<std::int64_t>(x_) * std::min(kBandRows, height_ - y_);
}

RefinePiece RefinementBands::shaped(std::int64_t pixels, bool atLeastOneSpan) const {
    if (done()) return {0, y_, 0, 0};
    const int bandHeight = std::min(kBandRows, height_ - y_);
    const std::int64_t bandPixels = static_cast<std::int64_t>(width_) * bandHeight;
    if (x_ == 0 && pixels >= bandPixels) {
        const std::int64_t rows = pixels / width_;
        if (rows >= height_ - y_) return {0, y_, width_, height_ - y_};
        return {0, y_, width_, static_cast<int>(std::max<std::int64_t>(rows / kBandRows * kBandRows, bandHeight))};
    }
    std::int64_t columns = pixels / bandHeight / kSpanColumns * kSpanColumns;
    if (columns == 0 && atLeastOneSpan) columns = kSpanColumns;
    return {x_, y_, static_cast<int>(std::min<std::int64_t>(columns, width_ - x_)), columns > 0 ? bandHeight : 0};
}

double RefinementBands::predictedMs(int x, int width, int rows) const {
    double ms = 0.0;
    for (int c = x; c < x + width;) {
        const int span = c / kSpanColumns;
        const int w = std::min((span + 1) * kSpanColumns, x + width) - c;
        ms += spanMsPerPixel_[static_cast<std::size_t>(span)] * w * rows;
        c += w;
    }
    return ms;
}

RefinePiece RefinementBands::next(const RefineBudget& budget, double spentMs, int piecesThisFrame) const {
    // A 64th of the picture, or a span of a band in a small one.
    const std::int64_t largest = std::max<std::int64_t>(kBandRows * kSpanColumns, pixels() / kPieceShare);
    // Untimed: the smallest piece, one span of a band, which tells the
    // profile what a pixel costs here.
    if (spanMsPerPixel_.size() != spanCount(width_)) return shaped(kBandRows * kSpanColumns, true);
    if (done()) return {0, y_, 0, 0};
    const double left = std::max(budget.ms - spentMs, 0.0);
    const double cap = std::min(left, budget.pieceMs);
    const auto fits = [&](double sum, double ms, std::int64_t pixelsThen) {
        return sum + ms <= cap && pixelsThen <= largest;
    };
    if (x_ == 0) {
        int rows = 0;
        double ms = 0.0;
        while (y_ + rows < height_) {
            const int h = std::min(kBandRows, height_ - y_ - rows);
            const double band = predictedMs(0, width_, h);
            if (!fits(ms, band, static_cast<std::int64_t>(rows + h) * width_)) break;
            ms += band;
            rows += h;
        }
        if (rows > 0) return {0, y_, width_, rows};
    }
    const int bandHeight = std::min(kBandRows, height_ - y_);
    int columns = 0;
    double ms = 0.0;
    while (x_ + columns < width_) {
        const int w = std::min(kSpanColumns, width_ - x_ - columns);
        const double span = predictedMs(x_ + columns, w, bandHeight);
        if (!fits(ms, span, static_cast<std::int64_t>(columns + w) * bandHeight)) break;
        ms += span;
        columns += w;
    }
    if (columns == 0 && piecesThisFrame == 0) columns = std::min(kSpanColumns, width_ - x_);
    return {x_, y_, columns, columns > 0 ? bandHeight : 0};
}

RefinePiece RefinementBands::nextRows(int rows) const {
    return shaped(static_cast<std::int64_t>(std::max(rows, 0)) * width_, rows > 0);
}

void RefinementBands::rendered(RefinePiece piece, double ms) {
    if (piece.pixels() <= 0) return;
    if (piece.x + piece.width >= width_) {
        y_ = std::min(height_, piece.y + piece.height);
        x_ = 0;
    } else {
        x_ = piece.x + piece.width;
    }
    const double msPerPixel = std::max(ms, 0.0) / static_cast<double>(piece.pixels());
    // The first piece timed sets every span: all the profile knows.
    if (spanMsPerPixel_.size() != spanCount(width_)) spanMsPerPixel_.assign(spanCount(width_), msPerPixel);
    for (int span = piece.x / kSpanColumns; span * kSpanColumns < piece.x + piece.width; ++span)
        spanMsPerPixel_[static_cast<std::size_t>(span)] = msPerPixel;
}

}  // namespace volfocus
