#include "io/SliceLayout.h"

#include "core/Format.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

namespace {

constexpr double kPi = 3.14159265358979323846;

double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// A direction of Image Orientation (Patient) as written: a unit vector give
// or take the rounding of its decimal strings.
bool nearUnit(double length) { return length > 0.5 && length < 1.5; }

}  // namespace

std::string describeFrame(const DicomFrame& f) {
    if (f.frame == 0) return format("'{}'", f.file.string());
    return format("frame {} of '{}'", f.frame + 1, f.file.string());
}

double fallbackSliceSpacing(const DicomSeries& series) {
    return series.spacingBetweenSlices > 0.0 ? series.spacingBetweenSlices
           : series.sliceThickness > 0.0     ? series.sliceThickness
                                             : 1.0;
}

Result<void> placeByPosition(const DicomSeries& series, SliceLayout& layout) {
    const DicomFrame& first = series.frames.front();
    const double rowLength = glm::length(first.rowDirection);
    const double columnLength = glm::length(first.columnDirection);
    if (!(nearUnit(rowLength) && nearUnit(columnLength)) ||
        std::abs(glm::dot(first.rowDirection, first.columnDirection)) > 1e-3 * rowLength * columnLength) {
        return Error{format("{} has an Image Orientation (Patient) (0020,0037) whose row and column "
                            "directions are not perpendicular unit vectors.",
                            describeFrame(first))};
    }
    layout.row = glm::normalize(first.rowDirection);
    layout.normal = glm::normalize(glm::cross(layout.row, glm::normalize(first.columnDirection)));
    layout.column = glm::cross(layout.normal, layout.row);
    for (const DicomFrame& f : series.frames) {
        const double fr = glm::length(f.rowDirection);
        const double fc = glm::length(f.columnDirection);
        if (!(nearUnit(fr) && nearUnit(fc)) || !std::isfinite(glm::dot(f.position, f.position))) {
            return Error{format("{} has an Image Position or Orientation (Patient) (0020,0032/0037) that is not "
                                "a valid position and pair of unit vectors.",
                                describeFrame(f))};
        }
        const double dr = glm::length(f.rowDirection / fr - layout.row);
        const double dc = glm::length(f.columnDirection / fc - layout.column);
        if (!(dr <= 2e-3 && dc <= 2e-3)) {
            return Error{format("{} is oriented differently from {}; a series must have one slice "
                                "orientation.",
                                describeFrame(f), describeFrame(first))};
        }
        if (!(std::abs(f.pixelSpacing[0] - first.pixelSpacing[0]) <= 1e-4 * first.pixelSpacing[0]) ||
            !(std::abs(f.pixelSpacing[1] - first.pixelSpacing[1]) <= 1e-4 * first.pixelSpacing[1])) {
            return Error{format("{} has a pixel spacing of {} \\ {} mm but {} has {} \\ {} mm; a series "
                                "must have one pixel spacing.",
                                describeFrame(f), f.pixelSpacing[0], f.pixelSpacing[1], describeFrame(first),
                                first.pixelSpacing[0], first.pixelSpacing[1])};
        }
        layout.planes.push_back({&f, glm::dot(f.position, layout.normal)});
    }
    std::stable_sort(layout.planes.begin(), layout.planes.end(),
                     [](const SlicePlane& a, const SlicePlane& b) { return a.along < b.along; });
    return success();
}

void stackByInstanceNumber(const DicomSeries& series, double spacingMm, SliceLayout& layout) {
    for (const DicomFrame& f : series.frames) layout.planes.push_back({&f, 0.0});
    std::stable_sort(layout.planes.begin(), layout.planes.end(), [](const SlicePlane& a, const SlicePlane& b) {
        if (a.frame->instanceNumber != b.frame->instanceNumber)
            return a.frame->instanceNumber < b.frame->instanceNumber;
        if (a.frame->file != b.frame->file) return a.frame->file < b.frame->file;
        return a.frame->frame < b.frame->frame;
    });
    for (std::size_t m = 0; m < layout.planes.size(); ++m) layout.planes[m].along = static_cast<double>(m) * spacingMm;
}

Result<void> dropDuplicatePlanes(SliceLayout& layout, std::vector<std::string>& warnings) {
    const double duplicateMm = 1e-3 * std::min(layout.pixelMm.x, layout.pixelMm.y) + 1e-4;
    for (std::size_t m = 1; m < layout.planes.size();) {
        const SlicePlane& a = layout.planes[m - 1];
        const SlicePlane& b = layout.planes[m];
        if (b.along - a.along > duplicateMm) {
            ++m;
            continue;
        }
        if (!a.frame->sopInstanceUid.empty() && a.frame->sopInstanceUid == b.frame->sopInstanceUid &&
            a.frame->frame == b.frame->frame) {
            warnings.push_back(
                format("{} is a copy of {}; the copy was ignored.", describeFrame(*b.frame), describeFrame(*a.frame)));
            layout.planes.erase(layout.planes.begin() + static_cast<std::ptrdiff_t>(m));
            continue;
        }
        return Error{format("{} and {} are both at {} mm along the slice normal; the series has two "
                            "different slices in one place.",
                            describeFrame(*a.frame), describeFrame(*b.frame), a.along)};
    }
    return success();
}

Result<void> measureSliceSpacing(SliceLayout& layout, double fallbackMm, std::vector<std::string>& warnings) {
    const std::size_t n = layout.planes.size();
    if (n == 1) {
        layout.sliceMm = fallbackMm;
        warnings.push_back(format("The series has a single slice; it was given a thickness of {} mm.", fallbackMm));
        return success();
    }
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
                                m + 1, describeFrame(*layout.planes[m].frame), gap, m,
                                describeFrame(*layout.planes[m - 1].frame), layout.sliceMm)};
        }
        worst = std::max(worst, std::abs(gap - layout.sliceMm));
    }
    if (worst > 0.01 * layout.sliceMm) {
        layout.resample = true;
        warnings.push_back(format("The slice spacing varies by up to {} mm around {} mm; the slices were "
                                  "resampled onto a regular grid.",
                                  worst, layout.sliceMm));
    }
    return success();
}

std::vector<glm::dvec2> shearShifts(SliceLayout& layout, bool positioned, std::vector<std::string>& warnings) {
    // Positions that step sideways within the slice plane as well as along
    // the normal.
    const glm::dvec3 origin0 = layout.planes.front().frame->position;
    double maxShiftPixels = 0.0;
    std::vector<glm::dvec2> shifts;
    for (const SlicePlane& p : layout.planes) {
        const glm::dvec3 d = positioned ? p.frame->position - origin0 : glm::dvec3(0.0);
        const glm::dvec2 shift{glm::dot(d, layout.row) / layout.pixelMm.x,
                               glm::dot(d, layout.column) / layout.pixelMm.y};
        shifts.push_back(shift);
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
    return shifts;
}

Result<void> placeOutputGrid(SliceLayout& layout, const std::vector<glm::dvec2>& shifts, bool positioned) {
    glm::ivec3 outSize = layout.sourceSize;
    glm::dvec2 low{0.0};
    if (layout.resample) {
        glm::dvec2 high{0.0};
        for (const glm::dvec2& s : shifts) {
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
    for (const glm::dvec2& s : shifts) layout.offsets.push_back(low - s);

    VolumeGeometry& g = layout.geometry;
    g.dimensions = outSize;
    g.spacingMm = {layout.pixelMm.x, layout.pixelMm.y, layout.sliceMm};
    g.voxelToLps = glm::dmat4(1.0);
    g.voxelToLps[0] = glm::dvec4(layout.row * layout.pixelMm.x, 0.0);
    g.voxelToLps[1] = glm::dvec4(layout.column * layout.pixelMm.y, 0.0);
    g.voxelToLps[2] = glm::dvec4(layout.normal * layout.sliceMm, 0.0);
    const glm::dvec3 origin0 = layout.planes.front().frame->position;
    const glm::dvec3 origin =
        origin0 + low.x * layout.pixelMm.x * layout.row + low.y * layout.pixelMm.y * layout.column;
    g.voxelToLps[3] = glm::dvec4(positioned ? origin : glm::dvec3(0.0), 1.0);
    return validateGeometry(g);
}

Result<SliceLayout> layoutFromGeometry(const DicomSeries& series, std::vector<std::string>& warnings) {
    SliceLayout layout;
    const DicomFrame& first = series.frames.front();
    auto positioned = [](const DicomFrame& f) { return f.hasGeometry; };
    const bool anyGeometry = std::any_of(series.frames.begin(), series.frames.end(), positioned);
    const bool allGeometry = std::all_of(series.frames.begin(), series.frames.end(), positioned);
    if (anyGeometry && !allGeometry) {
        const auto missing = std::find_if_not(series.frames.begin(), series.frames.end(), positioned);
        return Error{format("{} has no Image Position or Orientation (Patient) (0020,0032/0037) while other "
                            "slices of the series have; the slices cannot be placed.",
                            describeFrame(*missing))};
    }
    layout.pixelMm = {first.pixelSpacing[1], first.pixelSpacing[0]};
    if (!(layout.pixelMm.x > 0.0) || !(layout.pixelMm.y > 0.0) || !std::isfinite(layout.pixelMm.x) ||
        !std::isfinite(layout.pixelMm.y)) {
        return Error{format("{} has a Pixel Spacing (0028,0030) of {} \\ {} mm; it must be positive.",
                            describeFrame(first), first.pixelSpacing[0], first.pixelSpacing[1])};
    }
    const double fallbackMm = fallbackSliceSpacing(series);
    if (allGeometry) {
        if (auto placed = placeByPosition(series, layout); !placed) return placed.error();
    } else {
        warnings.push_back(format("The images carry no patient position or orientation (0020,0032/0037); "
                                  "they were stacked in Instance Number order, {} mm apart.",
                                  fallbackMm));
        stackByInstanceNumber(series, fallbackMm, layout);
    }
    if (auto unique = dropDuplicatePlanes(layout, warnings); !unique) return unique.error();
    layout.sourceSize = {series.format.columns, series.format.rows, static_cast<int>(layout.planes.size())};
    if (auto spaced = measureSliceSpacing(layout, fallbackMm, warnings); !spaced) return spaced.error();
    const std::vector<glm::dvec2> shifts = shearShifts(layout, allGeometry, warnings);
    if (auto grid = placeOutputGrid(layout, shifts, allGeometry); !grid) return grid.error();
    return layout;
}

}  // namespace volfocus
