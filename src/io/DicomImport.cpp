#include "io/DicomImport.h"

#include "core/Format.h"
#include "io/DicomCodecs.h"

#include <dcmtk/config/osconfig.h>
#include <dcmtk/dcmdata/dctk.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace volfocus {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// One slice of the output stack before any resampling: where it is, and
// which frame of which file holds its pixels.
struct Plane {
    const DicomFrame* frame;
    double along;  // position on the slice normal, mm
};

struct Layout {
    glm::ivec3 sourceSize{0};  // columns, rows, slices
    glm::dvec3 row{1, 0, 0};    // unit LPS direction along a row (+i)
    glm::dvec3 column{0, 1, 0}; // unit direction down a column (+j)
    glm::dvec3 normal{0, 0, 1}; // row x column (+k)
    glm::dvec2 pixelMm{1.0};    // along a row, down a column
    double sliceMm = 1.0;
    std::vector<Plane> planes;  // sorted along the normal
    bool resample = false;
    VolumeGeometry geometry;    // of the output grid
    // Output voxel (0,0,k) in each source plane's pixel coordinates is
    // (offset.x, offset.y): i + offset.x is the source column.
    std::vector<glm::dvec2> offsets;
};

std::string describe(const DicomFrame& f) {
    if (f.frame == 0) return format("'{}'", f.file.string());
    return format("frame {} of '{}'", f.frame + 1, f.file.string());
}

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

Result<void> checkPixelFormat(const DicomSeries& series) {
    const DicomPixelFormat& first = series.format;
    for (const auto& [file, fmt] : series.files) {
        const std::string name = file.string();
        if (!isSupportedTransferSyntax(fmt.transferSyntaxUid)) {
            return Error{format("'{}' uses an unsupported transfer syntax, {} ({}); VolFocus decodes "
                                "uncompressed, RLE, JPEG and JPEG-LS images.",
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
        if (fmt.rows < 1 || fmt.columns < 1 || fmt.rows > kMaxVolumeDimension ||
            fmt.columns > kMaxVolumeDimension) {
            return Error{format("'{}' declares {} x {} pixels; each side must be 1 to {}.", name, fmt.columns,
                                fmt.rows, kMaxVolumeDimension)};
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

Result<Layout> layoutFromGeometry(const DicomSeries& series, std::vector<std::string>& warnings) {
    Layout layout;
    const DicomFrame& first = series.frames.front();
    const bool anyGeometry = std::any_of(series.frames.begin(), series.frames.end(),
                                         [](const DicomFrame& f) { return f.hasGeometry; });
    const bool allGeometry = std::all_of(series.frames.begin(), series.frames.end(),
                                         [](const DicomFrame& f) { return f.hasGeometry; });
    if (anyGeometry && !allGeometry) {
        const auto missing = std::find_if(series.frames.begin(), series.frames.end(),
                                          [](const DicomFrame& f) { return !f.hasGeometry; });
        return Error{format("{} has no Image Position or Orientation (Patient) (0020,0032/0037) while other "
                            "slices of the series have; the slices cannot be placed.",
                            describe(*missing))};
    }
    layout.pixelMm = {first.pixelSpacing[1], first.pixelSpacing[0]};
    if (!(layout.pixelMm.x > 0.0) || !(layout.pixelMm.y > 0.0) || !std::isfinite(layout.pixelMm.x) ||
        !std::isfinite(layout.pixelMm.y)) {
        return Error{format("{} has a Pixel Spacing (0028,0030) of {} \\ {} mm; it must be positive.",
                            describe(first), first.pixelSpacing[0], first.pixelSpacing[1])};
    }
    const double fallbackSpacing = series.spacingBetweenSlices > 0.0 ? series.spacingBetweenSlices
                                   : series.sliceThickness > 0.0     ? series.sliceThickness
                                                                     : 1.0;
    if (allGeometry) {
        const double rowLength = glm::length(first.rowDirection);
        const double columnLength = glm::length(first.columnDirection);
        if (!(rowLength > 0.5 && rowLength < 1.5 && columnLength > 0.5 && columnLength < 1.5) ||
            std::abs(glm::dot(first.rowDirection, first.columnDirection)) > 1e-3 * rowLength * columnLength) {
            return Error{format("{} has an Image Orientation (Patient) (0020,0037) whose row and column "
                                "directions are not perpendicular unit vectors.",
                                describe(first))};
        }
        layout.row = glm::normalize(first.rowDirection);
        layout.normal = glm::normalize(glm::cross(layout.row, glm::normalize(first.columnDirection)));
        layout.column = glm::cross(layout.normal, layout.row);
        for (const DicomFrame& f : series.frames) {
            const double fr = glm::length(f.rowDirection);
            const double fc = glm::length(f.columnDirection);
            if (!(fr > 0.5 && fr < 1.5 && fc > 0.5 && fc < 1.5) || !std::isfinite(glm::dot(f.position, f.position))) {
                return Error{format("{} has an Image Position or Orientation (Patient) (0020,0032/0037) that is not "
                                    "a valid position and pair of unit vectors.",
                                    describe(f))};
            }
            const double dr = glm::length(f.rowDirection / fr - layout.row);
            const double dc = glm::length(f.columnDirection / fc - layout.column);
            if (!(dr <= 2e-3 && dc <= 2e-3)) {
                return Error{format("{} is oriented differently from {}; a series must have one slice "
                                    "orientation.",
                                    describe(f), describe(first))};
            }
            if (!(std::abs(f.pixelSpacing[0] - first.pixelSpacing[0]) <= 1e-4 * first.pixelSpacing[0]) ||
                !(std::abs(f.pixelSpacing[1] - first.pixelSpacing[1]) <= 1e-4 * first.pixelSpacing[1])) {
                return Error{format("{} has a pixel spacing of {} \\ {} mm but {} has {} \\ {} mm; a series "
                                    "must have one pixel spacing.",
                                    describe(f), f.pixelSpacing[0], f.pixelSpacing[1], describe(first),
                                    first.pixelSpacing[0], first.pixelSpacing[1])};
            }
            layout.planes.push_back({&f, glm::dot(f.position, layout.normal)});
        }
        std::stable_sort(layout.planes.begin(), layout.planes.end(),
                         [](const Plane& a, const Plane& b) { return a.along < b.along; });
    } else {
        warnings.push_back(format("The images carry no patient position or orientation (0020,0032/0037); "
                                  "they were stacked in Instance Number order, {} mm apart.",
                                  fallbackSpacing));
        for (const DicomFrame& f : series.frames) layout.planes.push_back({&f, 0.0});
        std::stable_sort(layout.planes.begin(), layout.planes.end(), [](const Plane& a, const Plane& b) {
            if (a.frame->instanceNumber != b.frame->instanceNumber)
                return a.frame->instanceNumber < b.frame->instanceNumber;
            if (a.frame->file != b.frame->file) return a.frame->file < b.frame->file;
            return a.frame->frame < b.frame->frame;
        });
        for (std::size_t m = 0; m < layout.planes.size(); ++m)
            layout.planes[m].along = static_cast<double>(m) * fallbackSpacing;
    }

    // Duplicate positions: the same instance twice is dropped, two different
    // images in one place are refused.
    const double duplicateMm = 1e-3 * std::min(layout.pixelMm.x, layout.pixelMm.y) + 1e-4;
    for (std::size_t m = 1; m < layout.planes.size();) {
        const Plane& a = layout.planes[m - 1];
        const Plane& b = layout.planes[m];
        if (b.along - a.along > duplicateMm) {
            ++m;
            continue;
        }
        if (!a.frame->sopInstanceUid.empty() && a.frame->sopInstanceUid == b.frame->sopInstanceUid &&
            a.frame->frame == b.frame->frame) {
            warnings.push_back(format("{} is a copy of {}; the copy was ignored.", describe(*b.frame),
                                      describe(*a.frame)));
            layout.planes.erase(layout.planes.begin() + static_cast<std::ptrdiff_t>(m));
            continue;
        }
        return Error{format("{} and {} are both at {} mm along the slice normal; the series has two "
                            "different slices in one place.",
                            describe(*a.frame), describe(*b.frame), a.along)};
    }

    const std::size_t n = layout.planes.size();
    layout.sourceSize = {series.format.columns, series.format.rows, static_cast<int>(n)};
    if (n == 1) {
        layout.sliceMm = fallbackSpacing;
        warnings.push_back(format("The series has a single slice; it was given a thickness of {} mm.",
                                  fallbackSpacing));
    } else {
        std::vector<double> gaps;
        for (std::size_t m = 1; m < n; ++m) gaps.push_back(layout.planes[m].along - layout.planes[m - 1].along);
        layout.sliceMm = median(gaps);
        double worst = 0.0;
        for (std::size_t m = 1; m < n; ++m) {
            const double gap = gaps[m - 1];
            // DICOM's gap rule: more than 1.5 spacings means missing slices.
            if (gap > 1.5 * layout.sliceMm) {
                return Error{format("Slice {} ({}) is {} mm from slice {} ({}); the series spacing is {} mm, "
                                    "so slices are missing.",
                                    m + 1, describe(*layout.planes[m].frame), gap, m,
                                    describe(*layout.planes[m - 1].frame), layout.sliceMm)};
            }
            worst = std::max(worst, std::abs(gap - layout.sliceMm));
        }
        if (worst > 0.01 * layout.sliceMm) {
            layout.resample = true;
            warnings.push_back(format("The slice spacing varies by up to {} mm around {} mm; the slices were "
                                      "resampled onto a regular grid.",
                                      worst, layout.sliceMm));
        }
    }

    // Shear: positions that step sideways within the slice plane as well as
    // along the normal (gantry tilt, 0018,1120).
    const glm::dvec3 origin0 = layout.planes.front().frame->position;
    double maxShiftPixels = 0.0;
    std::vector<glm::dvec2> inPlane;
    for (const Plane& p : layout.planes) {
        const glm::dvec3 d = allGeometry ? p.frame->position - origin0 : glm::dvec3(0.0);
        const glm::dvec2 shift{glm::dot(d, layout.row) / layout.pixelMm.x,
                               glm::dot(d, layout.column) / layout.pixelMm.y};
        inPlane.push_back(shift);
        maxShiftPixels = std::max({maxShiftPixels, std::abs(shift.x), std::abs(shift.y)});
    }
    if (maxShiftPixels > 0.05) {
        layout.resample = true;
        const glm::dvec3 stack = layout.planes.back().frame->position - origin0;
        const double tilt =
            std::acos(std::clamp(std::abs(glm::dot(glm::normalize(stack), layout.normal)), 0.0, 1.0)) * 180.0 / kPi;
        warnings.push_back(format("The slices are sheared by {} degrees (gantry tilt); they were resampled "
                                  "onto a regular grid perpendicular to the slices.",
                                  std::round(tilt * 100.0) / 100.0));
    }

    glm::ivec3 outSize = layout.sourceSize;
    glm::dvec2 low{0.0};
    if (layout.resample) {
        // The output grid keeps the first slice's pixel grid and grows to
        // hold every slice's extent.
        glm::dvec2 high{0.0};
        for (const glm::dvec2& s : inPlane) {
            low = glm::min(low, s);
            high = glm::max(high, s);
        }
        low = glm::floor(low + 1e-6);
        high = glm::ceil(high - 1e-6);
        outSize.x = layout.sourceSize.x + static_cast<int>(high.x - low.x);
        outSize.y = layout.sourceSize.y + static_cast<int>(high.y - low.y);
        const double length = layout.planes.back().along - layout.planes.front().along;
        outSize.z = static_cast<int>(std::lround(length / layout.sliceMm)) + 1;
    }
    for (const glm::dvec2& s : inPlane) layout.offsets.push_back(low - s);

    VolumeGeometry& g = layout.geometry;
    g.dimensions = outSize;
    g.spacingMm = {layout.pixelMm.x, layout.pixelMm.y, layout.sliceMm};
    g.voxelToLps = glm::dmat4(1.0);
    g.voxelToLps[0] = glm::dvec4(layout.row * layout.pixelMm.x, 0.0);
    g.voxelToLps[1] = glm::dvec4(layout.column * layout.pixelMm.y, 0.0);
    g.voxelToLps[2] = glm::dvec4(layout.normal * layout.sliceMm, 0.0);
    const glm::dvec3 origin = origin0 + low.x * layout.pixelMm.x * layout.row + low.y * layout.pixelMm.y * layout.column;
    g.voxelToLps[3] = glm::dvec4(allGeometry ? origin : glm::dvec3(0.0), 1.0);
    if (auto valid = validateGeometry(g); !valid) return valid.error();
    return layout;
}

// Stored word -> HU for every word the file can hold: the mask and sign
// extension of (0028,0101-0103), MONOCHROME1 inversion and the rescale of
// (0028,1052/1053) in one table.
struct ValueTable {
    std::vector<int16_t> hu;
    std::vector<bool> clamped;
};

ValueTable buildValueTable(const DicomPixelFormat& fmt, double slope, double intercept, bool invert) {
    const std::size_t size = std::size_t{1} << fmt.bitsAllocated;
    ValueTable table{std::vector<int16_t>(size), std::vector<bool>(size, false)};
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
    }
    return table;
}

// Decodes every frame of one file into the slots `targets` names (frame
// index -> first voxel of its slice in `out`).
Result<long> decodeFile(const fs::path& path, const DicomPixelFormat& fmt, bool invert,
                        const std::map<int, std::pair<const DicomFrame*, int16_t*>>& targets) {
    const std::string name = path.string();
    DcmFileFormat file;
    const OFCondition loaded = file.loadFile(name.c_str());
    if (loaded.bad()) return Error{format("Cannot read '{}': {}.", name, loaded.text())};
    DcmDataset& ds = *file.getDataset();
    const DcmXfer xfer(ds.getOriginalXfer());
    if (xfer.isEncapsulated()) {
        const OFCondition decoded = ds.chooseRepresentation(EXS_LittleEndianExplicit, nullptr);
        if (decoded.bad() || !ds.canWriteXfer(EXS_LittleEndianExplicit)) {
            return Error{format("Cannot decode '{}' ({}): {}.", name, xfer.getXferName(),
                                decoded.bad() ? decoded.text() : "no decoder for this transfer syntax")};
        }
    }
    DcmElement* element = nullptr;
    if (ds.findAndGetElement(DCM_PixelData, element).bad() || !element) {
        return Error{format("'{}' has no pixel data (7FE0,0010).", name)};
    }
    const std::size_t pixels = static_cast<std::size_t>(fmt.rows) * static_cast<std::size_t>(fmt.columns);
    const int frames = std::max(1, static_cast<int>(targets.empty() ? 1 : targets.rbegin()->first + 1));
    const std::size_t needBytes = pixels * static_cast<std::size_t>(frames) *
                                  static_cast<std::size_t>(fmt.bitsAllocated / 8);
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
        const DicomFrame& frame = *target.first;
        const ValueTable table = buildValueTable(fmt, frame.rescaleSlope, frame.rescaleIntercept, invert);
        const bool mayClamp = std::find(table.clamped.begin(), table.clamped.end(), true) != table.clamped.end();
        int16_t* out = target.second;
        const std::size_t start = static_cast<std::size_t>(frameIndex) * pixels;
        if (words) {
            for (std::size_t p = 0; p < pixels; ++p) out[p] = table.hu[words[start + p]];
            if (mayClamp)
                for (std::size_t p = 0; p < pixels; ++p) clamped += table.clamped[words[start + p]] ? 1 : 0;
        } else {
            for (std::size_t p = 0; p < pixels; ++p) out[p] = table.hu[bytes[start + p]];
            if (mayClamp)
                for (std::size_t p = 0; p < pixels; ++p) clamped += table.clamped[bytes[start + p]] ? 1 : 0;
        }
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

std::vector<int16_t> resampleStack(const Layout& layout, const std::vector<int16_t>& source) {
    const glm::ivec3 out = layout.geometry.dimensions;
    const int columns = layout.sourceSize.x;
    const int rows = layout.sourceSize.y;
    const std::size_t slicePixels = static_cast<std::size_t>(columns) * static_cast<std::size_t>(rows);
    const double outside = static_cast<double>(*std::min_element(source.begin(), source.end()));
    std::vector<int16_t> voxels(static_cast<std::size_t>(out.x) * static_cast<std::size_t>(out.y) *
                                static_cast<std::size_t>(out.z));
    std::vector<double> acc(static_cast<std::size_t>(out.x));
    const double first = layout.planes.front().along;
    std::size_t m = 0;
    for (int k = 0; k < out.z; ++k) {
        const double along = first + k * layout.sliceMm;
        while (m + 2 < layout.planes.size() && layout.planes[m + 1].along <= along) ++m;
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
        int16_t* dst = voxels.data() + static_cast<std::size_t>(k) * static_cast<std::size_t>(out.x) *
                                           static_cast<std::size_t>(out.y);
        for (int j = 0; j < out.y; ++j) {
            std::fill(acc.begin(), acc.end(), 0.0);
            if (t < 1.0) accumulateRow(a, columns, rows, j + oa.y, oa.x, 1.0 - t, outside, acc.data(), out.x);
            if (t > 0.0) accumulateRow(b, columns, rows, j + ob.y, ob.x, t, outside, acc.data(), out.x);
            int16_t* row = dst + static_cast<std::size_t>(j) * static_cast<std::size_t>(out.x);
            for (int i = 0; i < out.x; ++i) row[i] = static_cast<int16_t>(std::lround(acc[static_cast<std::size_t>(i)]));
        }
    }
    return voxels;
}

} // namespace

namespace {
Result<ImportedCase> importDicomSeriesUnguarded(const DicomSeries& series, const ImportLimits& limits);
} // namespace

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
    if (auto ok = checkPixelFormat(series); !ok) return ok.error();

    CaseInfo info;
    info.patientName = series.patientName;
    info.patientId = series.patientId;
    info.studyDate = series.studyDate;
    info.studyDescription = series.studyDescription;
    info.studyUid = series.studyUid;
    info.seriesUid = series.uid;
    info.seriesDescription = series.description;
    info.modality = series.modality;
    info.seriesNumber = series.number;
    info.windows = series.windows;
    info.sourceKind = "dicom";
    info.sourceFiles = static_cast<int>(series.files.size());

    auto layoutResult = layoutFromGeometry(series, info.warnings);
    if (!layoutResult) return layoutResult.error();
    const Layout& layout = layoutResult.value();
    info.resampled = layout.resample;

    const std::size_t sourceBytes = static_cast<std::size_t>(layout.sourceSize.x) *
                                    static_cast<std::size_t>(layout.sourceSize.y) *
                                    static_cast<std::size_t>(layout.sourceSize.z) * sizeof(int16_t);
    const std::size_t outputBytes = layout.geometry.voxelCount() * sizeof(int16_t);
    const std::size_t needed = layout.resample ? sourceBytes + outputBytes : outputBytes;
    if (needed > limits.maxBytes) {
        return Error{format("The series {} needs {} MB ({} slices of {} x {} pixels{}); the import limit is {} MB.",
                            series.number, needed >> 20, layout.sourceSize.z, layout.sourceSize.x,
                            layout.sourceSize.y, layout.resample ? ", and the resampled grid" : "",
                            limits.maxBytes >> 20)};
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
    if (series.modality != "CT") {
        info.warnings.push_back(format("The modality is {}, not CT: the values are not Hounsfield units.",
                                       series.modality.empty() ? "unknown" : series.modality));
    }

    std::vector<int16_t> stack(sourceBytes / sizeof(int16_t));
    const std::size_t slicePixels =
        static_cast<std::size_t>(layout.sourceSize.x) * static_cast<std::size_t>(layout.sourceSize.y);
    // Group the planes by file so that each file is read and decoded once.
    std::map<fs::path, std::map<int, std::pair<const DicomFrame*, int16_t*>>> byFile;
    for (std::size_t m = 0; m < layout.planes.size(); ++m) {
        const DicomFrame* f = layout.planes[m].frame;
        byFile[f->file][f->frame] = {f, stack.data() + m * slicePixels};
    }
    std::map<fs::path, const DicomPixelFormat*> formats;
    for (const auto& [file, fmt] : series.files) formats[file] = &fmt;
    long clamped = 0;
    for (const auto& [file, targets] : byFile) {
        auto decoded = decodeFile(file, *formats.at(file), invert, targets);
        if (!decoded) return decoded.error();
        clamped += decoded.value();
    }
    if (clamped > 0) {
        info.warnings.push_back(format("{} voxels had values outside -32768 to 32767 after rescaling and were "
                                       "clamped.",
                                       clamped));
    }
    std::vector<int16_t> voxels = layout.resample ? resampleStack(layout, stack) : std::move(stack);
    auto volume = Volume::create(layout.geometry, std::move(voxels));
    if (!volume) return volume.error();
    return ImportedCase{std::move(volume).value(), std::move(info)};
}
} // namespace

} // namespace volfocus
