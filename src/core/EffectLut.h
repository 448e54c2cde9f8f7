#pragma once
// The extended 3 x 1D offset textures of 6.8: per axis a row of N RGBA texels
// (offset, mask, attenuation, highlight), exactly as the GPU reads them, and
// the CPU sampler that reads them the way a GPU's linear filter does, so the
// error of the LUT against the analytic effect can be measured.
//
// Texel i holds the effect at displayed x' = i / (N - 1): the volume's faces
// are texels, so 0 -> 0 and 1 -> 1 hold exactly through the LUT. The sampler
// (and the shader) therefore reads texture coordinate
//   u_tex = (x' * (N - 1) + 0.5) / N      (lutTextureCoordinate)
// which puts x' = 0 and 1 on the first and last texel centres; plain x' would
// clamp to the edge texels over half a texel at each end.

#include "core/FocusContext.h"
#include "core/Result.h"

#include <glm/mat3x3.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <vector>

namespace volfocus {

enum class LutFormat {
    Float32,  // RGBA32F: needs OES_texture_float_linear to filter
    Float16,  // RGBA16F: filterable everywhere in ES 3.0
    Unorm8,   // RGBA8 with a per-channel scale and bias (range scaling)
};

const char* toString(LutFormat format);

// The default, chosen from bench/EffectLutBench's table (bench/README.md):
// at 1024 float32 texels the mapping read through the LUT stays within 0.07
// voxel of a 512-voxel axis for every mapping (bifocal 0.02, fisheye 0.001),
// the three rows build in about 60 us, and 1024 is under ES 3.0's guaranteed
// 2048 texture width. Float16 has an error floor that no size removes (0.03
// voxel for the fisheye, whose offsets are largest); it is the fallback
// where float textures cannot be filtered (no OES_texture_float_linear).
inline constexpr int kDefaultEffectLutSize = 1024;
inline constexpr LutFormat kDefaultEffectLutFormat = LutFormat::Float32;
inline constexpr int kMaxEffectLutSize = 16384;

struct EffectLut {
    int size = 0;
    LutFormat format = LutFormat::Float32;
    // texels[axis][i] = (offset, mask, attenuation, highlight) after the
    // format's rounding: the values the GPU filters.
    std::vector<glm::vec4> texels[3];
    // slopes[axis][i] = d(offset, mask) / dx' at texel i (axisSlopes), what
    // shading takes the mapping's Jacobian from (combineJacobian); a
    // second N x 1 texture per axis, kept in float whatever the format.
    std::vector<glm::vec2> slopes[3];
    // Unorm8 only: value = byte / 255 * scale + bias, per axis and channel.
    glm::vec4 scale[3]{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)};
    glm::vec4 bias[3]{glm::vec4(0.0f), glm::vec4(0.0f), glm::vec4(0.0f)};
};

Result<EffectLut> buildEffectLut(const FocusContext& context, int size, LutFormat format = kDefaultEffectLutFormat);

// Rewrites only the attenuation channel: what a camera turn changes under
// viewpoint attenuation.
void refreshAttenuation(EffectLut& lut, const FocusContext& context);

double lutTextureCoordinate(int size, double displayed);

// GL_LINEAR with CLAMP_TO_EDGE at texture coordinate u. `subtexelBits` > 0
// rounds the filter weight to that many bits, as GPUs do (commonly 8);
// 0 filters exactly.
glm::dvec4 sampleLut(const EffectLut& lut, int axis, double u, int subtexelBits = 0);

// The effect at a displayed point, read from the LUT as the shader does.
EffectSample<double> evaluateFromLut(const EffectLut& lut, glm::dvec3 displayed, int subtexelBits = 0);

// A bound on how fast the original (sampled) point moves with the displayed
// one through the LUT: column b, row a bounds |d original_a / d displayed_b|
// in normalized coordinates. Per 6.8, original_a = x'_a - offset_a(x'_a)
// mask_b(x'_b) mask_c(x'_c) with masks in [0, 1], so the diagonal is
// max(1, |1 - offset_a'|) and the rest max|offset_a| |mask_b'|, with the
// slopes taken between neighbouring texels (the filter is linear between
// them), and with the formulas' slopes (EffectLut::slopes), times
// kSpeedBoundMargin, so that it bounds a shader evaluating the formulas too.
// Only the volume lens has masks that vary, so only it has terms off the
// diagonal. Empty space skipping turns a distance in the original volume
// into a safe distance along the displayed ray with it.
inline constexpr double kSpeedBoundMargin = 1.0 + 1.0 / 32.0;
glm::dmat3 originalSpeedBound(const EffectLut& lut);

}  // namespace volfocus
