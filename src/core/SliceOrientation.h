#pragma once
// The slice (MPR) views in the radiological convention: axial seen from the
// feet (patient's left on screen right, anterior up), coronal seen from the
// front (left on the right, superior up), sagittal seen from the patient's
// left (anterior on screen left, superior up).

namespace volfocus {

enum class SliceOrientation { Axial, Coronal, Sagittal };

inline const char* toString(SliceOrientation orientation) {
    switch (orientation) {
    case SliceOrientation::Axial: return "axial";
    case SliceOrientation::Coronal: return "coronal";
    case SliceOrientation::Sagittal: return "sagittal";
    }
    return "unknown";
}

}  // namespace volfocus
