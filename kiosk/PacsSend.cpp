#include "kiosk/PacsSend.h"

#include "core/DomeNeckRatio.h"
#include "core/Format.h"
#include "io/Outbox.h"
#include "io/SecondaryCapture.h"

#include <array>
#include <fstream>
#include <system_error>

namespace volfocus::kiosk {

namespace fs = std::filesystem;
using namespace volfocus::ui;

Result<void> checkSendable(const io::CaseInfo* source) {
    if (source == nullptr) {
        return Error{"A built-in phantom comes from no DICOM study: there is no study in the PACS to put its "
                     "pictures and measurements in, so nothing is written."};
    }
    return io::checkResultsStudy(*source);
}

std::optional<std::string> sceneDistortion(const Scene& scene) {
    const MappingKind kind = scene.effects.mapping.kind;
    if (kind == MappingKind::None) return std::nullopt;
    return std::string(toString(kind));
}

io::MeasurementReport sceneReport(const Scene& scene) {
    io::MeasurementReport report;
    report.distortion = sceneDistortion(scene);
    const auto& ms = scene.measurements;
    std::array<int, kMeasurementKindCount> total{}, seen{};
    for (const Measurement& m : ms) ++total[static_cast<std::size_t>(m.kind)];
    for (std::size_t i = 0; i < ms.size(); ++i) {
        const Measurement& m = ms[i];
        const auto k = static_cast<std::size_t>(m.kind);
        ++seen[k];
        // A height runs from its neck's centre (its from end): widthBetween
        // is its domeHeight (core/DomeNeckRatio.h).
        const std::string label = m.kind == MeasurementKind::Distance || total[k] > 1
                                      ? volfocus::format("{} {}", toString(m.kind), seen[k])
                                      : std::string(toString(m.kind));
        report.lengths.push_back({label, m.fromLps, m.toLps, widthBetween(scene.geometry, m.fromLps, m.toLps)});
        if (domeOfNeck(ms, i))
            if (auto r = domeNeckRatioOf(ms, i, scene.geometry)) report.domeNeck = *r;
        if (neckOfHeight(ms, i))
            if (auto r = aspectRatioOf(ms, i, scene.geometry)) report.aspect = *r;
    }
    return report;
}

namespace {

// What the capture says it shows (0008,103E).
std::string viewDescription(const Scene& scene) {
    if (scene.layout.maximised) return volfocus::format("VolFocus view: {}", toString(*scene.layout.maximised));
    return "VolFocus view: four panes";
}

}  // namespace

Result<QueuedSend> sendView(const fs::path& outbox, const io::CaseInfo* source, Image picture, const Scene& scene) {
    VOLFOCUS_TRY(checkSendable(source));
    const io::MeasurementReport report = sceneReport(scene);
    VOLFOCUS_TRY(
        auto written,
        io::writeViewResults(outbox, *source, {std::move(picture), viewDescription(scene), report.distortion}, report));
    QueuedSend queued{outbox, {}, {}};
    for (std::size_t i = 0; i < written.size(); ++i)
        (i == 0 ? queued.captures : queued.reports).push_back(written[i].file.filename().string());
    return queued;
}

std::string queuedNotice(const QueuedSend& queued) {
    if (queued.reports.empty()) return "Queued for the PACS: the view.";
    return "Queued for the PACS: the view and its measurements.";
}

namespace {

enum class Fate { Waiting, Sent, Refused, Gone };

Fate fateOf(const fs::path& outbox, const std::string& name, std::string& reason) {
    std::error_code ec;
    if (fs::exists(outbox / name, ec)) return Fate::Waiting;
    if (fs::exists(outbox / io::kOutboxSent / name, ec)) return Fate::Sent;
    const fs::path failed = outbox / io::kOutboxFailed / name;
    if (fs::exists(failed, ec)) {
        std::ifstream in(failed.string() + io::kOutboxReasonSuffix);
        std::getline(in, reason);
        return Fate::Refused;
    }
    return Fate::Gone;
}

std::string fateText(const fs::path& outbox, const char* what, const std::vector<std::string>& names) {
    std::string out;
    for (const std::string& name : names) {
        std::string reason;
        switch (fateOf(outbox, name, reason)) {
        case Fate::Waiting: out = volfocus::format("{} waiting for the sender", what); break;
        case Fate::Sent: out = volfocus::format("{} sent", what); break;
        case Fate::Refused:
            return reason.empty() ? volfocus::format("{} refused by the PACS", what)
                                  : volfocus::format("{} refused: {}", what, reason);
        case Fate::Gone: return volfocus::format("{} no longer in the outbox", what);
        }
    }
    return out;
}

}  // namespace

std::string sendState(const QueuedSend& queued) {
    std::string state = fateText(queued.outbox, "view", queued.captures);
    if (!queued.reports.empty()) state += ", " + fateText(queued.outbox, "measurements", queued.reports);
    return state;
}

}  // namespace volfocus::kiosk
