#include "io/SecondaryCapture.h"

#include "core/BurnedInText.h"
#include "core/Format.h"
#include "io/Outbox.h"
#include "io/OutboxWrite.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcitem.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcvrda.h>
#include <dcmtk/dcmdata/dcvrtm.h>

#include <algorithm>
#include <vector>

namespace volfocus::io {
namespace {

// The picture's RGB bytes, "DISTORTED - NOT TO SCALE" burned in at its
// bottom left where a mapping is on.
Result<std::vector<Uint8>> rgbPixels(Image picture, bool distorted) {
    if (picture.channels != 3 && picture.channels != 4) {
        return Error{
            format("A secondary capture is made of an RGB or RGBA picture, not one of {} channels.", picture.channels)};
    }
    if (picture.width < 1 || picture.height < 1) {
        return Error{
            format("A secondary capture of an empty picture ({}x{}) is refused.", picture.width, picture.height)};
    }
    if (distorted) {
        const int scale = std::clamp(picture.width / 2 / std::max(1, burnedInTextWidth(kDistortedNotToScale, 1)), 1, 4);
        const int margin = 2 * scale;
        VOLFOCUS_TRY(burnInText(picture, kDistortedNotToScale, margin,
                                picture.height - burnedInTextHeight(scale) - margin, scale));
    }
    std::vector<Uint8> rgb(static_cast<std::size_t>(picture.width) * static_cast<std::size_t>(picture.height) * 3);
    std::size_t out = 0;
    for (int y = 0; y < picture.height; ++y) {
        const std::uint8_t* p = picture.row(y);
        for (int x = 0; x < picture.width; ++x, p += picture.channels) {
            rgb[out++] = p[0];
            rgb[out++] = p[1];
            rgb[out++] = p[2];
        }
    }
    return rgb;
}

}  // namespace

Result<WrittenObject> writeSecondaryCapture(const std::filesystem::path& outbox, const CaseInfo& source,
                                            SecondaryCapture capture) {
    VOLFOCUS_TRY(checkResultsStudy(source));
    const int width = capture.picture.width, height = capture.picture.height;
    VOLFOCUS_TRY(auto rgb, rgbPixels(std::move(capture.picture), capture.distortion.has_value()));

    WrittenObject written;
    written.seriesUid = newDicomUid();
    written.sopInstanceUid = newDicomUid();
    OFString date, time;
    DcmDate::getCurrentDate(date);
    DcmTime::getCurrentTime(time);
    const std::string description = capture.seriesDescription.substr(0, 64);

    DcmFileFormat file;
    DcmDataset& ds = *file.getDataset();
    VOLFOCUS_TRY(putSourceStudy(ds, source));
    const std::pair<DcmTagKey, std::string> values[] = {
        {DCM_SOPClassUID, UID_SecondaryCaptureImageStorage},
        {DCM_SOPInstanceUID, written.sopInstanceUid},
        {DCM_InstanceCreationDate, date.c_str()},
        {DCM_InstanceCreationTime, time.c_str()},
        {DCM_ContentDate, date.c_str()},
        {DCM_ContentTime, time.c_str()},
        // General Series: a new series in the source's study.
        {DCM_Modality, "OT"},
        {DCM_SeriesInstanceUID, written.seriesUid},
        {DCM_SeriesNumber, ""},
        {DCM_Laterality, ""},
        {DCM_SeriesDescription, description},
        {DCM_Manufacturer, "VolFocus"},
        {DCM_SoftwareVersions, "VolFocus"},
        // SC Equipment: made on a workstation.
        {DCM_ConversionType, "WSD"},
        // General Image.
        {DCM_InstanceNumber, "1"},
        {DCM_PatientOrientation, ""},
        {DCM_ImageType, "DERIVED\\SECONDARY"},
        {DCM_DerivationDescription, "Volume rendering and reformatted slices of the source series"},
        {DCM_BurnedInAnnotation, "YES"},
        // Image Pixel: 8-bit RGB, pixel interleaved.
        {DCM_PhotometricInterpretation, "RGB"},
    };
    OFCondition c = EC_Normal;
    for (const auto& [tag, value] : values) {
        if (c.good()) c = ds.putAndInsertString(tag, value.c_str());
    }
    if (c.good() && capture.distortion) {
        const std::string comment = format("{}: the {} mapping magnifies part of the view and shrinks the rest, "
                                           "so distances on the picture are not the patient's.",
                                           kDistortedNotToScale, *capture.distortion);
        c = ds.putAndInsertString(DCM_ImageComments, comment.c_str());
    }
    const std::pair<DcmTagKey, Uint16> numbers[] = {
        {DCM_SamplesPerPixel, 3},
        {DCM_PlanarConfiguration, 0},
        {DCM_Rows, static_cast<Uint16>(height)},
        {DCM_Columns, static_cast<Uint16>(width)},
        {DCM_BitsAllocated, 8},
        {DCM_BitsStored, 8},
        {DCM_HighBit, 7},
        {DCM_PixelRepresentation, 0},
    };
    for (const auto& [tag, value] : numbers) {
        if (c.good()) c = ds.putAndInsertUint16(tag, value);
    }
    if (c.good()) c = ds.putAndInsertUint8Array(DCM_PixelData, rgb.data(), static_cast<unsigned long>(rgb.size()));
    // Derivation (General Image): every image of the source series.
    for (std::size_t i = 0; c.good() && i < source.sopInstanceUids.size() && !source.sopClassUid.empty(); ++i) {
        DcmItem* item = nullptr;
        c = ds.findOrCreateSequenceItem(DCM_SourceImageSequence, item, -2);
        if (c.good()) c = item->putAndInsertString(DCM_ReferencedSOPClassUID, source.sopClassUid.c_str());
        if (c.good()) c = item->putAndInsertString(DCM_ReferencedSOPInstanceUID, source.sopInstanceUids[i].c_str());
    }
    if (c.bad()) return Error{format("Cannot make the secondary capture: {}.", c.text())};
    if (width > 65535 || height > 65535) {
        return Error{format("A {}x{} picture is larger than DICOM's 65535 rows or columns.", width, height)};
    }
    VOLFOCUS_TRY(written.file, writeToOutbox(outbox, file, "SC-" + written.sopInstanceUid + ".dcm"));
    return written;
}

}  // namespace volfocus::io
