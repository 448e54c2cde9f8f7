#pragma once
// The thesis' snapshot file (.sna, appendix B.3.3): the whole viewer state
// as "key = value" lines under a first line "SNAPSHOT", mapped onto the
// framework's parameters (core/FocusContext.h, core/TransferFunction.h).
//
//   volume = volume_file              multi = 0..4 (four views, axial,
//   focus = 0/1 (effects on)                sagittal, coronal, 3D view)
//   rendering = 0 MIP / 1 composite    distmode = 0 bifocal/1 fisheye/2 lens
//   roi = xmin xmax ymin ymax zmin zmax   (voxel indices, inclusive)
//   mag = factor                       axis = 0/1
//   planes = axial sagittal coronal    background = r g b (0..1)
//   thickness = mm                     orthocolour = 0/1
//   highlighting = 0..3, attenuation = 0..3 (off, linear, quadratic, cubic)
//   attendist = 0..9 (tenths)          viewatten = 0 (distance) or power k
//   ramps = colour_min colour_max alpha_min alpha_max
//   colourmap colourmap_file           (no '=' in the thesis' listing)
//
// Reading never fails on content: unknown keys and unreadable values are
// reported and skipped, out-of-range values are clamped and reported. Only
// a file that is not a snapshot at all is refused.

#include "core/FocusContext.h"
#include "core/FocusRegion.h"
#include "core/Result.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::io {

enum class ViewLayout { FourViews = 0, Axial = 1, Sagittal = 2, Coronal = 3, Volume = 4 };
enum class RenderMode { Mip = 0, Composite = 1 };

struct Snapshot {
    std::string volumeFile;
    ViewLayout layout = ViewLayout::FourViews;
    bool effectsEnabled = false;
    RenderMode rendering = RenderMode::Composite;
    // Mapping kind, magnification (fisheye: distortion = mag - 1, the slope
    // of its magnification function at the focus), attenuation, highlight.
    FocusContextParams effects;
    std::array<int, 6> roi{0, 0, 0, 0, 0, 0};  // xmin xmax ymin ymax zmin zmax, voxels
    bool showAxes = false;
    glm::ivec3 planes{0};  // axial, sagittal, coronal slice indices
    glm::dvec3 background{0.0};
    double sliceThicknessMm = 1.0;
    bool colourInSliceViews = false;
    // The ramps' limits become centre and width: centre (min + max) / 2,
    // width max - min (the thesis' half-width w is width / 2).
    TransferFunction transfer;
    std::string colourMapFile;
};

struct SnapshotRead {
    Snapshot snapshot;
    std::vector<std::string> warnings;  // sentences naming the line
};

Result<SnapshotRead> parseSnapshot(std::string_view text, std::string_view source);
std::string formatSnapshot(const Snapshot& snapshot);

Result<SnapshotRead> readSnapshotFile(const std::filesystem::path& path);
Result<void> writeSnapshotFile(const std::filesystem::path& path, const Snapshot& snapshot);

// The roi as a focus region (millimetres from the volume's edge) and back.
FocusRegion focusFromRoi(const std::array<int, 6>& roi, const VolumeGeometry& geometry);
std::array<int, 6> roiFromFocus(const FocusRegion& focus, const VolumeGeometry& geometry);

}  // namespace volfocus::io
