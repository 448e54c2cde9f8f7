#include "inbox/ReceivedObject.h"

#include "core/Format.h"
#include "inbox/InboxLog.h"
#include "io/DicomAttributes.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dcdeftag.h>
#include <dcmtk/dcmdata/dcfilefo.h>
#include <dcmtk/dcmdata/dcpixel.h>
#include <dcmtk/dcmdata/dcuid.h>
#include <dcmtk/dcmdata/dcxfer.h>

#include <algorithm>
#include <optional>

namespace volfocus::inbox {

namespace {

StoreRefusal mismatch(std::string reason) { return {kStatusDataSetMismatch, std::move(reason)}; }

// Native pixels must be all there: rows x columns x samples x bytes x frames.
std::optional<StoreRefusal> checkNativePixels(DcmDataset& data, DcmElement& pixels) {
    const long rows = io::dicomInteger(data, DCM_Rows, 0);
    const long columns = io::dicomInteger(data, DCM_Columns, 0);
    const long samples = io::dicomInteger(data, DCM_SamplesPerPixel, 1);
    const long bits = io::dicomInteger(data, DCM_BitsAllocated, 0);
    const long frames = std::max(1, io::dicomInteger(data, DCM_NumberOfFrames, 1));
    if (rows <= 0 || columns <= 0 || bits <= 0 || samples <= 0)
        return mismatch(format("The image has (0028,0010) Rows {}, (0028,0011) Columns {}, (0028,0100) Bits "
                               "Allocated {} and (0028,0002) Samples per Pixel {}, not an image.",
                               rows, columns, bits, samples));
    // A hostile header can ask for more bits than 64 bits count: the product
    // must not wrap around to a size the pixels seem to have.
    std::uint64_t expected = 1;
    for (const long factor : {rows, columns, samples, frames, bits})
        if (__builtin_mul_overflow(expected, static_cast<std::uint64_t>(factor), &expected))
            return mismatch(format("The image has (0028,0010) Rows {}, (0028,0011) Columns {}, (0028,0002) Samples "
                                   "per Pixel {}, (0028,0008) Number of Frames {} and (0028,0100) Bits Allocated {}: "
                                   "more bits than any object holds.",
                                   rows, columns, samples, frames, bits));
    expected /= 8;
    if (pixels.getLength() < expected)
        return mismatch(format("(7FE0,0010) Pixel Data holds {} bytes, but {} x {} pixels of {} bits in {} frames "
                               "need {}: the object is truncated.",
                               pixels.getLength(), columns, rows, bits, frames, expected));
    return std::nullopt;
}

}  // namespace

const std::vector<std::string>& imageStorageClasses() {
    static const std::vector<std::string> classes{
        UID_CTImageStorage,
        UID_EnhancedCTImageStorage,
        UID_LegacyConvertedEnhancedCTImageStorage,
        UID_MRImageStorage,
        UID_EnhancedMRImageStorage,
        UID_LegacyConvertedEnhancedMRImageStorage,
        UID_SecondaryCaptureImageStorage,
        UID_MultiframeGrayscaleByteSecondaryCaptureImageStorage,
        UID_MultiframeGrayscaleWordSecondaryCaptureImageStorage,
    };
    return classes;
}

namespace {
std::variant<ReceivedObject, StoreRefusal> inspectUnguarded(const std::filesystem::path& file,
                                                            const StoreRequest& request);
}  // namespace

// DCMTK 3.6.7 throws on some damaged data sets (std::out_of_range from a
// corrupt directory record, found by tests/fuzz's dicomstore target): one
// object from the network must not end the inbox, so it is refused.
std::variant<ReceivedObject, StoreRefusal> inspectReceivedObject(const std::filesystem::path& file,
                                                                 const StoreRequest& request) {
    try {
        return inspectUnguarded(file, request);
    } catch (const std::exception& e) {
        return StoreRefusal{kStatusCannotUnderstand, format("DCMTK failed while reading the data set ({}).", e.what())};
    } catch (...) {
        return StoreRefusal{kStatusCannotUnderstand, "DCMTK failed while reading the data set."};
    }
}

namespace {
std::variant<ReceivedObject, StoreRefusal> inspectUnguarded(const std::filesystem::path& file,
                                                            const StoreRequest& request) {
    const auto& classes = imageStorageClasses();
    if (std::find(classes.begin(), classes.end(), request.sopClassUid) == classes.end())
        return StoreRefusal{kStatusSopClassNotSupported,
                            format("SOP Class {} is not an image storage class the inbox takes.", request.sopClassUid)};
    DcmFileFormat fileFormat;
    const OFCondition loaded = fileFormat.loadFile(file.c_str());
    if (loaded.bad())
        return StoreRefusal{kStatusCannotUnderstand, format("The data set does not parse: {}.", loaded.text())};
    DcmDataset& data = *fileFormat.getDataset();
    const std::string sopClass = io::dicomString(data, DCM_SOPClassUID);
    if (sopClass != request.sopClassUid)
        return mismatch(
            format("(0008,0016) SOP Class UID of the data set differs from the request's {}.", request.sopClassUid));
    const std::string sopInstance = io::dicomString(data, DCM_SOPInstanceUID);
    if (sopInstance != request.sopInstanceUid)
        return mismatch(format("(0008,0018) SOP Instance UID of the data set differs from the request's (object {}).",
                               uidKey(request.sopInstanceUid)));
    ReceivedObject object;
    object.seriesUid = io::dicomString(data, DCM_SeriesInstanceUID);
    if (object.seriesUid.empty()) return mismatch("The data set has no (0020,000E) Series Instance UID.");
    DcmElement* pixels = nullptr;
    if (data.findAndGetElement(DCM_PixelData, pixels).bad() || pixels == nullptr)
        return mismatch("The data set has no (7FE0,0010) Pixel Data: it is not an image.");
    const DcmXfer xfer(data.getOriginalXfer());
    if (!xfer.isEncapsulated()) {
        if (auto refusal = checkNativePixels(data, *pixels)) return *refusal;
    }
    std::error_code ec;
    object.bytes = std::filesystem::file_size(file, ec);
    return object;
}
}  // namespace

}  // namespace volfocus::inbox
