#include "io/DicomImport.h"

#include "core/Format.h"
#include "core/HugePages.h"
#include "core/ParallelFor.h"
#include "io/DicomCodecs.h"
#include "io/EncapsulatedFrames.h"
#include "io/Jpeg2000Frame.h"
#include "io/SliceLayout.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <optional>

namespace volfocus::io {

namespace fs = std::filesystem;

namespace {

Result<void> checkPixelFormat(const DicomSeries& series) {
    const DicomPixelFormat& first = series.format;
    for (const auto& [file, fmt] : series.files) {
        const std::string name = file.string();
        if (!isSupportedTransferSyntax(fmt.transferSyntaxUid)) {
            return Error{format("'{}' uses an unsupported transfer syntax, {} ({}); VolFocus decodes "
                                "uncompressed, RLE, JPEG, JPEG-LS, JPEG 2000 and HTJ2K images.",
                                name, fmt.transferSyntaxName, fmt.transferSyntaxUid)};
        }
        if (fmt.samplesPerPixel != 1 || (fmt.photometric != "MONOCHROME1" && fmt.photometric != "MONOCHROME2")) {
            return Error{format("'{}' is a {} image with {} samples per pixel; only greyscale "
                                "(MONOCHROME1 or MONOCHROME2) images make a CT volume.",
                                name, fmt.photometric.empty() ? "colour" : fmt.photometric, fmt.samplesPerPixel)};
        }
        if (fmt.bitsAllocated != 8 && fmt.bitsAllocated != 16) {
            return Error{format("'{}' allocates {} bits per pixel (0028,0100); VolFocus reads 8 or 16.", name,
                                fmt.bitsAllocated)};
        }
        if (fmt.bitsStored < 1 || fmt.bitsStored > fmt.bitsAllocated || fmt.highBit < fmt.bitsStored - 1 ||
            fmt.highBit >= fmt.bitsAllocated) {
            return Error{format("'{}' stores {} bits with the high bit at {} in {} allocated bits, which is "
                                "not a valid layout.",
                                name, fmt.bitsStored, fmt.highBit, fmt.bitsAllocated)};
        }
        if (fmt.rows < 1 || fmt.columns < 1 || fmt.rows > kMaxVolumeDimension || fmt.columns > kMaxVolumeDimension) {
            return Error{format("'{}' declares {} x {} pixels; each side must be 1 to {}.", name, fmt.columns, fmt.rows,
                                kMaxVolumeDimension)};
        }
        if (fmt.rows != first.rows || fmt.columns != first.columns) {
            return Error{format("'{}' is {} x {} pixels but '{}' is {} x {}; the slices of a series must "
                                "have one size.",
                                name, fmt.columns, fmt.rows, series.files.front().first.string(), first.columns,
                                first.rows)};
        }
    }
    return success();
}

// Stored word -> HU for every word the file can hold: the mask and sign
// extension of (0028,0101-0103), MONOCHROME1 inversion and the rescale of
// (0028,1052/1053) in one table. The slices of a series nearly always share
// their layout and rescale, so each thread keeps the last table it built:
// 65,536 roundings for each of 183 slices were 3 % of an import (issue 28).
struct ValueTable {
    int bitsAllocated = 0;
    int bitsStored = 0;
    int highBit = 0;
    int pixelRepresentation = 0;
    double slope = 0.0;
    double intercept = 0.0;
    bool invert = false;
    std::vector<int16_t> hu;
    std::vector<bool> clamped;
    bool anyClamped = false;

    bool buildsFrom(const DicomPixelFormat& fmt, double s, double i, bool inv) const {
        return !hu.empty() && bitsAllocated == fmt.bitsAllocated && bitsStored == fmt.bitsStored &&
               highBit == fmt.highBit && pixelRepresentation == fmt.pixelRepresentation && slope == s &&
               intercept == i && invert == inv;
    }
};

ValueTable buildValueTable(const DicomPixelFormat& fmt, double slope, double intercept, bool invert) {
    const std::size_t size = std::size_t{1} << fmt.bitsAllocated;
    ValueTable table{fmt.bitsAllocated,
                     fmt.bitsStored,
                     fmt.highBit,
                     fmt.pixelRepresentation,
                     slope,
                     intercept,
                     invert,
                     std::vector<int16_t>(size),
                     std::vector<bool>(size, false)};
    const int shift = fmt.highBit + 1 - fmt.bitsStored;
    const std::uint32_t mask = fmt.bitsStored >= 32 ? 0xFFFFFFFFu : (1u << fmt.bitsStored) - 1u;
    const bool isSigned = fmt.pixelRepresentation == 1;
    const long minStored = isSigned ? -(1L << (fmt.bitsStored - 1)) : 0;
    const long maxStored = isSigned ? (1L << (fmt.bitsStored - 1)) - 1 : (1L << fmt.bitsStored) - 1;
    for (std::size_t word = 0; word < size; ++word) {
        long v = static_cast<long>((static_cast<std::uint32_t>(word) >> shift) & mask);
        // (0028,0103) = 1: the bit at High Bit is the sign; the bits above it
        // may hold anything (PS3.5 8.1.1) and were masked off.
        if (isSigned && (v & (1L << (fmt.bitsStored - 1)))) v -= 1L << fmt.bitsStored;
        if (invert) v = minStored + maxStored - v;
        const double hu = std::round(slope * static_cast<double>(v) + intercept);
        const double limited = std::clamp(hu, -32768.0, 32767.0);
        table.hu[word] = static_cast<int16_t>(limited);
        table.clamped[word] = limited != hu;
        table.anyClamped = table.anyClamped || limited != hu;
    }
    return table;
}

const ValueTable& valueTable(const DicomPixelFormat& fmt, double slope, double intercept, bool invert) {
    thread_local ValueTable last;
    if (!last.buildsFrom(fmt, slope, intercept, invert)) last = buildValueTable(fmt, slope, intercept, invert);
    return last;
}

using FrameTargets = std::map<int, std::pair<const DicomFrame*, int16_t*>>;

// One frame's stored words to HU in `out`; returns how many were clamped.
template <typename Word>
long storeFrame(const Word* stored, std::size_t pixels, const DicomFrame& frame, const DicomPixelFormat& fmt,
                bool invert, int16_t* out) {
    const ValueTable& table = valueTable(fmt, frame.rescaleSlope, frame.rescaleIntercept, invert);
    const int16_t* hu = table.hu.data();
    for (std::size_t p = 0; p < pixels; ++p) out[p] = hu[stored[p]];
    long clamped = 0;
    if (table.anyClamped) {
        for (std::size_t p = 0; p < pixels; ++p) clamped += table.clamped[stored[p]] ? 1 : 0;
    }
    return clamped;
}

// JPEG 2000 and HTJ2K: DCMTK hands over the fragments (it cannot decode
// them) and OpenJPEG decodes each frame (io/Jpeg2000Frame.h).
Result<long> decodeJpeg2000File(const std::string& name, DcmDataset& ds, DcmElement& element,
                                const DicomPixelFormat& fmt, bool invert, const FrameTargets& targets, int threads) {
    auto* pixelData = dynamic_cast<DcmPixelData*>(&element);
    E_TransferSyntax original = EXS_Unknown;
    const DcmRepresentationParameter* parameter = nullptr;
    DcmPixelSequence* sequence = nullptr;
    if (pixelData) pixelData->getOriginalRepresentationKey(original, parameter);
    if (!pixelData || pixelData->getEncapsulatedRepresentation(original, parameter, sequence).bad() || !sequence) {
        return Error{format("'{}' says its images are {} but its pixel data (7FE0,0010) is not encapsulated.", name,
                            fmt.transferSyntaxName)};
    }
    Sint32 frames = 1;
    if (ds.findAndGetSint32(DCM_NumberOfFrames, frames).bad()) frames = 1;
    VOLFOCUS_TRY(auto ranges, locateFrames(*sequence, static_cast<int>(frames), name));
    const std::size_t pixels = static_cast<std::size_t>(fmt.rows) * static_cast<std::size_t>(fmt.columns);
    // The codestreams are copied out first, on this thread (DCMTK may read
    // an item's value from the file on first use, which is no work for
    // several threads); then decoded side by side, each into its own slice.
    struct Job {
        std::vector<std::uint8_t> bytes;
        const DicomFrame* frame;
        int16_t* out;
    };
    std::vector<Job> jobs;
    for (const auto& [frameIndex, target] : targets) {
        if (static_cast<std::size_t>(frameIndex) >= ranges.size()) {
            return Error{
                format("'{}' holds {} JPEG 2000 frames; frame {} is missing.", name, ranges.size(), frameIndex + 1)};
        }
        VOLFOCUS_TRY(auto bytes, frameBytes(*sequence, ranges[static_cast<std::size_t>(frameIndex)], name));
        jobs.push_back({std::move(bytes), target.first, target.second});
    }
    std::vector<std::optional<Result<long>>> decoded(jobs.size());
    parallelFor(jobs.size(), threads, [&](std::size_t j) {
        try {
            auto words = decodeJpeg2000Frame(jobs[j].bytes, fmt, name);
            if (!words) {
                decoded[j] = Error{words.error()};
                return;
            }
            decoded[j] = storeFrame(words->data(), pixels, *jobs[j].frame, fmt, invert, jobs[j].out);
        } catch (const std::bad_alloc&) {
            decoded[j] = Error{format("Decoding a JPEG 2000 frame of '{}' ran out of memory.", name)};
        }
    });
    // The first failing frame, as one thread would have found it.
    long clamped = 0;
    for (auto& frame : decoded) {
        if (!*frame) return Error{frame->error()};
        clamped += **frame;
    }
    return clamped;
}

// Decodes every frame of one file into the slots `targets` names (frame
// index -> first voxel of its slice in `out`).
Result<long> decodeFile(const fs::path& path, const DicomPixelFormat& fmt, bool invert, const FrameTargets& targets,
                        int threads) {
    const std::string name = path.string();
    DcmFileFormat file;
    const OFCondition loaded = file.loadFile(name.c_str());
    if (loaded.bad()) return Error{format("Cannot read '{}': {}.", name, loaded.text())};
    DcmDataset& ds = *file.getDataset();
    DcmElement* element = nullptr;
    if (ds.findAndGetElement(DCM_PixelData, element).bad() || !element) {
        return Error{format("'{}' has no pixel data (7FE0,0010).", name)};
    }
    if (isJpeg2000TransferSyntax(fmt.transferSyntaxUid))
        return decodeJpeg2000File(name, ds, *element, fmt, invert, targets, threads);
    const DcmXfer xfer(ds.getOriginalXfer());
    if (xfer.isEncapsulated()) {
        const OFCondition decoded = ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr);
        if (decoded.bad() || !ds.canWriteXfer(EXS_LittleEndianExplicit)) {
            return Error{format("Cannot decode '{}' ({}): {}.", name, xfer.getXferName(),
                                decoded.bad() ? decoded.text() : "no decoder for this transfer syntax")};
        }
    }
    const std::size_t pixels = static_cast<std::size_t>(fmt.rows) * static_cast<std::size_t>(fmt.columns);
    const int frames = std::max(1, static_cast<int>(targets.empty() ? 1 : targets.rbegin()->first + 1));
    const std::size_t needBytes =
        pixels * static_cast<std::size_t>(frames) * static_cast<std::size_t>(fmt.bitsAllocated / 8);
    const Uint16* words = nullptr;
    const Uint8* bytes = nullptr;
    OFCondition got;
    if (fmt.bitsAllocated == 16) {
        got = element->getUint16Array(const_cast<Uint16*&>(words));
    } else {
        got = element->getUint8Array(const_cast<Uint8*&>(bytes));
        if (got.bad()) {
            Uint16* w = nullptr;
            got = element->getUint16Array(w);
            bytes = reinterpret_cast<const Uint8*>(w);
        }
    }
    if (got.bad() || (!words && !bytes)) {
        return Error{format("Cannot read the pixel data of '{}': {}.", name, got.text())};
    }
    if (element->getLength() < needBytes) {
        return Error{format("'{}' is truncated: its pixel data holds {} bytes, but {} frames of {} x {} pixels "
                            "need {}.",
                            name, element->getLength(), frames, fmt.columns, fmt.rows, needBytes)};
    }
    long clamped = 0;
    for (const auto& [frameIndex, target] : targets) {
        const std::size_t start = static_cast<std::size_t>(frameIndex) * pixels;
        clamped += words ? storeFrame(words + start, pixels, *target.first, fmt, invert, target.second)
                         : storeFrame(bytes + start, pixels, *target.first, fmt, invert, target.second);
    }
    return clamped;
}

// Adds `weight` times one row of bilinear samples of a source slice to
// `acc`: output column i samples the slice at (i + ox, y), and `outside`
// beyond its edges. ox and y are the same along the row, so the weights are
// too, and the loop is a plain weighted sum.
void accumulateRow(const int16_t* slice, int columns, int rows, double y, double ox, double weight, double outside,
                   double* acc, int count) {
    constexpr double kEdge = 1e-6;
    if (y < -kEdge || y > rows - 1 + kEdge) {
        for (int i = 0; i < count; ++i) acc[i] += weight * outside;
        return;
    }
    y = std::clamp(y, 0.0, static_cast<double>(rows - 1));
    const int y0 = std::min(static_cast<int>(y), std::max(rows - 2, 0));
    const int y1 = std::min(y0 + 1, rows - 1);
    const double fy = y - y0;
    const int16_t* r0 = slice + static_cast<std::size_t>(y0) * static_cast<std::size_t>(columns);
    const int16_t* r1 = slice + static_cast<std::size_t>(y1) * static_cast<std::size_t>(columns);
    // Columns whose x lies on the slice.
    const int first = std::clamp(static_cast<int>(std::ceil(-kEdge - ox)), 0, count);
    const int last = std::clamp(static_cast<int>(std::floor(columns - 1 + kEdge - ox)) + 1, first, count);
    for (int i = 0; i < first; ++i) acc[i] += weight * outside;
    for (int i = last; i < count; ++i) acc[i] += weight * outside;
    const double shift = std::floor(ox);
    const double fx = ox - shift;
    const int base = static_cast<int>(shift);
    const double w00 = weight * (1 - fx) * (1 - fy);
    const double w10 = weight * fx * (1 - fy);
    const double w01 = weight * (1 - fx) * fy;
    const double w11 = weight * fx * fy;
    for (int i = first; i < last; ++i) {
        const int x0 = std::clamp(i + base, 0, columns - 1);
        const int x1 = std::min(x0 + 1, columns - 1);
        acc[i] += w00 * r0[x0] + w10 * r0[x1] + w01 * r1[x0] + w11 * r1[x1];
    }
}

std::vector<int16_t> resampleStack(const SliceLayout& layout, const std::vector<int16_t>& source, int threads) {
    const glm::ivec3 out = layout.geometry.dimensions;
    const int columns = layout.sourceSize.x;
    const int rows = layout.sourceSize.y;
    const std::size_t slicePixels = static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
    const double outside = static_cast<double>(*std::min_element(source.begin(), source.end()));
    auto voxels = zeroedVector<int16_t>(static_cast<std::size_t>(out.x) * static_cast<std::size_t>(out.y) *
                                        static_cast<std::size_t>(out.z));
    const double first = layout.planes.front().along;
    // The source plane below each output slice, found in order once, so
    // that the slices can then be resampled in any order.
    std::vector<std::size_t> below(static_cast<std::size_t>(out.z));
    for (std::size_t k = 0, m = 0; k < below.size(); ++k) {
        const double along = first + static_cast<double>(k) * layout.sliceMm;
        while (m + 2 < layout.planes.size() && layout.planes[m + 1].along <= along) ++m;
        below[k] = m;
    }
    parallelFor(below.size(), threads, [&](std::size_t slice) {
        const int k = static_cast<int>(slice);
        const std::size_t m = below[slice];
        const double along = first + k * layout.sliceMm;
        const std::size_t m1 = std::min(m + 1, layout.planes.size() - 1);
        const double span = layout.planes[m1].along - layout.planes[m].along;
        double t = span > 0.0 ? std::clamp((along - layout.planes[m].along) / span, 0.0, 1.0) : 0.0;
        // An output slice on a source slice (up to rounding) samples only it.
        if (t < 1e-9) t = 0.0;
        if (t > 1.0 - 1e-9) t = 1.0;
        const int16_t* a = source.data() + m * slicePixels;
        const int16_t* b = source.data() + m1 * slicePixels;
        const glm::dvec2 oa = layout.offsets[m];
        const glm::dvec2 ob = layout.offsets[m1];
        int16_t* dst = voxels.data() +
                       static_cast<std::size_t>(k) * static_cast<std::size_t>(out.x) * static_cast<std::size_t>(out.y);
        std::vector<double> acc(static_cast<std::size_t>(out.x));
        for (int j = 0; j < out.y; ++j) {
            std::fill(acc.begin(), acc.end(), 0.0);
            if (t < 1.0) accumulateRow(a, columns, rows, j + oa.y, oa.x, 1.0 - t, outside, acc.data(), out.x);
            if (t > 0.0) accumulateRow(b, columns, rows, j + ob.y, ob.x, t, outside, acc.data(), out.x);
            int16_t* row = dst + static_cast<std::size_t>(j) * static_cast<std::size_t>(out.x);
            for (int i = 0; i < out.x; ++i)
                row[i] = static_cast<int16_t>(std::lround(acc[static_cast<std::size_t>(i)]));
        }
    });
    return voxels;
}

// Files decoded at once: `wanted` threads, fewer when that many files' data
// (read, and a decoded copy beside a compressed one: three times the
// largest file, counted generously) would not fit in the import's limit
// beside the `needed` bytes of the volume itself. At least one.
int decodingThreads(int wanted, const DicomSeries& series, std::size_t needed, const ImportLimits& limits) {
    const int threads = wanted > 0 ? wanted : availableCores();
    std::uintmax_t largest = 0;
    std::error_code ec;
    for (const auto& file : series.files) largest = std::max(largest, fs::file_size(file.first, ec));
    const std::size_t perFile = std::max<std::size_t>(3 * static_cast<std::size_t>(largest), 1);
    const std::size_t room = limits.maxBytes > needed ? limits.maxBytes - needed : 0;
    return static_cast<int>(std::clamp<std::size_t>(room / perFile, 1, static_cast<std::size_t>(threads)));
}

}  // namespace

namespace {
Result<ImportedCase> importDicomSeriesUnguarded(const DicomSeries& series, const ImportLimits& limits);
}  // namespace

// DCMTK may throw on damaged pixel data; nothing escapes the layer.
Result<ImportedCase> importDicomSeries(const DicomSeries& series, const ImportLimits& limits) {
    try {
        return importDicomSeriesUnguarded(series, limits);
    } catch (const std::exception& e) {
        return Error{format("Importing the series {} failed inside DCMTK: {}.", series.uid, e.what())};
    } catch (...) {
        return Error{format("Importing the series {} failed inside DCMTK.", series.uid)};
    }
}

namespace {
Result<ImportedCase> importDicomSeriesUnguarded(const DicomSeries& series, const ImportLimits& limits) {
    ensureDicomCodecs();
    if (series.frames.empty()) return Error{format("The series {} has no images.", series.uid)};
    if (!series.damaged.empty()) {
        return Error{format("A file of the series cannot be read: {}", series.damaged.front())};
    }
    VOLFOCUS_TRY(checkPixelFormat(series));

    CaseInfo info;
    info.patientName = series.patientName;
    info.patientId = series.patientId;
    info.studyDate = series.studyDate;
    info.studyDescription = series.studyDescription;
    info.studyUid = series.studyUid;
    info.seriesUid = series.uid;
    info.seriesDescription = series.description;
    info.patientBirthDate = series.patientBirthDate;
    info.patientSex = series.patientSex;
    info.studyTime = series.studyTime;
    info.studyId = series.studyId;
    info.accessionNumber = series.accessionNumber;
    info.referringPhysician = series.referringPhysician;
    info.frameOfReferenceUid = series.frameOfReferenceUid;
    info.sopClassUid = series.sopClassUid;
    info.characterSet = series.characterSet;
    for (const DicomFrame& f : series.frames) {
        // A multi-frame file is one instance however many frames it holds.
        if (!f.sopInstanceUid.empty() && std::find(info.sopInstanceUids.begin(), info.sopInstanceUids.end(),
                                                   f.sopInstanceUid) == info.sopInstanceUids.end())
            info.sopInstanceUids.push_back(f.sopInstanceUid);
    }
    info.modality = series.modality;
    info.seriesNumber = series.number;
    info.windows = series.windows;
    info.sourceKind = "dicom";
    info.sourceFiles = static_cast<int>(series.files.size());

    VOLFOCUS_TRY(const SliceLayout& layout, layoutFromGeometry(series, info.warnings));
    info.resampled = layout.resample;

    const std::size_t sourceBytes = static_cast<std::size_t>(layout.sourceSize.x) *
                                    static_cast<std::size_t>(layout.sourceSize.y) *
                                    static_cast<std::size_t>(layout.sourceSize.z) * sizeof(int16_t);
    const std::size_t outputBytes = layout.geometry.voxelCount() * sizeof(int16_t);
    const std::size_t needed = layout.resample ? sourceBytes + outputBytes : outputBytes;
    if (needed > limits.maxBytes) {
        return Error{format("The series {} needs {} MB ({} slices of {} x {} pixels{}); the import limit is {} MB.",
                            series.number, needed >> 20, layout.sourceSize.z, layout.sourceSize.x, layout.sourceSize.y,
                            layout.resample ? ", and the resampled grid" : "", limits.maxBytes >> 20)};
    }

    const bool monochrome1 = series.format.photometric == "MONOCHROME1";
    // Rescaled CT values are Hounsfield units whatever the display polarity;
    // for other images MONOCHROME1 means low values are bright.
    const bool invert = monochrome1 && series.modality != "CT";
    if (monochrome1) {
        info.warnings.push_back(invert ? "The images are MONOCHROME1; their values were inverted so that bright "
                                         "is high."
                                       : "The images are MONOCHROME1; their rescaled values are kept as "
                                         "Hounsfield units.");
    }
    const auto lossy = std::find_if(series.files.begin(), series.files.end(),
                                    [](const auto& f) { return isLossyTransferSyntax(f.second.transferSyntaxUid); });
    if (lossy != series.files.end()) {
        info.warnings.push_back(format("The images were stored with lossy compression ({}, {}): their values may "
                                       "differ slightly from what the scanner measured.",
                                       lossy->second.transferSyntaxName, lossy->second.transferSyntaxUid));
    }
    if (series.modality != "CT") {
        info.warnings.push_back(format("The modality is {}, not CT: the values are not Hounsfield units.",
                                       series.modality.empty() ? "unknown" : series.modality));
    }

    auto stack = zeroedVector<int16_t>(sourceBytes / sizeof(int16_t));
    const std::size_t slicePixels =
        static_cast<std::size_t>(layout.sourceSize.x) * static_cast<std::size_t>(layout.sourceSize.y);
    // Group the planes by file so that each file is read and decoded once.
    std::map<fs::path, FrameTargets> byFile;
    for (std::size_t m = 0; m < layout.planes.size(); ++m) {
        const DicomFrame* f = layout.planes[m].frame;
        byFile[f->file][f->frame] = {f, stack.data() + m * slicePixels};
    }
    std::map<fs::path, const DicomPixelFormat*> formats;
    for (const auto& [file, fmt] : series.files) formats[file] = &fmt;
    // Each file on a thread of its own, or, for a single multi-frame file,
    // each frame; every one writes only its own slices of the stack.
    const int threads = decodingThreads(limits.threads, series, needed, limits);
    std::vector<std::pair<const fs::path*, const FrameTargets*>> files;
    for (const auto& [file, targets] : byFile) files.push_back({&file, &targets});
    const int framesThreads = files.size() == 1 ? threads : 1;
    std::vector<std::optional<Result<long>>> decoded(files.size());
    parallelFor(files.size(), threads, [&](std::size_t f) {
        const std::string& uid = series.uid;
        // An exception must not leave its thread (importDicomSeries catches
        // those of this one).
        try {
            decoded[f] =
                decodeFile(*files[f].first, *formats.at(*files[f].first), invert, *files[f].second, framesThreads);
        } catch (const std::exception& e) {
            decoded[f] = Error{format("Importing the series {} failed inside DCMTK: {}.", uid, e.what())};
        } catch (...) {
            decoded[f] = Error{format("Importing the series {} failed inside DCMTK.", uid)};
        }
    });
    // The first file that failed, in the order one thread reads them.
    long clamped = 0;
    for (auto& file : decoded) {
        if (!*file) return Error{file->error()};
        clamped += **file;
    }
    if (clamped > 0) {
        info.warnings.push_back(format("{} voxels had values outside -32768 to 32767 after rescaling and were "
                                       "clamped.",
                                       clamped));
    }
    std::vector<int16_t> voxels = layout.resample ? resampleStack(layout, stack, limits.threads) : std::move(stack);
    VOLFOCUS_TRY(auto volume, Volume::create(layout.geometry, std::move(voxels)));
    return ImportedCase{std::move(volume), std::move(info)};
}
}  // namespace

}  // namespace volfocus::io
