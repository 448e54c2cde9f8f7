#include "core/RefinementBands.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

void RefinementBands::start(int rows) {
    rows_ = std::max(rows, 0);
    next_ = 0;
}

RowBand RefinementBands::nextRows(int rows) const { return {next_, std::clamp(rows, 0, rows_ - next_)}; }

RowBand RefinementBands::next(double budgetMs, int bandsThisFrame) const {
    const int left = rows_ - next_;
    if (left <= 0) return {next_, 0};
    const int largest = std::max(1, rows_ / kBandShare);
    int rows = largest;
    if (lastCount_ > 0) {
        const double most = std::min(2.0 * lastCount_, static_cast<double>(largest));
        const double fit = msPerRow_ > 0.0 ? std::floor(std::max(budgetMs, 0.0) / msPerRow_) : most;
        rows = static_cast<int>(std::min(fit, most));
    }
    if (rows < 1) rows = bandsThisFrame == 0 ? 1 : 0;
    return {next_, std::min(rows, left)};
}

void RefinementBands::rendered(RowBand band, double ms) {
    if (band.count <= 0) return;
    next_ = std::min(rows_, band.first + band.count);
    lastCount_ = band.count;
    msPerRow_ = std::max(ms, 0.0) / static_cast<double>(band.count);
}

}  // namespace volfocus
