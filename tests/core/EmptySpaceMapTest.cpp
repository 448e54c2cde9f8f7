#include "core/EmptySpaceMap.h"

#include "core/ReferenceRenderer.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <random>

namespace volfocus {
namespace {

// A volume of soft tissue (40 HU) with a few bright voxels (1000 HU), on
// dimensions that are not multiples of the block size.
Volume tissueWithSpots(glm::ivec3 n, std::vector<glm::ivec3> spots, glm::dvec3 spacingMm = {0.5, 0.5, 1.25}) {
    std::vector<std::int16_t> voxels(static_cast<std::size_t>(n.x * n.y * n.z), 40);
    for (const glm::ivec3 s : spots) voxels[static_cast<std::size_t>((s.z * n.y + s.y) * n.x + s.x)] = 1000;
    auto v = Volume::create(makeAxisAlignedGeometry(n, spacingMm), std::move(voxels));
    EXPECT_TRUE(v.ok());
    return std::move(*v);
}

int chebyshev(glm::ivec3 a, glm::ivec3 b) {
    const glm::ivec3 d = glm::abs(a - b);
    return std::max({d.x, d.y, d.z});
}

struct SpotCase {
    const char* name;
    glm::ivec3 dimensions;
    std::vector<glm::ivec3> spots;
    glm::dvec3 spacingMm;  // decides the blocks' shape
};

constexpr glm::dvec3 kIsotropic{0.7, 0.7, 0.7};       // blocks of 4 x 4 x 4 voxels
constexpr glm::dvec3 kThinSlices{0.5, 0.5, 1.25};     // 4 x 4 x 2
constexpr glm::dvec3 kThickSlices{0.48, 0.48, 2.37};  // 4 x 4 x 1, as phantom-tilt

// Spots spread by a fixed linear congruential sequence.
std::vector<glm::ivec3> scatteredSpots(glm::ivec3 n, int count) {
    std::vector<glm::ivec3> spots;
    unsigned seed = 12345;
    auto next = [&](int range) { return static_cast<int>((seed = seed * 1103515245u + 12345u) >> 8) % range; };
    for (int i = 0; i < count; ++i) spots.push_back({next(n.x), next(n.y), next(n.z)});
    return spots;
}

const SpotCase kSpotCases[] = {
    {"one spot inside", {37, 29, 19}, {{20, 14, 9}}, kIsotropic},
    {"one spot inside, thin slices", {37, 29, 19}, {{20, 14, 9}}, kThinSlices},
    {"spots on the corners", {37, 29, 19}, {{0, 0, 0}, {36, 28, 18}}, kThinSlices},
    {"spot on a block border", {24, 24, 24}, {{8, 15, 16}}, kIsotropic},
    {"one slice", {33, 21, 1}, {{5, 5, 0}}, kThinSlices},
    {"scattered spots",
     {61, 47, 33},
     {{3, 40, 2}, {30, 5, 30}, {60, 46, 0}, {17, 17, 17}, {45, 30, 9}, {8, 2, 25}},
     kThickSlices},
    {"forty random spots", {83, 71, 52}, scatteredSpots({83, 71, 52}, 40), kIsotropic},
    {"forty random spots, thick slices", {83, 71, 52}, scatteredSpots({83, 71, 52}, 40), kThickSlices},
};

struct BlockShapeCase {
    const char* name;
    glm::dvec3 spacingMm;
    glm::ivec3 blockVoxels;
};

const BlockShapeCase kBlockShapeCases[] = {
    {"isotropic", {0.7, 0.7, 0.7}, {4, 4, 4}},
    {"thin slices", {0.5, 0.5, 1.25}, {4, 4, 2}},
    {"phantom-tilt, 2.4 mm slices", {0.482421875, 0.482421875, 2.370809116495252}, {4, 4, 1}},
    {"slices thicker than four pixels", {0.4, 0.4, 5.0}, {4, 4, 1}},
    {"coarse rows", {0.5, 1.0, 0.5}, {4, 2, 4}},
};

TEST(EmptySpaceMapTest, BlocksAreAboutAsLongInMillimetresOnEveryAxis) {
    for (const BlockShapeCase& c : kBlockShapeCases) {
        EXPECT_EQ(emptySpaceBlockVoxels(c.spacingMm), c.blockVoxels) << c.name;
    }
}

TEST(EmptySpaceMapTest, BlockRangesHoldEveryVoxelATrilinearSampleInTheBlockReads) {
    for (const SpotCase& c : kSpotCases) {
        const Volume v = tissueWithSpots(c.dimensions, c.spots, c.spacingMm);
        const BlockRanges r = computeBlockRanges(v);
        ASSERT_EQ(r.blockVoxels, emptySpaceBlockVoxels(c.spacingMm)) << c.name;
        ASSERT_EQ(r.blocks, (c.dimensions + r.blockVoxels - 1) / r.blockVoxels) << c.name;
        for (int bz = 0; bz < r.blocks.z; ++bz)
            for (int by = 0; by < r.blocks.y; ++by)
                for (int bx = 0; bx < r.blocks.x; ++bx) {
                    const glm::ivec3 b(bx, by, bz);
                    // Brute force: voxels within one of the block's own.
                    const glm::ivec3 lo = glm::max(b * r.blockVoxels - 1, glm::ivec3(0));
                    const glm::ivec3 hi = glm::min((b + 1) * r.blockVoxels, c.dimensions - 1);
                    bool bright = false;
                    for (const glm::ivec3 s : c.spots)
                        bright |= glm::all(glm::greaterThanEqual(s, lo)) && glm::all(glm::lessThanEqual(s, hi));
                    const std::size_t i = static_cast<std::size_t>((bz * r.blocks.y + by) * r.blocks.x + bx);
                    EXPECT_EQ(r.max[i], bright ? 1000 : 40) << c.name << " block " << bx << " " << by << " " << bz;
                }
    }
}

TEST(EmptySpaceMapTest, DistancesAreChebyshevBlocksToTheNearestVisibleBlock) {
    for (const SpotCase& c : kSpotCases) {
        const BlockRanges r = computeBlockRanges(tissueWithSpots(c.dimensions, c.spots, c.spacingMm));
        const EmptySpaceMap map = buildEmptySpaceMap(r, 500.0);
        std::vector<glm::ivec3> visible;
        for (int bz = 0; bz < r.blocks.z; ++bz)
            for (int by = 0; by < r.blocks.y; ++by)
                for (int bx = 0; bx < r.blocks.x; ++bx)
                    if (r.max[static_cast<std::size_t>((bz * r.blocks.y + by) * r.blocks.x + bx)] > 500)
                        visible.push_back({bx, by, bz});
        ASSERT_FALSE(visible.empty());
        for (int bz = 0; bz < r.blocks.z; ++bz)
            for (int by = 0; by < r.blocks.y; ++by)
                for (int bx = 0; bx < r.blocks.x; ++bx) {
                    int expected = 255;
                    for (const glm::ivec3 o : visible) expected = std::min(expected, chebyshev({bx, by, bz}, o));
                    EXPECT_EQ(map.distance[static_cast<std::size_t>((bz * r.blocks.y + by) * r.blocks.x + bx)],
                              expected)
                        << c.name << " block " << bx << " " << by << " " << bz;
                }
        ASSERT_TRUE(map.occupiedVoxels.has_value());
        for (const glm::ivec3 s : c.spots) {
            EXPECT_TRUE(glm::all(glm::greaterThanEqual(s, map.occupiedVoxels->first)) &&
                        glm::all(glm::lessThan(s, map.occupiedVoxels->second)))
                << c.name;
        }
    }
}

TEST(EmptySpaceMapTest, BlocksCoarsenedFromSubBlocksHaveTheRangesOfBlocksComputedWhole) {
    for (const SpotCase& c : kSpotCases) {
        const Volume v = tissueWithSpots(c.dimensions, c.spots, c.spacingMm);
        const EmptySpaceRanges r = computeEmptySpaceRanges(v);
        const glm::ivec3 blockVoxels = emptySpaceBlockVoxels(c.spacingMm);
        EXPECT_EQ(r.subBlocks.blockVoxels, subBlockVoxels(blockVoxels)) << c.name;
        const BlockRanges whole = computeBlockRanges(v, blockVoxels);
        EXPECT_EQ(r.blocks.blockVoxels, whole.blockVoxels) << c.name;
        EXPECT_EQ(r.blocks.blocks, whole.blocks) << c.name;
        EXPECT_EQ(r.blocks.max, whole.max) << c.name;
    }
}

TEST(EmptySpaceMapTest, LeapCodesNameTheSubBlockOrTheBlockDistance) {
    for (const SpotCase& c : kSpotCases) {
        const EmptySpaceRanges r = computeEmptySpaceRanges(tissueWithSpots(c.dimensions, c.spots, c.spacingMm));
        const EmptySpaceMap map = buildEmptySpaceMap(r.blocks, 500.0);
        std::vector<std::uint8_t> codes(3, 7);  // storage reused, contents replaced
        subBlockLeapCodes(map, r.subBlocks, codes);
        const glm::ivec3 n = r.subBlocks.blocks;
        ASSERT_EQ(codes.size(), r.subBlocks.max.size());
        for (int z = 0; z < n.z; ++z)
            for (int y = 0; y < n.y; ++y)
                for (int x = 0; x < n.x; ++x) {
                    const std::size_t i = static_cast<std::size_t>((z * n.y + y) * n.x + x);
                    // The block holding the sub-block, from voxel positions.
                    const glm::ivec3 b = glm::ivec3(x, y, z) * r.subBlocks.blockVoxels / r.blocks.blockVoxels;
                    const int d =
                        map.distance[static_cast<std::size_t>((b.z * map.blocks.y + b.y) * map.blocks.x + b.x)];
                    const int expected = d > 0 ? d + 1 : (r.subBlocks.max[i] > 500 ? 0 : 1);
                    EXPECT_EQ(codes[i], expected) << c.name << " sub-block " << x << " " << y << " " << z;
                }
    }
}

// What the ray caster relies on: from any point of a sub-block with code 1,
// every trilinear sample in the sub-block, and from one with code 1 + D,
// every sample in the cube of blocks within D - 1 of its block, both widened
// by just under half a voxel, reads tissue only.
TEST(EmptySpaceMapTest, NoSampleNearTheEmptyRegionAroundAPointReadsAVisibleValue) {
    for (const SpotCase& c : kSpotCases) {
        const Volume v = tissueWithSpots(c.dimensions, c.spots, c.spacingMm);
        const EmptySpaceRanges r = computeEmptySpaceRanges(v);
        const EmptySpaceMap map = buildEmptySpaceMap(r.blocks, 500.0);
        std::vector<std::uint8_t> codes;
        subBlockLeapCodes(map, r.subBlocks, codes);
        std::mt19937 random(7);
        std::uniform_real_distribution<double> unit(0.0, 1.0);
        const glm::dvec3 n(c.dimensions);
        int checked[2] = {0, 0};
        for (int trial = 0; trial < 8000; ++trial) {
            const glm::dvec3 p = glm::dvec3(unit(random), unit(random), unit(random)) * n;
            const glm::ivec3 s = glm::min(glm::ivec3(p / glm::dvec3(r.subBlocks.blockVoxels)), r.subBlocks.blocks - 1);
            const int code =
                codes[static_cast<std::size_t>((s.z * r.subBlocks.blocks.y + s.y) * r.subBlocks.blocks.x + s.x)];
            if (code == 0) continue;
            const bool sub = code == 1;
            const glm::dvec3 size(sub ? r.subBlocks.blockVoxels : r.blocks.blockVoxels);
            const glm::dvec3 corner = sub ? glm::dvec3(s) : glm::floor(p / size);
            const double d = sub ? 1.0 : code - 1.0;
            const glm::dvec3 lo = (corner - (d - 1.0)) * size - 0.4999;
            const glm::dvec3 hi = (corner + d) * size + 0.4999;
            // Half the trials on the widened region's faces, where it matters.
            glm::dvec3 f(unit(random), unit(random), unit(random));
            if (trial % 2 == 0) f[trial / 2 % 3] = trial % 4 == 0 ? 0.0 : 1.0;
            const glm::dvec3 q = glm::clamp(lo + f * (hi - lo), glm::dvec3(0.0), n);
            EXPECT_LE(sampleTrilinear(v, q / n), 40.0 + 1e-9)
                << c.name << " from " << p.x << " " << p.y << " " << p.z << " at " << q.x << " " << q.y << " " << q.z;
            ++checked[sub ? 0 : 1];
        }
        EXPECT_GT(checked[1], 500) << c.name;
    }
}

TEST(EmptySpaceMapTest, AVolumeWithNothingVisibleHasNoOccupiedBox) {
    const BlockRanges r = computeBlockRanges(tissueWithSpots({17, 9, 30}, {{3, 3, 3}}));
    const EmptySpaceMap map = buildEmptySpaceMap(r, 1000.0);
    EXPECT_FALSE(map.occupiedVoxels.has_value());
    EXPECT_TRUE(std::all_of(map.distance.begin(), map.distance.end(), [](std::uint8_t d) { return d == 255; }));
}

}  // namespace
}  // namespace volfocus
