#include "kiosk/ui/CaseSelection.h"

#include <algorithm>
#include <utility>

namespace volfocus::ui {

const CaseTile* CaseSelection::selectedTile() const {
    if (selected_ < 0 || selected_ >= static_cast<int>(cases_.size())) return nullptr;
    return &cases_[static_cast<std::size_t>(selected_)];
}

TileGrid CaseSelection::grid(const ScreenLayout& layout) const {
    return caseTiles(layout, static_cast<int>(cases_.size()), firstRow_);
}

std::optional<int> CaseSelection::caseAt(const ScreenLayout& layout, glm::dvec2 point) const {
    const TileGrid g = grid(layout);
    for (std::size_t i = 0; i < g.tiles.size(); ++i)
        if (g.tiles[i].contains(point)) return g.first + static_cast<int>(i);
    return std::nullopt;
}

void CaseSelection::select(const std::string& id, const ScreenLayout& layout) {
    // The last case with the id: a library case may share a built-in phantom's.
    for (std::size_t i = 0; i < cases_.size(); ++i)
        if (cases_[i].id == id) selected_ = static_cast<int>(i);
    scroll(layout);
}

void CaseSelection::step(glm::ivec2 steps, const ScreenLayout& layout) {
    const int count = static_cast<int>(cases_.size());
    if (count == 0) return;
    selected_ = std::clamp(selected_ + steps.x - steps.y * grid(layout).columns, 0, count - 1);
    scroll(layout);
}

std::optional<int> CaseSelection::indexOf(const std::string& id) const {
    for (std::size_t i = 0; i < cases_.size(); ++i)
        if (cases_[i].id == id) return static_cast<int>(i);
    return std::nullopt;
}

bool CaseSelection::change(std::vector<CaseTile> cases, const ScreenLayout& layout) {
    const bool had = selectedTile() != nullptr;
    const std::vector<CaseTile> before = std::exchange(cases_, std::move(cases));
    const std::size_t at = static_cast<std::size_t>(selected_);
    std::optional<int> next = had ? indexOf(before[at].id) : std::nullopt;
    const bool removed = had && !next;
    for (std::size_t i = at + 1; removed && !next && i < before.size(); ++i) next = indexOf(before[i].id);
    for (std::size_t i = at; removed && !next && i-- > 0;) next = indexOf(before[i].id);
    selected_ = next.value_or(0);
    scroll(layout);
    return removed;
}

void CaseSelection::scroll(const ScreenLayout& layout) {
    const int count = static_cast<int>(cases_.size());
    const TileGrid g = caseTiles(layout, count);
    const int row = selected_ / g.columns;
    const int lastRow = std::max(0, (count - 1) / g.columns);
    firstRow_ = std::clamp(firstRow_, row - g.rows + 1, row);
    firstRow_ = std::clamp(firstRow_, 0, std::max(0, lastRow - g.rows + 1));
}

}  // namespace volfocus::ui
