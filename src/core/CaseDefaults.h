#pragma once
// How a case looks before anyone touches it: the render preset chosen by
// its modality and value range, and the 3D camera framed on the patient's
// body. The kiosk (a case opened, the reset) and volfocus-render (a picture
// without --preset) start from these; each says how it frames.

#include "core/BodyMask.h"
#include "core/Camera.h"
#include "core/RenderPreset.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <optional>
#include <string_view>
#include <utility>

namespace volfocus {

// The preset a case starts with: the one its importer stored (CaseInfo's
// preset) where one of that name is built in, else defaultPreset of its
// DICOM modality and value range (whose fallback, for a missing preset
// file, is not built in).
const RenderPreset& startingPreset(std::string_view storedPreset, std::string_view modality, HuRange values);

// An inclusive box of voxel indices, lowest corner first.
using VoxelBox = std::pair<glm::ivec3, glm::ivec3>;

// The body mask's box where it found a body; none (no mask, or no body in
// it) frames the whole volume.
std::optional<VoxelBox> bodyBox(const std::optional<BodyMask>& mask);

// How a 3D pane frames a case.
struct Framing {
    Projection projection = Projection::Perspective;
    // The pane's width / height; not a positive finite number: frameVolume's
    // camera, for no pane in particular.
    double aspect = 0.0;
    // frameBox's margin on each side, as a fraction of the pane (its default).
    double marginFraction = 0.05;
};

// From the front (frameVolume), the body's box, else the whole volume,
// filling the pane up to the margin.
Camera framedCamera(const VolumeGeometry& geometry, const std::optional<VoxelBox>& body, const Framing& framing);

}  // namespace volfocus
