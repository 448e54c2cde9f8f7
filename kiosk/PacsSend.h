#pragma once
// Send to PACS (issue 27): the view on screen as a secondary capture and the
// scene's measurements as a TID 1500 report, written into the kiosk's outbox
// (io/Outbox.h) with the writers volfocus-render --export-dicom uses
// (io/MeasurementReport.h, writeViewResults); volfocus-outbox sends them.
// The kiosk has no network: what became of the objects it reads from the
// outbox's folders, which are the sender's state.

#include "core/Image.h"
#include "core/Result.h"
#include "io/CaseInfo.h"
#include "io/MeasurementReport.h"
#include "kiosk/ui/Scene.h"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace volfocus::kiosk {

// Whether the shown case's results can go to a PACS; `source` null: a
// built-in phantom. The error is the sentence for the screen.
Result<void> checkSendable(const io::CaseInfo* source);

// The mapping's name where one distorts the view, as the capture and the
// report say it.
std::optional<std::string> sceneDistortion(const ui::Scene& scene);

// The scene's measurements, in their order: distances ("distance 1", ...),
// domes, necks and heights (numbered where there are several), each width
// known to a voxel along it (core/DomeNeckRatio.h); the dome/neck ratio of
// the last neck placed after a dome, the aspect ratio of the last height
// placed after a neck.
io::MeasurementReport sceneReport(const ui::Scene& scene);

// What one send queued: the files' names in the outbox.
struct QueuedSend {
    std::filesystem::path outbox;
    std::vector<std::string> captures;  // SC-*.dcm
    std::vector<std::string> reports;   // SR-*.dcm
};

// `picture` (what the screen showed, rows top to bottom) and the scene's
// measurements into `outbox`; nothing is written for a case without a study.
Result<QueuedSend> sendView(const std::filesystem::path& outbox, const io::CaseInfo* source, Image picture,
                            const ui::Scene& scene);

// "Queued for the PACS: the view and 3 measurements."
std::string queuedNotice(const QueuedSend& queued);

// What the outbox says of them now: each still in the outbox is waiting,
// in sent/ sent, in failed/ refused with the reason the sender wrote.
std::string sendState(const QueuedSend& queued);

}  // namespace volfocus::kiosk
