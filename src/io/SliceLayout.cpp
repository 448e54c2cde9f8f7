#include "io/SliceLayout.h"

#include "core/Format.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::io {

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

namespace {

// Steps that differ from a run's spacing by up to this fraction of it
// belong to the run: Image Position (Patient) (0020,0032) is a decimal
// string, rounded by each scanner, while protocols that change the spacing
// change it by far more (2.5 to 5 mm, 4 to 7 mm).
constexpr double kEvenFraction = 0.1;
// A new spacing takes at least this many even steps in a row (or every
// step of a shorter series); a shorter stretch is lone steps between runs,
// each a transition or a gap.
constexpr std::size_t kSpacingRunSteps = 3;
// DICOM's gap rule: a step of more than 1.5 spacings means missing slices.
constexpr double kGapSpacings = 1.5;

bool evenWith(double stepMm, double spacingMm) { return std::abs(stepMm - spacingMm) <= kEvenFraction * spacingMm; }

// Consecutive steps of one spacing: steps [firstStep, firstStep + steps)
// of the stack, planes firstStep to firstStep + steps.
struct SpacingRun {
    std::size_t firstStep = 0;
    std::size_t steps = 0;
    double mm = 0.0;  // the median step
};

std::vector<SpacingRun> evenSpacingRuns(const std::vector<double>& steps) {
    std::vector<SpacingRun> runs;
    double sum = 0.0;
    for (std::size_t s = 0; s < steps.size(); ++s) {
        // Against the run's mean so far, so that rounding cannot drift a run
        // from one spacing into another.
        if (!runs.empty() && evenWith(steps[s], sum / static_cast<double>(runs.back().steps))) {
            ++runs.back().steps;
            sum += steps[s];
            continue;
        }
        runs.push_back({s, 1, 0.0});
        sum = steps[s];
    }
    for (SpacingRun& r : runs) {
        const auto first = steps.begin() + static_cast<std::ptrdiff_t>(r.firstStep);
        r.mm = median(std::vector<double>(first, first + static_cast<std::ptrdiff_t>(r.steps)));
    }
    return runs;
}

// Millimetres as messages give them: to a hundredth.
double roundedMm(double mm) { return std::round(mm * 100.0) / 100.0; }

std::string describePosition(const glm::dvec3& p) {
    return format("{} \\ {} \\ {} mm", roundedMm(p.x), roundedMm(p.y), roundedMm(p.z));
}

// Plane m lies some `spacingMm` steps past plane m - 1 of the sorted stack:
// the message names both files and where the first missing slice would
// be, in Image Position (Patient) (0020,0032) and along the stack, so that
// it can be looked for in the archive.
Error missingSlicesError(const SliceLayout& layout, std::size_t m, double spacingMm, const std::string& spacing) {
    const SlicePlane& before = layout.planes[m - 1];
    const SlicePlane& after = layout.planes[m];
    const double stepMm = after.along - before.along;
    const long missing = std::max(1L, std::lround(stepMm / spacingMm) - 1);
    const double fraction = 1.0 / static_cast<double>(missing + 1);
    const glm::dvec3 position = glm::mix(before.frame->position, after.frame->position, fraction);
    const double fromFirstMm = before.along + fraction * stepMm - layout.planes.front().along;
    const std::string where = missing == 1 ? format("a slice is missing at {}", describePosition(position))
                                           : format("{} slices are missing, {} mm apart from {}", missing,
                                                    roundedMm(fraction * stepMm), describePosition(position));
    return Error{format("Slice {} ({}) is {} mm from slice {} ({}); {}, so {} (Image Position (Patient) "
                        "(0020,0032)), {} mm along the stack from slice 1.",
                        m + 1, describeFrame(*after.frame), roundedMm(stepMm), m, describeFrame(*before.frame), spacing,
                        where, roundedMm(fromFirstMm))};
}

// One spacing throughout, give or take lone steps and rounding.
void warnIfUneven(SliceLayout& layout, const std::vector<double>& steps, std::vector<std::string>& warnings) {
    double worst = 0.0;
    for (const double step : steps) worst = std::max(worst, std::abs(step - layout.sliceMm));
    if (worst > 0.01 * layout.sliceMm) {
        layout.resample = true;
        warnings.push_back(format("The slice spacing varies by up to {} mm around {} mm; the slices were "
                                  "resampled onto a regular grid.",
                                  worst, layout.sliceMm));
    }
}

// The slices had no run of even spacing to go by: the median step is the
// spacing, as before spacing changes were recognised.
Result<void> measureIrregularSpacing(SliceLayout& layout, const std::vector<double>& steps,
                                     std::vector<std::string>& warnings) {
    layout.sliceMm = median(steps);
    for (std::size_t s = 0; s < steps.size(); ++s) {
        if (steps[s] > kGapSpacings * layout.sliceMm) {
            return missingSlicesError(layout, s + 1, layout.sliceMm,
                                      format("the series spacing is {} mm", roundedMm(layout.sliceMm)));
        }
    }
    warnIfUneven(layout, steps, warnings);
    return success();
}

// A lone step (one outside every run) longer than 1.5 spacings of the runs
// on both sides is a gap: missing slices. Measured against the coarser of
// the two, so that the step from a fine run into a coarse one is not.
Result<void> findMissingSlices(const SliceLayout& layout, const std::vector<double>& steps,
                               const std::vector<SpacingRun>& runs) {
    std::size_t next = 0;  // the first run that ends after step s
    for (std::size_t s = 0; s < steps.size(); ++s) {
        while (next < runs.size() && runs[next].firstStep + runs[next].steps <= s) ++next;
        if (next < runs.size() && runs[next].firstStep <= s) continue;  // inside a run
        const SpacingRun* before = next > 0 ? &runs[next - 1] : nullptr;
        const SpacingRun* after = next < runs.size() ? &runs[next] : nullptr;
        const double coarserMm = std::max(before ? before->mm : 0.0, after ? after->mm : 0.0);
        if (steps[s] <= kGapSpacings * coarserMm) continue;
        const std::string spacing = before && after && !evenWith(before->mm, after->mm)
                                        ? format("the series spacing is {} mm before it and {} mm after it",
                                                 roundedMm(before->mm), roundedMm(after->mm))
                                        : format("the series spacing is {} mm there", roundedMm(coarserMm));
        return missingSlicesError(layout, s + 1, coarserMm, spacing);
    }
    return success();
}

// "slices 1 to 14 are 4 mm apart, slices 15 to 28 7 mm apart (starting
// 53.08 mm from slice 1)": each run by its slices, numbered in stack order.
std::string describeSpacingChanges(const SliceLayout& layout, const std::vector<SpacingRun>& runs) {
    std::string text = "The slice spacing changes: ";
    for (std::size_t r = 0; r < runs.size(); ++r) {
        const SpacingRun& run = runs[r];
        const std::size_t first = run.firstStep;
        if (r == 0) {
            text += format("slices {} to {} are {} mm apart", first + 1, first + run.steps + 1, roundedMm(run.mm));
        } else {
            const double startMm = layout.planes[first].along - layout.planes.front().along;
            text += format(", slices {} to {} {} mm apart (starting {} mm from slice 1)", first + 1,
                           first + run.steps + 1, roundedMm(run.mm), roundedMm(startMm));
        }
    }
    return text + format("; the slices were resampled onto a regular grid {} mm apart, the finest of them.",
                         roundedMm(layout.sliceMm));
}

}  // namespace

Result<void> measureSliceSpacing(SliceLayout& layout, double fallbackMm, std::vector<std::string>& warnings) {
    const std::size_t n = layout.planes.size();
    if (n == 1) {
        layout.sliceMm = fallbackMm;
        warnings.push_back(format("The series has a single slice; it was given a thickness of {} mm.", fallbackMm));
        return success();
    }
    std::vector<double> steps;
    for (std::size_t m = 1; m < n; ++m) steps.push_back(layout.planes[m].along - layout.planes[m - 1].along);
    std::vector<SpacingRun> runs = evenSpacingRuns(steps);
    std::erase_if(runs, [&](const SpacingRun& r) { return r.steps < kSpacingRunSteps && r.steps < steps.size(); });
    if (runs.empty()) return measureIrregularSpacing(layout, steps, warnings);
    VOLFOCUS_TRY(findMissingSlices(layout, steps, runs));

    const SpacingRun& finest = *std::min_element(runs.begin(), runs.end(),
                                                 [](const SpacingRun& a, const SpacingRun& b) { return a.mm < b.mm; });
    layout.sliceMm = finest.mm;
    const bool changes =
        std::any_of(runs.begin(), runs.end(), [&](const SpacingRun& r) { return !evenWith(r.mm, finest.mm); });
    if (changes) {
        layout.resample = true;
        warnings.push_back(describeSpacingChanges(layout, runs));
        return success();
    }
    warnIfUneven(layout, steps, warnings);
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
        // Every output plane lies between two slices (give or take rounding
        // of the positions), so none is extrapolated past the last one.
        const double length = layout.planes.back().along - layout.planes.front().along;
        outSize.z = static_cast<int>(std::floor(length / layout.sliceMm + 0.01)) + 1;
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
        VOLFOCUS_TRY(placeByPosition(series, layout));
    } else {
        warnings.push_back(format("The images carry no patient position or orientation (0020,0032/0037); "
                                  "they were stacked in Instance Number order, {} mm apart.",
                                  fallbackMm));
        stackByInstanceNumber(series, fallbackMm, layout);
    }
    VOLFOCUS_TRY(dropDuplicatePlanes(layout, warnings));
    layout.sourceSize = {series.format.columns, series.format.rows, static_cast<int>(layout.planes.size())};
    VOLFOCUS_TRY(measureSliceSpacing(layout, fallbackMm, warnings));
    const std::vector<glm::dvec2> shifts = shearShifts(layout, allGeometry, warnings);
    VOLFOCUS_TRY(placeOutputGrid(layout, shifts, allGeometry));
    return layout;
}

}  // namespace volfocus::io
