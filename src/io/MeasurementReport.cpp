#include "io/MeasurementReport.h"

#include "core/Format.h"
#include "io/Outbox.h"
#include "io/OutboxWrite.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmsr/cmr/tid1500.h>
#include <dcmtk/dcmsr/codes/dcm.h>
#include <dcmtk/dcmsr/dsrdoc.h>
#include <dcmtk/dcmsr/dsrsc3vl.h>

#include <iomanip>
#include <sstream>

namespace volfocus::io {
namespace {

// Codes of VolFocus's own (PS3.16 8.2, a private coding scheme whose
// designator starts with "99"); each code value is at most 16 characters
// (SH, (0008,0100)).
constexpr const char* kScheme = "99VOLFOCUS";
const DSRCodedEntryValue kLength("410668003", "SCT", "Length");
const DSRCodedEntryValue kTolerance("VF-TOLERANCE", kScheme, "Length tolerance, either way");
const DSRCodedEntryValue kRatio("VF-DOMENECK", kScheme, "Dome to neck ratio");
const DSRCodedEntryValue kLowestRatio("VF-DOMENECK-LOW", kScheme, "Dome to neck ratio, lowest");
const DSRCodedEntryValue kHighestRatio("VF-DOMENECK-HIGH", kScheme, "Dome to neck ratio, highest");
const DSRCodedEntryValue kAspectRatio("VF-ASPECT", kScheme, "Aneurysm aspect ratio, height to neck");
const DSRCodedEntryValue kLowestAspect("VF-ASPECT-LOW", kScheme, "Aneurysm aspect ratio, lowest");
const DSRCodedEntryValue kHighestAspect("VF-ASPECT-HIGH", kScheme, "Aneurysm aspect ratio, highest");
const DSRCodedEntryValue kNeckClass("VF-NECKCLASS", kScheme, "Aneurysm neck class");
const DSRCodedEntryValue kDistortionNote("VF-DISTORTION", kScheme, "Measured through a distortion");
const DSRCodedEntryValue kCtAngiography("418272005", "SCT", "CT angiography");
const DSRCodedEntryValue kMillimetre("mm", "UCUM", "millimeter");
const DSRCodedEntryValue kNoUnits("1", "UCUM", "no units");

DSRCodedEntryValue neckClassCode(NeckClass neck) {
    switch (neck) {
    case NeckClass::Narrow: return {"VF-NARROWNECK", kScheme, "Narrow neck"};
    case NeckClass::Wide: return {"VF-WIDENECK", kScheme, "Wide neck"};
    case NeckClass::Borderline: break;
    }
    return {"VF-BORDERNECK", kScheme, "Borderline neck"};
}

// A DS value (at most 16 characters) to 0.001.
std::string decimal(double value) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(3) << value;
    return out.str().substr(0, 16);
}

using Group = TID1500_MeasurementReport::TID1501_Measurements;
using Value = Group::MeasurementValue;
using Units = CID7181_AbstractMultiDimensionalImageModelComponentUnits;

OFCondition addNumber(Group& group, const DSRCodedEntryValue& name, double value, const DSRCodedEntryValue& unit) {
    // Each measurement its own TID 300 (checkEmpty false).
    return group.addMeasurement(CID7469_GenericIntensityAndSizeMeasurements(name), Value(decimal(value), Units(unit)),
                                OFFalse);
}

Result<void> check(OFCondition c, std::string_view what) {
    if (c.bad()) return Error{format("Cannot make the measurement report ({}): {}.", what, c.text())};
    return success();
}

// Each length's SCOORD3D: TID 300 row 8 (INFERRED FROM, TID 320 row 5),
// which DCMTK's TID300_Measurement does not offer, added to the expanded
// tree under the NUM items of concept Length, in the order written.
Result<void> addEndPoints(DSRDocumentTree& tree, const MeasurementReport& report, const std::string& frame) {
    std::size_t next = 0;
    std::vector<std::size_t> lengthNodes;
    if (tree.gotoRoot() > 0) {
        do {
            const DSRContentItem& item = tree.getCurrentContentItem();
            if (item.getValueType() == DSRTypes::VT_Num && item.getConceptName() == kLength)
                lengthNodes.push_back(tree.getNodeID());
        } while (tree.iterate() > 0);
    }
    if (lengthNodes.size() != report.lengths.size()) {
        return Error{format("Cannot make the measurement report: it holds {} lengths, not {}.", lengthNodes.size(),
                            report.lengths.size())};
    }
    for (const MeasuredLength& length : report.lengths) {
        if (tree.gotoNode(lengthNodes[next++]) == 0)
            return Error{"Cannot make the measurement report: a length is lost."};
        if (tree.addContentItem(DSRTypes::RT_inferredFrom, DSRTypes::VT_SCoord3D, DSRTypes::AM_belowCurrent) == 0)
            return Error{"Cannot make the measurement report: DCMTK refused a SCOORD3D item."};
        DSRSpatialCoordinates3DValue points(DSRTypes::GT3_Polyline);
        points.getGraphicDataList().addItem(static_cast<Float32>(length.fromLps.x),
                                            static_cast<Float32>(length.fromLps.y),
                                            static_cast<Float32>(length.fromLps.z));
        points.getGraphicDataList().addItem(static_cast<Float32>(length.toLps.x), static_cast<Float32>(length.toLps.y),
                                            static_cast<Float32>(length.toLps.z));
        VOLFOCUS_TRY(check(points.setFrameOfReferenceUID(frame.c_str()), "Frame of Reference UID"));
        VOLFOCUS_TRY(check(tree.getCurrentContentItem().setSpatialCoordinates3D(points), "end points"));
    }
    return success();
}

// What writeMeasurementReport refuses before it writes anything.
Result<void> checkReport(const CaseInfo& source, const MeasurementReport& report) {
    VOLFOCUS_TRY(checkResultsStudy(source));
    if (source.frameOfReferenceUid.empty()) {
        return Error{format("The case of series {} was imported before VolFocus kept the Frame of Reference UID "
                            "(0020,0052), so its measurements' points have no frame: import the series again to "
                            "report them; nothing is written.",
                            source.seriesUid)};
    }
    if (report.lengths.empty()) return Error{"There are no measurements to report; nothing is written."};
    return success();
}

}  // namespace

Result<WrittenObject> writeMeasurementReport(const std::filesystem::path& outbox, const CaseInfo& source,
                                             const MeasurementReport& report) {
    VOLFOCUS_TRY(checkReport(source, report));

    TID1500_MeasurementReport tid1500(CID7021_MeasurementReportDocumentTitles::ImagingMeasurementReport);
    VOLFOCUS_TRY(check(tid1500.setLanguage(CID5000_Languages::English_US), "language"));
    const std::string device = newDicomUid();
    VOLFOCUS_TRY(
        check(tid1500.getObservationContext().addDeviceObserver(device.c_str(), "VolFocus", "VolFocus"), "observer"));
    VOLFOCUS_TRY(check(tid1500.addProcedureReported(CID100_QuantitativeDiagnosticImagingProcedures(kCtAngiography)),
                       "procedure"));
    const std::string note = report.distortion
                                 ? format("Measured in true mm through the {} mapping; the view it was read off is "
                                          "distorted, not to scale.",
                                          *report.distortion)
                                 : std::string();
    // A new measurement group, its tracking identifier and a fresh UID.
    auto newGroup = [&](const std::string& identifier) -> Result<Group*> {
        VOLFOCUS_TRY(check(tid1500.addIndividualMeasurements(OFFalse), "group"));
        Group& group = tid1500.getIndividualMeasurements();
        VOLFOCUS_TRY(check(group.setTrackingIdentifier(identifier.substr(0, 64).c_str()), "tracking identifier"));
        VOLFOCUS_TRY(check(group.setTrackingUniqueIdentifier(newDicomUid().c_str()), "tracking UID"));
        return &group;
    };
    for (const MeasuredLength& length : report.lengths) {
        VOLFOCUS_TRY(Group * added, newGroup(length.label));
        Group& group = *added;
        VOLFOCUS_TRY(check(addNumber(group, kLength, length.width.mm, kMillimetre), "length"));
        VOLFOCUS_TRY(check(addNumber(group, kTolerance, length.width.toleranceMm, kMillimetre), "tolerance"));
        if (!note.empty()) VOLFOCUS_TRY(check(group.addQualitativeEvaluation(kDistortionNote, note.c_str()), "note"));
    }
    if (report.domeNeck) {
        const DomeNeckRatio& r = *report.domeNeck;
        VOLFOCUS_TRY(Group * added, newGroup("dome/neck"));
        Group& group = *added;
        VOLFOCUS_TRY(check(addNumber(group, kRatio, r.ratio, kNoUnits), "ratio"));
        VOLFOCUS_TRY(check(addNumber(group, kLowestRatio, r.lowestRatio, kNoUnits), "ratio"));
        VOLFOCUS_TRY(check(addNumber(group, kHighestRatio, r.highestRatio, kNoUnits), "ratio"));
        VOLFOCUS_TRY(check(group.addQualitativeEvaluation(kNeckClass, neckClassCode(r.neckClass)), "neck class"));
    }
    if (report.aspect) {
        const AspectRatio& r = *report.aspect;
        VOLFOCUS_TRY(Group * added, newGroup("height/neck"));
        Group& group = *added;
        VOLFOCUS_TRY(check(addNumber(group, kAspectRatio, r.ratio, kNoUnits), "aspect ratio"));
        VOLFOCUS_TRY(check(addNumber(group, kLowestAspect, r.lowestRatio, kNoUnits), "aspect ratio"));
        VOLFOCUS_TRY(check(addNumber(group, kHighestAspect, r.highestRatio, kNoUnits), "aspect ratio"));
    }

    DSRDocument document(DSRTypes::DT_Comprehensive3DSR);
    VOLFOCUS_TRY(check(document.setTreeFromRootTemplate(tid1500), "template"));
    // The template's tree is an Enhanced SR's, which has no SCOORD3D.
    VOLFOCUS_TRY(check(document.changeDocumentType(DSRTypes::DT_Comprehensive3DSR), "document type"));
    VOLFOCUS_TRY(addEndPoints(document.getTree(), report, source.frameOfReferenceUid));
    VOLFOCUS_TRY(check(document.createNewSeriesInStudy(source.studyUid.c_str()), "series"));
    VOLFOCUS_TRY(check(document.setSeriesDescription("VolFocus measurements"), "series description"));
    VOLFOCUS_TRY(check(document.setManufacturer("VolFocus"), "manufacturer"));
    // SR Document General: the evidence is the source series' images.
    for (const std::string& uid : source.sopInstanceUids) {
        if (source.sopClassUid.empty()) break;
        VOLFOCUS_TRY(
            check(document.getCurrentRequestedProcedureEvidence().addItem(
                      source.studyUid.c_str(), source.seriesUid.c_str(), source.sopClassUid.c_str(), uid.c_str()),
                  "evidence"));
    }
    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    VOLFOCUS_TRY(check(document.write(ds), "write"));
    // The source's patient and study, over what DSRDocument made up.
    VOLFOCUS_TRY(putSourceStudy(ds, source));

    WrittenObject written;
    OFString uid;
    ds.findAndGetOFString(DCM_SOPInstanceUID, uid);
    written.sopInstanceUid = uid.c_str();
    ds.findAndGetOFString(DCM_SeriesInstanceUID, uid);
    written.seriesUid = uid.c_str();
    VOLFOCUS_TRY(written.file, writeToOutbox(outbox, file, "SR-" + written.sopInstanceUid + ".dcm"));
    return written;
}

Result<std::vector<WrittenObject>> writeViewResults(const std::filesystem::path& outbox, const CaseInfo& source,
                                                    SecondaryCapture capture, const MeasurementReport& report) {
    VOLFOCUS_TRY(checkResultsStudy(source));
    if (!report.lengths.empty()) VOLFOCUS_TRY(checkReport(source, report));
    std::vector<WrittenObject> written;
    VOLFOCUS_TRY(auto sc, writeSecondaryCapture(outbox, source, std::move(capture)));
    written.push_back(std::move(sc));
    if (!report.lengths.empty()) {
        VOLFOCUS_TRY(auto sr, writeMeasurementReport(outbox, source, report));
        written.push_back(std::move(sr));
    }
    return written;
}

}  // namespace volfocus::io
