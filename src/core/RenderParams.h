#pragma once
// The scene a renderer draws: what the GPU ray caster and slice renderer
// take, and the CPU reference (core/ReferenceRenderer.h) renders the same
// from; core/RayModel.h's image model defines what the settings mean.

#include "core/BodyMask.h"
#include "core/Camera.h"
#include "core/CompositeMode.h"
#include "core/CropBox.h"
#include "core/FocusContext.h"
#include "core/RenderPreset.h"
#include "core/Shading.h"
#include "core/TransferFunction.h"

#include <glm/vec4.hpp>

#include <optional>
#include <vector>

namespace volfocus {

struct RaycastSettings {
    CompositeMode mode = CompositeMode::Composite;
    double stepVoxels = 0.5;  // in units of the smallest voxel spacing
    bool adaptiveStep = true;
    // A segment whose own opacity exceeds refineOpacity is resampled in
    // refinePieces pieces along its original chord (attenuation and highlight
    // interpolated), finding surfaces to a fraction of the step where it
    // matters and nowhere else. refinePieces = 1 turns it off. An odd count
    // has its middle piece centred on the segment's own sample, which is kept:
    // 5 pieces take the 4 new samples that 4 pieces took (bench/render: on
    // the small phantom at step 0.5, +1.6-2.0 dB plain, +1.1-1.4 dB with all
    // effects, in the same time).
    double refineOpacity = 0.1;
    int refinePieces = 5;
    // Rays stop once the accumulated opacity reaches this; 1 never stops early.
    double earlyTerminationAlpha = 1.0 - 1.0 / 1024.0;
    // Per-pixel ray start offset (rayStartJitter) against wood-grain rings.
    bool jitter = true;
    CropBox crop;
};

struct VolumeRenderParams {
    Camera camera;
    TransferFunction transfer;
    std::optional<FocusContext> effects;  // none: the plain renderer
    RaycastSettings raycast;
    std::optional<Lighting> lighting;  // none: unshaded, the thesis' "as is"
    // Composite: the colour and opacity of a value (classifyVolume), a
    // preset's curves read through `transfer`'s windows (none: its grey and
    // opacity ramps) with a .lut colour map blended in as the slices blend
    // it. The built-in presets live for the program. A MIP shows the grey of
    // transfer.colour.
    const RenderPreset* preset = nullptr;
    std::vector<glm::vec4> colourMap;
    // The patient's body (core/BodyMask.h): samples outside it are
    // transparent, so the table and head holder do not hide the head; none:
    // everything shows. It must outlive the render and not change under the
    // same pointer (the GPU keeps its texture by it).
    const BodyMask* bodyMask = nullptr;
};

struct SliceRenderParams {
    SliceView view;
    TransferFunction transfer;            // the colour ramp is the window
    std::optional<FocusContext> effects;  // mapping and highlight apply
    // Optional colour map: the entries of a .lut file (core/LutFile.h),
    // spanning the volume's value range evenly, linearly interpolated. The
    // slice shows the grey of the window blended toward the map's colour by
    // the map's alpha, mix(grey, rgb, a): tissue the map leaves transparent
    // in 3D stays grey, tissue it shows gets its 3D colour. Empty: grey.
    std::vector<glm::vec4> colourMap;
};

}  // namespace volfocus
