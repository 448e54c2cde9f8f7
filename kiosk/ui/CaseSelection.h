#pragma once
// The case select screen's list: the cases as tiles in rows, the highlighted
// one, and how far the rows are scrolled: only as far as keeps the highlight
// in view. The list changes while the kiosk runs (the library is watched):
// the highlight stays on its case, by id, never by index; a removed case
// hands it to the case that slides into its place, else to the one before it.

#include "kiosk/ui/ScreenLayout.h"

#include <glm/vec2.hpp>

#include <optional>
#include <string>
#include <vector>

namespace volfocus::ui {

// A case as the case select screen shows it.
struct CaseTile {
    std::string id;
    std::string patientName, patientId, studyDate, description;
    bool broken = false;  // cannot be opened; `problem` says why
    std::string problem;
    bool hasSession = false;  // a recorded session can be played
    std::string thumbnail;    // a PNG file, empty when the case has none
    // The importer made the slices regular (gantry tilt, variable spacing;
    // io/CaseInfo.h) and what it warned about, in full sentences: the
    // surgeon is told before opening the case.
    bool resampled = false;
    std::vector<std::string> warnings;
    bool operator==(const CaseTile&) const = default;
};

class CaseSelection {
public:
    explicit CaseSelection(std::vector<CaseTile> cases = {}) : cases_(std::move(cases)) {}

    const std::vector<CaseTile>& cases() const { return cases_; }
    int selected() const { return selected_; }  // the highlighted case's index
    const CaseTile* selectedTile() const;       // none when the list is empty
    // The tiles on screen, from the first row in view.
    TileGrid grid(const ScreenLayout& layout) const;
    // The case whose tile on screen holds `point`.
    std::optional<int> caseAt(const ScreenLayout& layout, glm::dvec2 point) const;

    // A tile on screen, clicked.
    void select(int index) { selected_ = index; }
    // The case with this id, if there is one; the rows scroll to it.
    void select(const std::string& id, const ScreenLayout& layout);
    // `steps.x` columns right, `steps.y` rows up, as far as the list goes.
    void step(glm::ivec2 steps, const ScreenLayout& layout);
    // The library's new list; returns whether the highlighted case left it.
    bool change(std::vector<CaseTile> cases, const ScreenLayout& layout);
    // Scrolls the rows to keep the highlight in view (the layout changed).
    void scroll(const ScreenLayout& layout);

private:
    std::optional<int> indexOf(const std::string& id) const;

    std::vector<CaseTile> cases_;
    int selected_ = 0;
    int firstRow_ = 0;
};

}  // namespace volfocus::ui
