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
    const std::size_t neckAt = view.order.distances + (view.order.dome ? 1 : 0);
    if (view.order.dome && view.order.neck) {
        const io::MeasuredLength& dome = report.lengths[view.order.distances];
        VOLFOCUS_TRY(report.domeNeck, domeNeckRatio(dome.width, report.lengths[neckAt].width));
    }
    if (view.order.neck && view.order.height) {
        VOLFOCUS_TRY(report.aspect, aspectRatio(report.lengths[neckAt + 1].width, report.lengths[neckAt].width));
    }
    auto written = io::writeViewResults(outbox, source, {view.picture, view.description, view.distortion}, report);
    if (!written) return Error{"--export-dicom: " + written.error().message};
    std::vector<std::filesystem::path> files;
    for (const io::WrittenObject& object : *written) files.push_back(object.file);
    return files;
}

}  // namespace volfocus
