#pragma once
// A quick grey picture of one slice of a volume: the case selector's
// thumbnail and what a person looks at to check an import. Displayed in the
// radiological convention (DESIGN.md "Coordinates and safety"): axial and
// coronal show the patient's left on screen right; axial has anterior at the
// top, coronal and sagittal superior at the top, sagittal anterior on the left.
// The volume's axes are matched to the patient axes they are closest to, so
// any axial, coronal or sagittal acquisition is shown the same way.

#include "core/SliceOrientation.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"
#include "io/PngImage.h"

namespace volfocus::io {

// `position` in [0,1] along the slice normal (0.5: the middle slice);
// grey = the DICOM VOI ramp of `window` (core/TransferFunction.h).
Image renderSlice(const Volume& volume, SliceOrientation orientation, double position, const WindowRamp& window);

// The same, scaled down (box filter) so that its longer side is at most
// `maxSide` pixels, with square pixels in millimetres.
Image renderThumbnail(const Volume& volume, SliceOrientation orientation, double position, const WindowRamp& window,
                      int maxSide);

}  // namespace volfocus::io
