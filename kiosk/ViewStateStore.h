#pragma once
// The kiosk's state directory (--state-dir): the view persisted to resume
// after a crash or a power cut (view-state.txt), and the snapshots the user
// saves per case (snapshots/<case>.view).
//
//   volfocus-kiosk-state 1
//   case <id>
//   volfocus-view 1          the view state (kiosk/ui/SceneText.h)
//   ...

#include "core/Result.h"
#include "kiosk/ui/Scene.h"

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

namespace volfocus::kiosk {

// Where the kiosk was: the case and the persisted text, whose view state
// follows its first lines.
struct ResumePoint {
    std::string caseId;
    std::string text;
};

// The view state in a persisted or recorded text: from its "volfocus-view 1"
// line on (what comes before it is the file's own header); all of it where
// there is no such line.
std::string viewStateBody(const std::string& text);

class ViewStateStore {
public:
    // An empty `stateDir` stores nothing.
    explicit ViewStateStore(std::filesystem::path stateDir = {}) : dir_(std::move(stateDir)) {}

    bool enabled() const { return !dir_.empty(); }
    std::filesystem::path viewStateFile() const { return dir_ / "view-state.txt"; }
    std::filesystem::path snapshotFile(const std::string& caseId) const {
        return dir_ / "snapshots" / (caseId + ".view");
    }

    // Persists `scene`'s view, debounced: written when it changed and the
    // last write is a second old (at `nowUs`), so that the file is at most a
    // second behind the screen; `force` writes now. A failing write (disk
    // full, read-only) is retried a second later, not every frame; its
    // sentence is returned once, until the write succeeds or fails
    // differently.
    std::optional<std::string> persist(const ui::Scene& scene, std::int64_t nowUs, bool force);
    // The case was closed: nothing to resume.
    void forget();
    // The persisted case, if any.
    std::optional<ResumePoint> resumePoint() const;

    Result<void> saveSnapshot(const std::string& caseId, const ui::Scene& scene) const;
    Result<std::string> readSnapshot(const std::string& caseId) const;

private:
    std::filesystem::path dir_;
    std::string persistedText_;
    std::string persistError_;
    std::int64_t lastPersistUs_ = 0;
};

}  // namespace volfocus::kiosk
