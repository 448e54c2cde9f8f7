#pragma once
// The cases the kiosk offers: the case library's before the built-in
// phantoms, kept up to date with the library while the kiosk runs
// (kiosk/CaseLibraryWatcher.h).

#include "kiosk/CaseLibraryWatcher.h"
#include "kiosk/CaseLoader.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

class LogRedactor;

class KioskLibrary {
public:
    // Watched before it is listed (refresh), so that a case renamed in
    // meanwhile is listed again; why it cannot be watched goes to `log`.
    void watch(std::filesystem::path library, std::int64_t nowUs, std::vector<std::string>& log);
    // True when the library changed: refresh() now.
    bool poll(std::int64_t nowUs) { return watcher_ && watcher_->poll(nowUs); }
    // Lists the library again, its cases' names and IDs hidden from the log
    // from now on (`redactor`). The new tiles when they differ from `shown`
    // (a case rewritten as it was shows nothing new), with a line for `log`.
    std::optional<std::vector<ui::CaseTile>> refresh(const std::vector<ui::CaseTile>& shown, LogRedactor& redactor,
                                                     std::vector<std::string>& log);

    const std::vector<CaseEntry>& cases() const { return cases_; }

private:
    std::vector<CaseEntry> cases_ = builtInCases();
    std::filesystem::path library_;
    std::optional<CaseLibraryWatcher> watcher_;
};

}  // namespace volfocus::kiosk
