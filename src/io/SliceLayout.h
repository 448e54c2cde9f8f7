#pragma once
// Where the slices of a DICOM series lie and the regular voxel grid they
// become, from the Image Plane module (Image Position and Orientation
// (Patient) (0020,0032/0037), Pixel Spacing (0028,0030)). Import
// (DicomImport.cpp) reads the pixels into this layout; the phases are
// separate so that each can be checked on frames alone, without files.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/DicomScan.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <string>
#include <vector>

namespace volfocus::io {

// One slice of the output stack before any resampling: where it is, and
// which frame of which file holds its pixels.
struct SlicePlane {
    const DicomFrame* frame;
    double along;  // position on the slice normal, mm
};

struct SliceLayout {
    glm::ivec3 sourceSize{0};    // columns, rows, slices
    glm::dvec3 row{1, 0, 0};     // unit LPS direction along a row (+i)
    glm::dvec3 column{0, 1, 0};  // unit direction down a column (+j)
    glm::dvec3 normal{0, 0, 1};  // row x column (+k)
    glm::dvec2 pixelMm{1.0};     // along a row, down a column
    double sliceMm = 1.0;
    std::vector<SlicePlane> planes;  // sorted along the normal
    bool resample = false;
    VolumeGeometry geometry;  // of the output grid
    // Output voxel (0,0,k) in each source plane's pixel coordinates is
    // (offset.x, offset.y): i + offset.x is the source column.
    std::vector<glm::dvec2> offsets;
};

// A frame as messages name it: its file, and the frame within a multi-frame one.
std::string describeFrame(const DicomFrame& frame);

// The whole layout of `series` (frames of one size, checkPixelFormat); what
// was repaired (duplicates dropped; uneven, changing or sheared slices
// resampled) is added to `warnings`. Its phases, in order, follow.
Result<SliceLayout> layoutFromGeometry(const DicomSeries& series, std::vector<std::string>& warnings);

// The spacing of slices that carry no position: Spacing Between Slices
// (0018,0088), else Slice Thickness (0018,0050), else 1 mm.
double fallbackSliceSpacing(const DicomSeries& series);

// Every frame with a position and orientation: the slice axes from the
// first, each frame's place along the normal, sorted. Refuses frames of
// another orientation or pixel spacing, and directions that are not
// perpendicular unit vectors.
Result<void> placeByPosition(const DicomSeries& series, SliceLayout& layout);

// No frame with a position: stacked in Instance Number (0020,0013) order,
// `spacingMm` apart.
void stackByInstanceNumber(const DicomSeries& series, double spacingMm, SliceLayout& layout);

// The same instance twice in one place is dropped (with a warning); two
// different images in one place are refused.
Result<void> dropDuplicatePlanes(SliceLayout& layout, std::vector<std::string>& warnings);

// The slice spacing, from runs of at least 3 even steps (within 10 %).
// Runs of different spacings are a spacing change: the stack is resampled
// at the finest. A lone step outside the runs that is over 1.5 spacings of
// the runs on both sides (the coarser) is a gap, missing slices, and is
// refused with where they would be. Without any run the spacing is the
// median step, and a step over 1.5 of it is a gap. Steps varying by more
// than 1 % from the spacing resample the stack.
Result<void> measureSliceSpacing(SliceLayout& layout, double fallbackMm, std::vector<std::string>& warnings);

// Each plane's sideways shift within the slice plane from the first, in
// pixels; a stack sheared by a gantry tilt (0018,1120) is resampled.
std::vector<glm::dvec2> shearShifts(SliceLayout& layout, bool positioned, std::vector<std::string>& warnings);

// The output grid: the first slice's pixel grid, grown to hold every
// slice's extent when resampled; without positions at the origin.
Result<void> placeOutputGrid(SliceLayout& layout, const std::vector<glm::dvec2>& shifts, bool positioned);

}  // namespace volfocus::io
