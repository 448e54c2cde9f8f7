#include "core/EmptySpaceMap.h"

#include <algorithm>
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

// One pass of the separable Chebyshev distance transform along a line of
// `count` values `stride` apart: d(i) = min_j max(|i - j|, d(j)). The search
// runs outward from i and stops once |i - j| reaches the best so far, so a
// pass costs the line's length times the distances in it.
void chebyshevPass(std::uint16_t* line, int count, std::size_t stride, std::vector<std::uint16_t>& scratch) {
    scratch.resize(static_cast<std::size_t>(count));
    std::uint16_t lowest = std::numeric_limits<std::uint16_t>::max();
    for (int i = 0; i < count; ++i) {
        scratch[static_cast<std::size_t>(i)] = line[static_cast<std::size_t>(i) * stride];
        lowest = std::min(lowest, scratch[static_cast<std::size_t>(i)]);
    }
    if (lowest == std::numeric_limits<std::uint16_t>::max()) return;  // nothing visible on this line
    for (int i = 0; i < count; ++i) {
        int best = scratch[static_cast<std::size_t>(i)];
        for (int r = 1; r < best && (i - r >= 0 || i + r < count); ++r) {
            if (i - r >= 0) best = std::min(best, std::max(r, int(scratch[static_cast<std::size_t>(i - r)])));
            if (i + r < count) best = std::min(best, std::max(r, int(scratch[static_cast<std::size_t>(i + r)])));
        }
        line[static_cast<std::size_t>(i) * stride] = static_cast<std::uint16_t>(best);
    }
}

} // namespace

BlockRanges computeBlockRanges(const Volume& volume, int blockVoxels) {
    BlockRanges r;
    r.blockVoxels = std::max(1, blockVoxels);
    const int bv = r.blockVoxels;
    const glm::ivec3 n = volume.dimensions();
    r.voxels = n;
    r.blocks = (n + bv - 1) / bv;
    const std::size_t count = static_cast<std::size_t>(r.blocks.x) * static_cast<std::size_t>(r.blocks.y) *
                              static_cast<std::size_t>(r.blocks.z);
    r.min.assign(count, std::numeric_limits<std::int16_t>::max());
    r.max.assign(count, std::numeric_limits<std::int16_t>::min());
    const auto voxels = volume.voxels();
    std::vector<std::int16_t> rowMin(static_cast<std::size_t>(r.blocks.x));
    std::vector<std::int16_t> rowMax(static_cast<std::size_t>(r.blocks.x));
    for (int z = 0; z < n.z; ++z) {
        for (int y = 0; y < n.y; ++y) {
            const std::int16_t* row =
                voxels.data() + (static_cast<std::size_t>(z) * static_cast<std::size_t>(n.y) +
                                 static_cast<std::size_t>(y)) * static_cast<std::size_t>(n.x);
            for (int bx = 0; bx < r.blocks.x; ++bx) {
                const int x0 = std::max(0, bx * bv - 1);
                const int x1 = std::min(n.x - 1, (bx + 1) * bv);
                std::int16_t lo = row[x0], hi = row[x0];
                for (int x = x0 + 1; x <= x1; ++x) {
                    lo = std::min(lo, row[x]);
                    hi = std::max(hi, row[x]);
                }
                rowMin[static_cast<std::size_t>(bx)] = lo;
                rowMax[static_cast<std::size_t>(bx)] = hi;
            }
            for (int bz = firstBlockHolding(z, bv); bz <= lastBlockHolding(z, bv, r.blocks.z); ++bz) {
                for (int by = firstBlockHolding(y, bv); by <= lastBlockHolding(y, bv, r.blocks.y); ++by) {
                    const std::size_t base = indexOf({0, by, bz}, r.blocks);
                    for (int bx = 0; bx < r.blocks.x; ++bx) {
                        const std::size_t i = base + static_cast<std::size_t>(bx);
                        r.min[i] = std::min(r.min[i], rowMin[static_cast<std::size_t>(bx)]);
                        r.max[i] = std::max(r.max[i], rowMax[static_cast<std::size_t>(bx)]);
                    }
                }
            }
        }
    }
    return r;
}

EmptySpaceMap buildEmptySpaceMap(const BlockRanges& ranges, double transparentUpToHu) {
    EmptySpaceMap map;
    map.blockVoxels = ranges.blockVoxels;
    map.blocks = ranges.blocks;
    map.voxels = ranges.voxels;
    const glm::ivec3 nb = ranges.blocks;
    constexpr std::uint16_t kFar = std::numeric_limits<std::uint16_t>::max();
    std::vector<std::uint16_t> d(ranges.max.size());
    glm::ivec3 lo(std::numeric_limits<int>::max()), hi(-1);
    for (int bz = 0; bz < nb.z; ++bz) {
        for (int by = 0; by < nb.y; ++by) {
            for (int bx = 0; bx < nb.x; ++bx) {
                const std::size_t i = indexOf({bx, by, bz}, nb);
                const bool visible = ranges.max[i] > transparentUpToHu;
                d[i] = visible ? 0 : kFar;
                if (visible) {
                    lo = glm::min(lo, glm::ivec3(bx, by, bz));
                    hi = glm::max(hi, glm::ivec3(bx, by, bz));
                }
            }
        }
    }
    if (hi.x >= 0) {
        map.occupiedVoxels = std::pair{lo * ranges.blockVoxels, glm::min((hi + 1) * ranges.blockVoxels, ranges.voxels)};
        // D(b) = min over visible o of max_a |b_a - o_a|, one axis at a time.
        std::vector<std::uint16_t> scratch;
        const std::size_t sx = 1, sy = static_cast<std::size_t>(nb.x),
                          sz = static_cast<std::size_t>(nb.x) * static_cast<std::size_t>(nb.y);
        for (int bz = 0; bz < nb.z; ++bz)
            for (int by = 0; by < nb.y; ++by) chebyshevPass(&d[indexOf({0, by, bz}, nb)], nb.x, sx, scratch);
        for (int bz = 0; bz < nb.z; ++bz)
            for (int bx = 0; bx < nb.x; ++bx) chebyshevPass(&d[indexOf({bx, 0, bz}, nb)], nb.y, sy, scratch);
        for (int by = 0; by < nb.y; ++by)
            for (int bx = 0; bx < nb.x; ++bx) chebyshevPass(&d[indexOf({bx, by, 0}, nb)], nb.z, sz, scratch);
    }
    map.distance.resize(d.size());
    for (std::size_t i = 0; i < d.size(); ++i) map.distance[i] = static_cast<std::uint8_t>(std::min<int>(d[i], 255));
    return map;
}

} // namespace volfocus
