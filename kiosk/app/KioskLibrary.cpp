#include "kiosk/app/KioskLibrary.h"

#include "core/Format.h"
#include "kiosk/LogRedactor.h"

namespace volfocus::kiosk {

void KioskLibrary::watch(std::filesystem::path library, std::int64_t nowUs, std::vector<std::string>& log) {
    library_ = std::move(library);
    watcher_.emplace(library_, nowUs);
    if (!watcher_->problem().empty()) log.push_back(watcher_->problem());
}

std::optional<std::vector<ui::CaseTile>> KioskLibrary::refresh(const std::vector<ui::CaseTile>& shown,
                                                               LogRedactor& redactor, std::vector<std::string>& log) {
    std::vector<CaseEntry> cases = builtInCases();
    const auto listed = libraryCases(library_);
    if (listed) {
        cases.insert(cases.begin(), listed->begin(), listed->end());
        std::vector<ui::CaseTile> libraryTiles;
        for (const auto& c : *listed) libraryTiles.push_back(c.tile);
        redactor.addLibrary(std::move(libraryTiles));
    }
    std::vector<ui::CaseTile> tiles;
    for (const auto& c : cases) tiles.push_back(c.tile);
    if (tiles == shown) return std::nullopt;
    log.push_back(listed ? volfocus::format("{} case{} in the library {}.", listed->size(),
                                            listed->size() == 1 ? "" : "s", library_.string())
                         : listed.error().message);
    cases_ = std::move(cases);
    return tiles;
}

}  // namespace volfocus::kiosk
