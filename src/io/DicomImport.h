#pragma once
// One DICOM series made into a Volume of Hounsfield units on a regular grid.
//
// Slices are ordered by Image Position (Patient) projected on the slice
// normal (never by file name or Instance Number), spacing comes from those
// positions (not Slice Thickness), and sheared stacks (gantry tilt), uneven
// spacing and spacing that changes along the stack are resampled onto a
// regular grid in patient space at the finest spacing, which the returned
// CaseInfo records; a stack with slices missing is refused
// (SliceLayout.h). Stored values become HU honouring Bits
// Stored, High Bit and Pixel Representation (mask, sign-extend), Rescale
// Slope and Intercept, MONOCHROME1 and multi-frame images.

#include "core/Result.h"
#include "core/Volume.h"
#include "io/CaseInfo.h"
#include "io/DicomScan.h"

#include <cstddef>

namespace volfocus::io {

struct ImportLimits {
    // A series needing more memory than this (source slices plus the
    // resampled grid) is refused before anything is allocated.
    std::size_t maxBytes = std::size_t{4} << 30;
    // Threads that decode files and frames and resample slices at once (0:
    // every available core, core/ParallelFor.h). Fewer run when the files
    // being decoded at once would not fit in maxBytes beside the volume.
    // The volume is the same, byte for byte, for any number.
    int threads = 0;
};

struct ImportedCase {
    Volume volume;
    CaseInfo info;
};

Result<ImportedCase> importDicomSeries(const DicomSeries& series, const ImportLimits& limits = {});

}  // namespace volfocus::io
