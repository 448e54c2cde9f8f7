#include "kiosk/ViewStateStore.h"

#include "core/AtomicFile.h"
#include "kiosk/ui/SceneText.h"

namespace volfocus::kiosk {

namespace fs = std::filesystem;

std::string viewStateBody(const std::string& text) {
    const auto at = text.find("volfocus-view 1");
    return at == std::string::npos ? text : text.substr(at);
}

std::optional<std::string> ViewStateStore::persist(const ui::Scene& scene, std::int64_t nowUs, bool force) {
    if (!enabled()) return std::nullopt;
    if (!force && nowUs - lastPersistUs_ < 1'000'000) return std::nullopt;
    const std::string text = "volfocus-kiosk-state 1\ncase " + scene.caseId + "\n" + ui::viewStateText(scene);
    if (text == persistedText_) return std::nullopt;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    lastPersistUs_ = nowUs;
    if (auto w = writeFileAtomically(viewStateFile(), text); !w) {
        const bool news = w.error().message != persistError_;
        persistError_ = w.error().message;
        return news ? std::optional(persistError_) : std::nullopt;
    }
    persistError_.clear();
    persistedText_ = text;
    return std::nullopt;
}

void ViewStateStore::forget() {
    if (!enabled()) return;
    std::error_code ec;
    fs::remove(viewStateFile(), ec);
    persistedText_.clear();
}

std::optional<ResumePoint> ViewStateStore::resumePoint() const {
    if (!enabled()) return std::nullopt;
    auto text = readFile(viewStateFile(), 1 << 20);
    if (!text) return std::nullopt;
    const auto start = text->find("case ");
    const auto end = text->find('\n', start);
    if (start == std::string::npos || end == std::string::npos) return std::nullopt;
    return ResumePoint{text->substr(start + 5, end - start - 5), *text};
}

Result<void> ViewStateStore::saveSnapshot(const std::string& caseId, const ui::Scene& scene) const {
    std::error_code ec;
    fs::create_directories(snapshotFile(caseId).parent_path(), ec);
    return writeFileAtomically(snapshotFile(caseId), ui::viewStateText(scene));
}

Result<std::string> ViewStateStore::readSnapshot(const std::string& caseId) const {
    return readFile(snapshotFile(caseId), 1 << 20);
}

}  // namespace volfocus::kiosk
