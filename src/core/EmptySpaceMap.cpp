#include "core/EmptySpaceMap.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>

namespace volfocus {

namespace {

std::size_t indexOf(glm::ivec3 b, glm::ivec3 n) {
    return (static_cast<std::size_t>(b.z) * static_cast<std::size_t>(n.y) + static_cast<std::size_t>(b.y)) *
               static_cast<std::size_t>(n.x) +
           static_cast<std::size_t>(b.x);
}

// Blocks b with b * B - 1 <= v <= (b + 1) * B: those whose trilinear
// neighbourhood holds voxel v.
int firstBlockHolding(int v, int blockVoxels) { return std::max(0, (v + blockVoxels - 1) / blockVoxels - 1); }
int lastBlockHolding(int v, int blockVoxels, int blocks) { return std::min(blocks - 1, (v + 1) / blockVoxels); }

}  // namespace

glm::ivec3 emptySpaceBlockVoxels(glm::dvec3 spacingMm) {
    const double finest = std::min({spacingMm.x, spacingMm.y, spacingMm.z});
    glm::ivec3 b;
    for (int a = 0; a < 3; ++a) {
        b[a] = std::clamp(static_cast<int>(std::lround(kEmptySpaceBlockVoxels * finest / spacingMm[a])), 1,
                          kEmptySpaceBlockVoxels);
    }
    return b;
}

BlockRanges computeBlockRanges(const Volume& volume, std::optional<glm::ivec3> blockVoxels) {
    BlockRanges r;
    r.blockVoxels = glm::max(blockVoxels.value_or(emptySpaceBlockVoxels(volume.spacingMm())), glm::ivec3(1));
    const glm::ivec3 bv = r.blockVoxels;
    const glm::ivec3 n = volume.dimensions();
    r.voxels = n;
    r.blocks = (n + bv - 1) / bv;
    const std::size_t count = static_cast<std::size_t>(r.blocks.x) * static_cast<std::size_t>(r.blocks.y) *
                              static_cast<std::size_t>(r.blocks.z);
    r.max.assign(count, std::numeric_limits<std::int16_t>::min());
    const auto voxels = volume.voxels();
    std::vector<std::int16_t> rowMax(static_cast<std::size_t>(r.blocks.x));
    for (int z = 0; z < n.z; ++z) {
        for (int y = 0; y < n.y; ++y) {
            const std::int16_t* row = voxels.data() + (static_cast<std::size_t>(z) * static_cast<std::size_t>(n.y) +
                                                       static_cast<std::size_t>(y)) *
                                                          static_cast<std::size_t>(n.x);
            for (int bx = 0; bx < r.blocks.x; ++bx) {
                const int x0 = std::max(0, bx * bv.x - 1);
                const int x1 = std::min(n.x - 1, (bx + 1) * bv.x);
                std::int16_t hi = row[x0];
                for (int x = x0 + 1; x <= x1; ++x) hi = std::max(hi, row[x]);
                rowMax[static_cast<std::size_t>(bx)] = hi;
            }
            for (int bz = firstBlockHolding(z, bv.z); bz <= lastBlockHolding(z, bv.z, r.blocks.z); ++bz) {
                for (int by = firstBlockHolding(y, bv.y); by <= lastBlockHolding(y, bv.y, r.blocks.y); ++by) {
                    const std::size_t base = indexOf({0, by, bz}, r.blocks);
                    for (int bx = 0; bx < r.blocks.x; ++bx) {
                        const std::size_t i = base + static_cast<std::size_t>(bx);
                        r.max[i] = std::max(r.max[i], rowMax[static_cast<std::size_t>(bx)]);
                    }
                }
            }
        }
    }
    return r;
}

glm::ivec3 subBlockVoxels(glm::ivec3 blockVoxels) { return glm::max(blockVoxels / 2, glm::ivec3(1)); }

BlockRanges coarsenBlockRanges(const BlockRanges& fine, glm::ivec3 factor) {
    BlockRanges r;
    r.blockVoxels = fine.blockVoxels * factor;
    r.voxels = fine.voxels;
    r.blocks = (fine.blocks + factor - 1) / factor;
    r.max.assign(static_cast<std::size_t>(r.blocks.x) * static_cast<std::size_t>(r.blocks.y) *
                     static_cast<std::size_t>(r.blocks.z),
                 std::numeric_limits<std::int16_t>::min());
    for (int z = 0; z < fine.blocks.z; ++z)
        for (int y = 0; y < fine.blocks.y; ++y)
            for (int x = 0; x < fine.blocks.x; ++x) {
                std::int16_t& m = r.max[indexOf(glm::ivec3(x, y, z) / factor, r.blocks)];
                m = std::max(m, fine.max[indexOf({x, y, z}, fine.blocks)]);
            }
    return r;
}

EmptySpaceRanges computeEmptySpaceRanges(const Volume& volume) {
    const glm::ivec3 blockVoxels = emptySpaceBlockVoxels(volume.spacingMm());
    const glm::ivec3 subVoxels = subBlockVoxels(blockVoxels);
    EmptySpaceRanges r;
    r.subBlocks = computeBlockRanges(volume, subVoxels);
    r.blocks = coarsenBlockRanges(r.subBlocks, blockVoxels / subVoxels);
    return r;
}

void subBlockLeapCodes(const EmptySpaceMap& map, const BlockRanges& subBlocks, std::vector<std::uint8_t>& codes) {
    const glm::ivec3 factor = map.blockVoxels / subBlocks.blockVoxels;
    const glm::ivec3 n = subBlocks.blocks;
    codes.resize(subBlocks.max.size());
    const std::uint8_t* inside = subBlocks.insideBody.size() == codes.size() ? subBlocks.insideBody.data() : nullptr;
    std::vector<int> blockOfX(static_cast<std::size_t>(n.x));
    for (int x = 0; x < n.x; ++x) blockOfX[static_cast<std::size_t>(x)] = x / factor.x;
    for (int z = 0; z < n.z; ++z)
        for (int y = 0; y < n.y; ++y) {
            const std::size_t row = indexOf({0, y, z}, n);
            const std::uint8_t* distances = map.distance.data() + indexOf({0, y / factor.y, z / factor.z}, map.blocks);
            for (int x = 0; x < n.x; ++x) {
                const std::size_t i = row + static_cast<std::size_t>(x);
                const int d = distances[blockOfX[static_cast<std::size_t>(x)]];
                if (d > 0) {
                    codes[i] = static_cast<std::uint8_t>(std::min(d + 1, kLeapCodeInsideBody - 1));
                } else if (subBlocks.max[i] <= map.transparentUpToHu) {
                    codes[i] = 1;
                } else {
                    codes[i] = inside && inside[i] ? kLeapCodeInsideBody : 0;
                }
            }
        }
}

EmptySpaceMap buildEmptySpaceMap(const BlockRanges& ranges, double transparentUpToHu) {
    EmptySpaceMap map;
    map.transparentUpToHu = transparentUpToHu;
    map.blockVoxels = ranges.blockVoxels;
    map.blocks = ranges.blocks;
    map.voxels = ranges.voxels;
    const glm::ivec3 nb = ranges.blocks;
    // Chessboard distance by two raster passes over the 26-neighbourhood
    // (Rosenfeld and Pfaltz's sequential transform, exact for this metric),
    // on a grid padded by one block of "far" so no neighbour needs a bounds
    // check: each pass takes the 13 neighbours already visited.
    constexpr int kFar = 1 << 20;
    const glm::ivec3 np = nb + 2;
    const auto padded = [&](int x, int y, int z) {
        return (static_cast<std::size_t>(z) * static_cast<std::size_t>(np.y) + static_cast<std::size_t>(y)) *
                   static_cast<std::size_t>(np.x) +
               static_cast<std::size_t>(x);
    };
    std::vector<int> d(static_cast<std::size_t>(np.x) * static_cast<std::size_t>(np.y) * static_cast<std::size_t>(np.z),
                       kFar);
    glm::ivec3 lo(std::numeric_limits<int>::max()), hi(-1);
    for (int bz = 0; bz < nb.z; ++bz) {
        for (int by = 0; by < nb.y; ++by) {
            for (int bx = 0; bx < nb.x; ++bx) {
                if (ranges.max[indexOf({bx, by, bz}, nb)] > transparentUpToHu) {
                    d[padded(bx + 1, by + 1, bz + 1)] = 0;
                    lo = glm::min(lo, glm::ivec3(bx, by, bz));
                    hi = glm::max(hi, glm::ivec3(bx, by, bz));
                }
            }
        }
    }
    map.distance.assign(ranges.max.size(), 255);
    if (hi.x < 0) return map;
    map.occupiedVoxels = std::pair{lo * ranges.blockVoxels, glm::min((hi + 1) * ranges.blockVoxels, ranges.voxels)};
    // Offsets of the 12 neighbours before a block in raster order that lie
    // in earlier rows: a row takes them all at once (they are final by then,
    // and the loop over the row vectorizes), then its own left neighbour in
    // order, which gives what one block at a time over all 13 gives (2.5x
    // faster: 8 ms instead of 19-22 for the full phantom's 128 x 128 x 61).
    std::vector<std::ptrdiff_t> earlierRows;
    for (int dz = -1; dz <= 0; ++dz)
        for (int dy = -1; dy <= 1; ++dy)
            for (int dx = -1; dx <= 1; ++dx)
                if (dz < 0 || (dz == 0 && dy < 0))
                    earlierRows.push_back((static_cast<std::ptrdiff_t>(dz) * np.y + dy) * np.x + dx);
    const std::ptrdiff_t rowLength = nb.x;
    std::vector<int> fromRows(static_cast<std::size_t>(rowLength));
    const auto pass = [&](int* row, int step) {
        int* m = fromRows.data();
        std::fill(m, m + rowLength, kFar);
        for (const std::ptrdiff_t o : earlierRows) {
            const int* other = row + step * o;
            for (std::ptrdiff_t x = 0; x < rowLength; ++x) m[x] = std::min(m[x], other[x]);
        }
        for (std::ptrdiff_t x = 0; x < rowLength; ++x) row[x] = std::min(row[x], m[x] + 1);
    };
    for (int bz = 1; bz <= nb.z; ++bz)
        for (int by = 1; by <= nb.y; ++by) {
            int* row = d.data() + padded(1, by, bz);
            pass(row, 1);
            for (std::ptrdiff_t x = 0; x < rowLength; ++x) row[x] = std::min(row[x], row[x - 1] + 1);
        }
    for (int bz = nb.z; bz >= 1; --bz)
        for (int by = nb.y; by >= 1; --by) {
            int* row = d.data() + padded(1, by, bz);
            pass(row, -1);
            for (std::ptrdiff_t x = rowLength - 1; x >= 0; --x) row[x] = std::min(row[x], row[x + 1] + 1);
            std::uint8_t* out = map.distance.data() + indexOf({0, by - 1, bz - 1}, nb);
            for (std::ptrdiff_t x = 0; x < rowLength; ++x) out[x] = static_cast<std::uint8_t>(std::min(row[x], 255));
        }
    return map;
}

namespace {

void hideOutsideBody(BlockRanges& r, const BodyMask& mask) {
    const glm::ivec3 cells = mask.cells;
    const auto cellInside = [&](int x, int y, int z) {
        return mask.inside[(static_cast<std::size_t>(z) * static_cast<std::size_t>(cells.y) +
                            static_cast<std::size_t>(y)) *
                               static_cast<std::size_t>(cells.x) +
                           static_cast<std::size_t>(x)] != 0;
    };
    for (int bz = 0; bz < r.blocks.z; ++bz)
        for (int by = 0; by < r.blocks.y; ++by)
            for (int bx = 0; bx < r.blocks.x; ++bx) {
                const glm::ivec3 b(bx, by, bz);
                // The neighbourhood's voxels, then the cells that hold them.
                const glm::ivec3 lo = glm::clamp(b * r.blockVoxels - 1, glm::ivec3(0), r.voxels - 1);
                const glm::ivec3 hi = glm::clamp((b + 1) * r.blockVoxels, glm::ivec3(0), r.voxels - 1);
                const glm::ivec3 c0 = lo / mask.cellVoxels;
                const glm::ivec3 c1 = hi / mask.cellVoxels;
                bool shown = false;
                for (int z = c0.z; z <= c1.z && !shown; ++z)
                    for (int y = c0.y; y <= c1.y && !shown; ++y)
                        for (int x = c0.x; x <= c1.x && !shown; ++x) shown = cellInside(x, y, z);
                if (!shown) {
                    r.max[(static_cast<std::size_t>(bz) * static_cast<std::size_t>(r.blocks.y) +
                           static_cast<std::size_t>(by)) *
                              static_cast<std::size_t>(r.blocks.x) +
                          static_cast<std::size_t>(bx)] = std::numeric_limits<std::int16_t>::min();
                }
            }
}

// A point p (voxels) reads the cell floor(p / cellVoxels) clamped to the
// mask (shaders/raycast.frag.glsl, bodyCell); for a point of block b the
// cells from b * B / C to ((b + 1) * B - 1) / C, the last of the mask at
// most. The ray caster tests a sample's cell against the block's voxels the
// same way, so a rounding that puts a sample's point in the next block
// cannot read a cell that was not checked here.
void markInsideBody(BlockRanges& r, const BodyMask& mask) {
    const glm::ivec3 cells = mask.cells;
    r.insideBody.assign(r.max.size(), 0);
    for (int bz = 0; bz < r.blocks.z; ++bz)
        for (int by = 0; by < r.blocks.y; ++by)
            for (int bx = 0; bx < r.blocks.x; ++bx) {
                const glm::ivec3 b(bx, by, bz);
                const glm::ivec3 c0 = b * r.blockVoxels / mask.cellVoxels;
                const glm::ivec3 c1 = glm::min(((b + 1) * r.blockVoxels - 1) / mask.cellVoxels, cells - 1);
                bool inside = true;
                for (int z = c0.z; z <= c1.z && inside; ++z)
                    for (int y = c0.y; y <= c1.y && inside; ++y)
                        for (int x = c0.x; x <= c1.x && inside; ++x)
                            inside = mask.inside[indexOf({x, y, z}, cells)] != 0;
                r.insideBody[indexOf(b, r.blocks)] = inside ? 1 : 0;
            }
}

}  // namespace

EmptySpaceRanges hideOutsideBody(const EmptySpaceRanges& ranges, const BodyMask& mask) {
    EmptySpaceRanges out = ranges;
    if (mask.dimensions != ranges.blocks.voxels || !mask.bodyFound) return out;
    hideOutsideBody(out.blocks, mask);
    hideOutsideBody(out.subBlocks, mask);
    markInsideBody(out.blocks, mask);
    markInsideBody(out.subBlocks, mask);
    return out;
}

}  // namespace volfocus
