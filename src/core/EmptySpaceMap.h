#pragma once
// Empty space skipping inside the volume: the volume cut into blocks of a
// few voxels (emptySpaceBlockVoxels), each with the largest HU a trilinear
// sample taken inside it can read, and, for a transfer function, the Chebyshev
// distance (in blocks) from every block to the nearest one that can show
// anything. A ray at a point of a block at distance D >= 1 crosses only
// transparent samples until it is half a voxel outside the cube of
// (2D - 1)^3 blocks centred on that block (the ranges hold each block's
// trilinear neighbourhood), so it may leap that far without changing a pixel.
//
// The ranges depend on the volume only and are computed once per case (120 ms
// for 512 x 512 x 183 voxels, sub-blocks included; the kiosk does it on its
// loading thread); the distances and leap codes on the opacity ramp only
// (8 and 10 ms, on the thread that draws).

#include "core/BodyMask.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <optional>
#include <utility>
#include <vector>

namespace volfocus {

// Blocks about 4 voxels of the finest axis wide in millimetres on every
// axis: kEmptySpaceBlockVoxels voxels along the finest, fewer (at least one)
// along coarser axes. A ray crosses a block that can show something sample by
// sample, so a block as long as 4 thick slices (9.5 mm on the 2.4 mm slices
// of phantom-tilt, 39 samples at step 0.5) costs what 20 thin ones do.
// 4 voxels (bench/render: on the small phantom 7.8 samples per pixel against
// 10.9 with 8 and 6.0 with 2, 0.78x and 0.75x the time of 8, before
// sub-blocks): the full phantom (0.45 x 0.45 x 0.70 mm) has 128 x 128 x 61
// blocks of 4 x 4 x 3 voxels and 256 x 256 x 183 sub-blocks, 12 M bytes of
// leap codes.
inline constexpr int kEmptySpaceBlockVoxels = 4;

glm::ivec3 emptySpaceBlockVoxels(glm::dvec3 spacingMm);

struct BlockRanges {
    glm::ivec3 blockVoxels{kEmptySpaceBlockVoxels};
    glm::ivec3 voxels{0};  // the volume's dimensions
    glm::ivec3 blocks{0};  // ceil(voxels / blockVoxels)
    // Per block, x fastest: the largest HU of the voxels a trilinear sample
    // at a point inside the block can read, which are the block's own voxels
    // and one more on each side (the opacity ramps rise with HU, so the
    // largest value decides whether a block can show anything).
    std::vector<std::int16_t> max;
    // Per block after hideOutsideBody, x fastest: 1 where every body-mask
    // cell that a point in the block looks up is inside the body, so the ray
    // caster needs no mask fetch for the block's samples; empty without a
    // mask. The lookup is of the point's own cell, clamped to the mask, so
    // these are the cells overlapping the block's voxels.
    std::vector<std::uint8_t> insideBody;
};

// Blocks of emptySpaceBlockVoxels(volume's spacing) unless given.
BlockRanges computeBlockRanges(const Volume& volume, std::optional<glm::ivec3> blockVoxels = std::nullopt);

// Sub-blocks: half a block (at least one voxel) along every axis. Inside a
// block that can show something, the ray caster leaps over the sub-blocks
// that cannot, instead of sampling the skin and air around a skull.
glm::ivec3 subBlockVoxels(glm::ivec3 blockVoxels);

// The ranges of blocks `factor` times as large (per axis), from finer ones:
// a block's trilinear neighbourhood is the union of its sub-blocks', so this
// equals computeBlockRanges with the larger blocks.
BlockRanges coarsenBlockRanges(const BlockRanges& fine, glm::ivec3 factor);

// Both levels of a volume, once per case: its sub-blocks, and its blocks
// (emptySpaceBlockVoxels of its spacing) coarsened from them.
struct EmptySpaceRanges {
    BlockRanges blocks;
    BlockRanges subBlocks;
};

EmptySpaceRanges computeEmptySpaceRanges(const Volume& volume);

// The ranges with what the body mask hides taken out: a block whose
// trilinear neighbourhood (its voxels and one more on each side) lies in
// hidden cells only reads nothing the 3D view shows, and its largest HU
// becomes INT16_MIN; and the blocks wholly inside the body marked
// (BlockRanges::insideBody). Once per case and mask, on the loading thread.
EmptySpaceRanges hideOutsideBody(const EmptySpaceRanges& ranges, const BodyMask& mask);

struct EmptySpaceMap {
    glm::ivec3 blockVoxels{kEmptySpaceBlockVoxels};
    glm::ivec3 voxels{0};
    glm::ivec3 blocks{0};
    // Per block, x fastest: 0 where a sample can be visible, otherwise the
    // Chebyshev distance in blocks to the nearest such block, at most 255.
    std::vector<std::uint8_t> distance;
    // The threshold it was built for.
    double transparentUpToHu = 0.0;
    // The voxel box (min inclusive, max exclusive, in voxel units from the
    // volume's corner) of the blocks at distance 0; none when nothing shows.
    std::optional<std::pair<glm::ivec3, glm::ivec3>> occupiedVoxels;
};

// Blocks whose largest HU is at most `transparentUpToHu` are empty: the
// caller gives the largest HU that the transfer function as sampled maps
// to opacity exactly 0, less any rounding of the volume texture.
EmptySpaceMap buildEmptySpaceMap(const BlockRanges& ranges, double transparentUpToHu);

// What the ray caster reads, one code per sub-block (`subBlocks`, the ranges
// of subBlockVoxels(map.blockVoxels)), x fastest: 0 where the sub-block can
// show something; kLeapCodeInsideBody where it can and is wholly inside the
// body (subBlocks.insideBody: its samples need no mask fetch); 1 where it
// cannot but its block can (leap over the sub-block); 1 + D where its block
// is at distance D >= 1 (leap over the cube of blocks), at most 254: a
// shorter leap than D allows skips only transparent samples too. One texture
// fetch per sub-block then serves both levels and the mask. `codes` is
// resized and keeps its storage: at every opacity change a fresh 12 MB
// buffer (full phantom) cost 3x the codes themselves in page faults.
inline constexpr std::uint8_t kLeapCodeInsideBody = 255;
void subBlockLeapCodes(const EmptySpaceMap& map, const BlockRanges& subBlocks, std::vector<std::uint8_t>& codes);

}  // namespace volfocus
