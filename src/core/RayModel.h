#pragma once
// The ray model: the image both renderers make, the GPU ray caster
// (render/VolumeRenderer.h, shaders/raycast.frag.glsl) and the CPU reference
// (core/ReferenceRenderer.h), and the arithmetic they share so that they
// take the same samples.
//
// The image model:
//  * A ray (pixelRay) is clipped to the crop box in displayed texture
//    coordinates and cut into segments of `step` millimetres (the last one
//    shorter). The effects are evaluated at the segment ends, giving the
//    original (sampled) points o_k, attenuation and highlight (6.8).
//  * A segment is sampled at the midpoint of its original ends,
//    (o_k + o_k+1) / 2, with the mean attenuation and highlight of its ends;
//    an opaque one may be refined into pieces (RaycastSettings).
//  * Opacity under magnification: opacity is a property of the tissue, so a
//    segment's opacity follows its length in the ORIGINAL volume,
//    l = |o_k+1 - o_k| in mm: alpha_seg = 1 - (1 - alpha * att)^(l / unit).
//    A magnified vessel therefore keeps its opacity (it is shown larger, not
//    thicker), and context squeezed by the mapping keeps its optical depth;
//    with mag = 1 the image is the unmagnified one. The alternative (opacity
//    per displayed length) would make the focus opaque and the context
//    faint whenever the magnification changes.
//  * Adaptive step: the segment ends lie on a grid of step / 16 from the
//    ray's grid start. A full step whose original chord is stretched by the
//    mapping (s = chord / displayed length > 1, squeezed context) is cut
//    into 2^ceil(log2 s) segments, down to step / 16 (kMinContextScale
//    allows a stretch of 10), so squeezed context is sampled about as
//    densely in the original volume as the rest; magnified focus (s < 1)
//    keeps the full step and so is sampled finer in the original volume (the
//    refinement of the taxonomy). Power-of-two levels on a fixed grid make
//    two renderers with the same step take the same samples unless a level
//    differs, and the level of a full step depends on that step alone, so a
//    renderer that leaps over empty full steps takes the same samples too.
//  * Jitter: with RaycastSettings::jitter the grid of every ray starts
//    rayStartJitter(pixel) of a step before its entry (the first segment is
//    shorter). Rays that all start on the crop box's face sample an unshaded
//    surface at equal depths, which shows as concentric wood-grain rings;
//    a per-pixel offset turns them into fine noise. The offset is a function
//    of the pixel alone, computed in integers, so the GPU and this renderer
//    move the same ray by the same amount and still take equal samples.
//  * Composite: front to back (eq. 2.3) over black; colour = the sample's
//    classified colour (below), tinted by eq. 5.5 with the highlight amount.
//    MIP: the largest grey * attenuation along the ray (attenuation lets a
//    MIP see past the skull as well); highlight does not apply.
//  * Classification: a sample's colour and opacity are classifyVolume's
//    (core/RenderPreset.h: a preset's curves through the windows, a .lut
//    colour map blended in); a MIP takes the grey of the colour window. A
//    sample outside the body mask (core/BodyMask.h), in its cell, is
//    transparent.
//  * Shading (VolumeRenderParams::lighting, composite only): every piece's
//    tinted colour is lit by core/Shading.h's shade, with the gradient by
//    central differences of one voxel in the original volume at the piece's
//    sample, taken through the mapping's Jacobian at its displayed point.

#include "core/CropBox.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <optional>

namespace volfocus {

inline constexpr int kAdaptiveSubdivision = 16;

// The fraction of a step, in [0, 1), by which the sample grid of the ray
// through pixel (x, y) starts before the ray's entry; (x, y) counted from
// the bottom-left pixel, as GL's gl_FragCoord. Interleaved gradient noise
// (Jimenez 2014: fract(52.98 fract(0.0671 x + 0.00584 y))) in 24-bit fixed
// point with 32-bit unsigned wrap-around, exactly as shaders/raycast.frag.glsl
// computes it: neighbouring pixels get well spread offsets, so the rings
// become noise that a 3 x 3 neighbourhood averages out.
double rayStartJitter(int x, int y);

// The opacity of the transfer function is per this length: the smallest
// voxel spacing, so opacities mean the same on any scan.
double opacityUnitMm(const VolumeGeometry& geometry);
double stepMm(const VolumeGeometry& geometry, double stepVoxels);

// The part of the ray origin + t direction (texture coordinates) inside
// `box`, by the slab test: t from `enter` (never before the origin) to
// `exit`. None when the ray misses the box or only touches it.
struct RayInterval {
    double enter = 0.0;
    double exit = 0.0;
};
std::optional<RayInterval> clipRayToBox(glm::dvec3 origin, glm::dvec3 direction, const CropBox& box);

// The adaptive step's level (above) for a full step whose original chord is
// `stretch` times its displayed length: the length of its segments in units
// of step / kAdaptiveSubdivision, kAdaptiveSubdivision for no stretch,
// halved while the segments would still be stretched (with 1% slack for
// rounding), down to 1.
int adaptiveSegmentUnits(double stretch);

}  // namespace volfocus
