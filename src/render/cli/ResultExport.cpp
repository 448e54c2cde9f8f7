#include "render/cli/ResultExport.h"

#include "core/DomeNeckRatio.h"
#include "core/Format.h"
#include "io/MeasurementReport.h"
#include "io/Outbox.h"
#include "io/SecondaryCapture.h"

namespace volfocus {

Result<void> checkDicomExport(const io::CaseInfo* source) {
    if (source == nullptr) {
        return Error{"--export-dicom: a phantom comes from no DICOM study, so there is no study in the PACS to put "
                     "its picture and measurements in; nothing is written. Render an imported case (--case)."};
    }
    if (auto ok = io::checkResultsStudy(*source); !ok) return Error{"--export-dicom: " + ok.error().message};
    return success();
}

Result<std::vector<std::filesystem::path>> exportView(const std::filesystem::path& outbox, const io::CaseInfo& source,
                                                      const ViewExport& view) {
    VOLFOCUS_TRY(checkDicomExport(&source));
    io::MeasurementReport report;
    report.distortion = view.distortion;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < view.order.distances; ++i) labels.push_back(format("distance {}", i + 1));
    if (view.order.dome) labels.push_back("dome");
    if (view.order.neck) labels.push_back("neck");
    if (view.order.height) labels.push_back("height");
    if (view.measurements.size() != labels.size()) {
        return Error{
            format("--export-dicom: {} measurements were made, {} expected.", view.measurements.size(), labels.size())};
    }
    for (std::size_t i = 0; i < view.measurements.size(); ++i) {
        const auto& [from, to] = view.measurements[i];
        // The height runs from the neck's centre: widthBetween is its
        // domeHeight (core/DomeNeckRatio.h).
        report.lengths.push_back({labels[i], from, to, widthBetween(view.geometry, from, to)});
    }
    if (view.order.dome && view.order.neck) {
        const io::MeasuredLength& dome = report.lengths[view.order.distances];
        const io::MeasuredLength& neck = report.lengths[view.order.distances + 1];
        VOLFOCUS_TRY(report.domeNeck, domeNeckRatio(dome.width, neck.width));
    }
    // Both checked before either is written: a report refused (a case
    // imported before the Frame of Reference was kept) leaves no lone
    // capture behind.
    if (!report.lengths.empty() && source.frameOfReferenceUid.empty()) {
        return Error{format("--export-dicom: the case of series {} was imported before VolFocus kept the Frame of "
                            "Reference UID (0020,0052), so its measurements' points have no frame; import the series "
                            "again. Nothing is written.",
                            source.seriesUid)};
    }
    std::vector<std::filesystem::path> files;
    VOLFOCUS_TRY(auto capture,
                 io::writeSecondaryCapture(outbox, source, {view.picture, view.description, view.distortion}));
    files.push_back(capture.file);
    if (!report.lengths.empty()) {
        VOLFOCUS_TRY(auto sr, io::writeMeasurementReport(outbox, source, report));
        files.push_back(sr.file);
    }
    return files;
}

}  // namespace volfocus
