// The kiosk's case list, kept up to date with the case library while it
// runs (kiosk/CaseLibraryWatcher.h).
#include "kiosk/app/Kiosk.h"

#include "core/Format.h"

namespace volfocus::kiosk {

using namespace volfocus::ui;

void Kiosk::refreshCases() {
    std::vector<CaseEntry> cases = builtInCases();
    const auto listed = libraryCases(library_);
    if (listed) {
        cases.insert(cases.begin(), listed->begin(), listed->end());
        std::vector<CaseTile> libraryTiles;
        for (const auto& c : *listed) libraryTiles.push_back(c.tile);
        redactor_.addLibrary(std::move(libraryTiles));
    }
    std::vector<CaseTile> tiles;
    for (const auto& c : cases) tiles.push_back(c.tile);
    if (tiles == machine_.cases()) return;  // a change that shows nothing new (a case rewritten as it was)
    log_.push_back(listed ? volfocus::format("{} case{} in the library {}.", listed->size(),
                                             listed->size() == 1 ? "" : "s", library_.string())
                          : listed.error().message);
    cases_ = std::move(cases);
    UiEvent changed;
    changed.kind = EventKind::CasesChanged;
    changed.cases = std::move(tiles);
    machine_.handle(changed);
}

void Kiosk::pollLibrary() {
    if (watcher_ && watcher_->poll(nowUs_)) refreshCases();
}

}  // namespace volfocus::kiosk
