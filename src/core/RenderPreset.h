#pragma once
// Render presets: what a kind of scan looks like in the 3D view (a colour
// and opacity map, the lighting and the render mode), kept as text files in
// src/core/presets/ and embedded into the library at build time.
//
// The file format, one key per line; `#` starts a comment, blank lines are
// ignored, numbers are plain decimals ("1e3" too; no locale):
//
//   name ct-angio                # [a-z0-9-], also the file's name
//   title CT angiography         # the rest of the line, shown in the kiosk
//   values hu                    # hu: Hounsfield units; u8: 0-255, not HU
//   mode composite               # composite or mip
//   shading 0.1 0.9 0.2 10       # ambient diffuse specular power, or `off`
//   gate 20 80                   # optional: Lighting's gate, value per mm
//   window 300 800               # colour window centre width (the slices' grey)
//   opacity-window 250 500       # the opacity window the editor starts from
//   colour -1000 0 0 0           # value red green blue (0 to 1); one line a point
//   opacity -1000 0              # value alpha (0 to 1, per opacityUnitMm); one line a point
//
// Every key but gate, colour and opacity appears exactly once; colour and
// opacity points go in strictly increasing value. The values named "hu"
// below are the volume's values, HU or 8-bit ones as `values` says.

#include "core/CompositeMode.h"
#include "core/Result.h"
#include "core/Shading.h"
#include "core/TransferFunction.h"

#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus {

enum class ValueKind { Hounsfield, Unsigned8 };

const char* toString(ValueKind kind);  // "hu", "u8": the file's words

struct ColourPoint {
    double hu = 0.0;
    glm::dvec3 rgb{0.0};

    bool operator==(const ColourPoint&) const = default;
};

struct OpacityPoint {
    double hu = 0.0;
    double alpha = 0.0;

    bool operator==(const OpacityPoint&) const = default;
};

inline constexpr std::size_t kMaxPresetPoints = 1024;

struct RenderPreset {
    std::string name;   // the key: [a-z0-9-]
    std::string title;  // shown in the kiosk, e.g. "CT angiography"
    CompositeMode mode = CompositeMode::Composite;
    std::optional<Lighting> lighting;  // none: unshaded
    // The nominal windows: the colour window is the slices' grey, and both
    // are where the colour map editor starts and what its edits move the
    // point curves from (classify).
    TransferFunction window;
    std::vector<ColourPoint> colour;    // piecewise linear; empty: the grey of the colour window
    std::vector<OpacityPoint> opacity;  // piecewise linear; empty: the opacity window's ramp
    ValueKind values = ValueKind::Hounsfield;

    bool operator==(const RenderPreset&) const = default;
};

// What the parser checks, for presets made in code.
Result<void> validateRenderPreset(const RenderPreset& preset);

// The colour (r, g, b) and opacity of value `hu` when the editor has set the
// windows to `current`. The editor edits window ramps only; on a point curve
// an edit acts as the affine map that takes the nominal window to the
// current one, the curve is read at
//   hu_preset = nominal.centre + (hu - current.centre) nominal.width / current.width
// (opacity points by the opacity windows, colour points by the colour
// windows), so the preset's own windows give exactly its points, and moving
// or widening a window moves or stretches its curve. Outside its first and
// last point a curve keeps their value. A list without points is today's
// model: the grey rampValue(current.colour, hu), the alpha
// rampValue(current.opacity, hu). `preset` must be valid.
glm::dvec4 classify(const RenderPreset& preset, const TransferFunction& current, double hu);

// The 3D view's colour and opacity of value `hu`: classify by the preset
// (without one, the grey and opacity ramps of `current`), then a .lut colour
// map (core/LutFile.h; empty: none) blended in as the slices blend it,
// rgb = mix(rgb, map.rgb, map.a), its entries spanning [huMin, huMax].
glm::dvec4 classifyVolume(const TransferFunction& current, const RenderPreset* preset,
                          const std::vector<glm::vec4>& colourMap, double huMin, double huMax, double hu);

// The layout of buildColourLut(TransferFunction, ...), entries from
// classifyVolume.
Result<ColourLut> buildVolumeColourLut(const TransferFunction& current, const RenderPreset* preset,
                                       const std::vector<glm::vec4>& colourMap, double huMin, double huMax, int size);

// The layout of buildColourLut(TransferFunction, ...), entries from classify.
Result<ColourLut> buildColourLut(const RenderPreset& preset, const TransferFunction& current, double huMin,
                                 double huMax, int size);

// `sourceName` names the text in error messages (normally the file name);
// each error names its line.
Result<RenderPreset> parseRenderPreset(std::string_view text, std::string_view sourceName);
// Numbers in their shortest exact form: parsing gives the preset back.
std::string formatRenderPreset(const RenderPreset& preset);

// The files of src/core/presets/ as built in.
struct PresetSource {
    std::string_view fileName;  // e.g. "ct-angio.preset"
    std::string_view text;
};
std::span<const PresetSource> embeddedPresetSources();

// Every built-in file parsed, each named after its preset, no name twice;
// or the first file that is not.
Result<std::vector<RenderPreset>> loadBuiltInPresets();
// Parsed once, in file name order. A file that fails (which a test catches)
// is left out rather than stopping the viewer.
std::span<const RenderPreset> builtInPresets();
const RenderPreset* findPreset(std::string_view name);

// The preset an imported series starts with, from its DICOM modality
// (0008,0060) and its value range:
//   values within 0..255 (8-bit angiograms, .vol files)   -> angio-8bit
//   CT or no modality, with air in range (min < -200 HU)  -> ct-angio
//   anything else (MR, CT values not in HU, unknown)      -> mip, which makes
//     no claim on what the values mean and is how angiograms of other
//     modalities (MR TOF) are read; its grey window may need the editor.
// Should that preset be missing, the plain window ramps of TransferFunction's
// defaults with the default lighting.
const RenderPreset& defaultPreset(std::string_view modality, double huMin, double huMax);

}  // namespace volfocus
