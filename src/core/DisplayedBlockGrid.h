#pragma once
// Empty space skipping through a mapping (6.8). Where every mask texel is 1
// (the bifocal and fisheye mappings, or none) the original point of a
// displayed one is separable, x_a = G_a(x'_a) = x'_a - offset_a(x'_a), and
// G_a is monotone, so the original block grid is displayed as a rectilinear
// grid with uneven spacing: block [v, w] of axis a spans [G^-1(v), G^-1(w)].
// A ray then leaps over a cube of empty blocks in displayed space exactly,
// where a bound on |dG/dx'| over the whole axis (originalSpeedBound) leaps
// only 1 / max|dG/dx'| as far (0.4x in a 2.5x magnified focus).
//
// The volume lens is not separable (its masks blend the axes), so it has no
// grid; its leaps keep the speed bound.
//
// One grid serves both ways the shader finds G: each bound is the nearer of
// the LUT's (its texels filtered) and the formulas' (forwardMap, less a
// margin for a shader's float evaluation of them).

#include "core/CropBox.h"
#include "core/EffectLut.h"

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <optional>
#include <vector>

namespace volfocus {

// How far past an empty cube a leap may go: a block's HU range holds every
// voxel a trilinear sample within half a voxel of it reads, less 1/64 voxel
// for 8-bit subtexel positions and float rounding (kLeapSlackVoxels of
// shaders/raycast.frag.glsl).
inline constexpr double kLeapSlackVoxels = 0.5 - 1.0 / 64.0;

struct DisplayedBlockGrid {
    // Boundary k of axis a lies at original voxel k * boundaryVoxels[a],
    // k = 0 .. boundaries[a] - 1.
    glm::ivec3 boundaries{0};
    glm::ivec3 boundaryVoxels{1};
    // bounds[a][k] = (up, down) in volume texture coordinates of axis a:
    // every displayed point whose coordinate x' satisfies x' <= up samples an
    // original point at most slack voxels above boundary k, every one with
    // x' >= down one at most slack voxels below it, whether the GPU filters
    // the LUT (the texels' linear interpolation, its weights rounded to 1/64
    // of a texel or better) or evaluates the formulas in float.
    std::vector<glm::vec2> bounds[3];
};

// How much of the slack the formulas' bound leaves to a shader's float
// evaluation of G: float32 holds a point of the domain to 2^-24, 1/64 voxel
// of any axis under 2^18 voxels.
inline constexpr double kFormulaMarginVoxels = 1.0 / 64.0;

// The grid of `effects` and its `lut` (built over effects.domain, outside
// which nothing moves) for a volume of `voxels`, with boundaries every
// `boundaryVoxels` (the empty space map's sub-blocks, of which every block
// and cube is made) and `slackVoxels` past each. None for the volume lens,
// where a mask texel is not 1, or where a row's original points are not
// monotone.
std::optional<DisplayedBlockGrid> displayedBlockGrid(const FocusContext& effects, const EffectLut& lut,
                                                     glm::ivec3 voxels, glm::ivec3 boundaryVoxels, double slackVoxels);

}  // namespace volfocus
