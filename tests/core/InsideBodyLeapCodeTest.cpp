// The leap code kLeapCodeInsideBody (core/EmptySpaceMap.h): the sub-blocks
// whose samples the ray caster need not look up in the body mask, on a
// volume of tissue that shows everywhere and hand-made masks.
#include "core/EmptySpaceMap.h"

#include <glm/glm.hpp>
#include <gtest/gtest.h>

#include <cctype>
#include <cstddef>
#include <ostream>
#include <string>
#include <vector>

namespace volfocus {
namespace {

constexpr glm::dvec3 kIsotropic{0.7, 0.7, 0.7};       // sub-blocks of 2 x 2 x 2 voxels
constexpr glm::dvec3 kThickSlices{0.48, 0.48, 2.37};  // 2 x 2 x 1, as phantom-tilt
constexpr double kTissueHu = 40.0;
constexpr double kTransparentUpToHu = 0.0;  // the tissue shows

std::size_t indexOf(glm::ivec3 i, glm::ivec3 n) {
    return (static_cast<std::size_t>(i.z) * static_cast<std::size_t>(n.y) + static_cast<std::size_t>(i.y)) *
               static_cast<std::size_t>(n.x) +
           static_cast<std::size_t>(i.x);
}

Volume tissue(glm::ivec3 n, glm::dvec3 spacingMm) {
    std::vector<std::int16_t> voxels(static_cast<std::size_t>(n.x * n.y * n.z), static_cast<std::int16_t>(kTissueHu));
    auto v = Volume::create(makeAxisAlignedGeometry(n, spacingMm), std::move(voxels));
    EXPECT_TRUE(v.ok());
    return std::move(*v);
}

// Cells of `cellVoxels`, inside the body in the cell box [lo, hi].
BodyMask boxMask(glm::ivec3 dimensions, glm::ivec3 cellVoxels, glm::ivec3 lo, glm::ivec3 hi) {
    BodyMask m;
    m.dimensions = dimensions;
    m.cellVoxels = cellVoxels;
    m.cells = (dimensions + cellVoxels - 1) / cellVoxels;
    m.bodyFound = true;
    m.inside.assign(static_cast<std::size_t>(m.cells.x * m.cells.y * m.cells.z), 0);
    for (int z = lo.z; z <= hi.z; ++z)
        for (int y = lo.y; y <= hi.y; ++y)
            for (int x = lo.x; x <= hi.x; ++x) m.inside[indexOf({x, y, z}, m.cells)] = 1;
    return m;
}

enum class Expected {
    InsideBody,  // kLeapCodeInsideBody: no sample reads the mask
    ReadsMask,   // 0: shows, each sample looks its cell up
    Empty,       // hidden: a leap code, as without the flag
};

struct InsideBodyCase {
    const char* name;
    glm::ivec3 dimensions;
    glm::dvec3 spacingMm;
    glm::ivec3 cellVoxels;
    glm::ivec3 insideMin;  // cells
    glm::ivec3 insideMax;
    glm::ivec3 subBlock;
    Expected expected;
};

const InsideBodyCase kCases[] = {
    {"deep inside, cells on the sub-blocks",
     {24, 24, 24},
     kIsotropic,
     {2, 2, 2},
     {2, 2, 2},
     {9, 9, 9},
     {5, 5, 5},
     Expected::InsideBody},
    // Cells of 3 voxels: sub-block 4 holds voxels 8 (cell 2, outside) and 9
    // (cell 3, inside).
    {"straddling the body's boundary",
     {24, 24, 24},
     kIsotropic,
     {3, 3, 3},
     {3, 3, 3},
     {6, 6, 6},
     {4, 6, 6},
     Expected::ReadsMask},
    {"just inside that boundary",
     {24, 24, 24},
     kIsotropic,
     {3, 3, 3},
     {3, 3, 3},
     {6, 6, 6},
     {5, 6, 6},
     Expected::InsideBody},
    {"far outside the body", {24, 24, 24}, kIsotropic, {3, 3, 3}, {3, 3, 3}, {6, 6, 6}, {0, 0, 0}, Expected::Empty},
    // Voxels 4 and 5 in an outside cell; the trilinear neighbourhood reaches
    // voxel 6, inside: shown, and each sample reads its own cell.
    {"outside, beside the body",
     {24, 24, 24},
     kIsotropic,
     {2, 2, 2},
     {3, 3, 3},
     {9, 9, 9},
     {2, 5, 5},
     Expected::ReadsMask},
    // 25 voxels: the last sub-block holds voxel 24 and reaches past the
    // face; a point on the face reads the last cell, clamped.
    {"the far corner, the body reaching the faces",
     {25, 25, 25},
     kIsotropic,
     {2, 2, 2},
     {1, 1, 1},
     {12, 12, 12},
     {12, 12, 12},
     Expected::InsideBody},
    {"the far corner, its cells outside",
     {25, 25, 25},
     kIsotropic,
     {2, 2, 2},
     {1, 1, 1},
     {11, 11, 11},
     {12, 12, 12},
     Expected::ReadsMask},
    {"the near corner, the body reaching the faces",
     {25, 25, 25},
     kIsotropic,
     {2, 2, 2},
     {0, 0, 0},
     {11, 11, 11},
     {0, 0, 0},
     Expected::InsideBody},
    {"thick slices, inside",
     {32, 32, 12},
     kThickSlices,
     {4, 4, 2},
     {1, 1, 1},
     {6, 6, 4},
     {6, 6, 2},
     Expected::InsideBody},
    {"thick slices, the slice below the body",
     {32, 32, 12},
     kThickSlices,
     {4, 4, 2},
     {1, 1, 1},
     {6, 6, 4},
     {6, 6, 1},
     Expected::ReadsMask},
    {"cells larger than a block, inside one",
     {30, 30, 30},
     kIsotropic,
     {5, 5, 5},
     {1, 1, 1},
     {3, 3, 3},
     {3, 3, 3},
     Expected::InsideBody},
    // Sub-block 2 holds voxels 4 (cell 0) and 5 (cell 1).
    {"cells larger than a block, across two",
     {30, 30, 30},
     kIsotropic,
     {5, 5, 5},
     {1, 1, 1},
     {3, 3, 3},
     {2, 3, 3},
     Expected::ReadsMask},
};

struct Coded {
    EmptySpaceRanges ranges;
    std::vector<std::uint8_t> codes;      // with the mask's inside flags
    std::vector<std::uint8_t> unflagged;  // the same ranges without them
};

Coded codesFor(const InsideBodyCase& c, const BodyMask& mask) {
    Coded out;
    out.ranges = hideOutsideBody(computeEmptySpaceRanges(tissue(c.dimensions, c.spacingMm)), mask);
    const EmptySpaceMap map = buildEmptySpaceMap(out.ranges.blocks, kTransparentUpToHu);
    subBlockLeapCodes(map, out.ranges.subBlocks, out.codes);
    BlockRanges withoutFlags = out.ranges.subBlocks;
    withoutFlags.insideBody.clear();
    subBlockLeapCodes(map, withoutFlags, out.unflagged);
    return out;
}

void PrintTo(const InsideBodyCase& c, std::ostream* out) { *out << c.name; }

class InsideBodyLeapCodeTest : public ::testing::TestWithParam<InsideBodyCase> {};

TEST_P(InsideBodyLeapCodeTest, TheSubBlockIsMarkedOnlyWhenNoPointInItReadsACellOutsideTheBody) {
    const InsideBodyCase& c = GetParam();
    const BodyMask mask = boxMask(c.dimensions, c.cellVoxels, c.insideMin, c.insideMax);
    const Coded coded = codesFor(c, mask);
    const BlockRanges& sub = coded.ranges.subBlocks;
    ASSERT_EQ(coded.codes.size(), sub.max.size());
    const int code = coded.codes[indexOf(c.subBlock, sub.blocks)];
    switch (c.expected) {
    case Expected::InsideBody: EXPECT_EQ(code, kLeapCodeInsideBody); break;
    case Expected::ReadsMask: EXPECT_EQ(code, 0); break;
    case Expected::Empty:
        EXPECT_GE(code, 1);
        EXPECT_LT(code, kLeapCodeInsideBody);
        break;
    }
}

// Over every sub-block: the mark replaces only code 0 (a leap is the same),
// and every point of a marked sub-block, a quarter voxel apart, on the
// volume's far faces too, reads an inside cell (floor(p / cell), clamped,
// as the ray caster looks it up).
TEST_P(InsideBodyLeapCodeTest, EveryPointOfAMarkedSubBlockReadsInsideAndNoLeapChanges) {
    const InsideBodyCase& c = GetParam();
    const BodyMask mask = boxMask(c.dimensions, c.cellVoxels, c.insideMin, c.insideMax);
    const Coded coded = codesFor(c, mask);
    const BlockRanges& sub = coded.ranges.subBlocks;
    int marked = 0;
    for (int z = 0; z < sub.blocks.z; ++z)
        for (int y = 0; y < sub.blocks.y; ++y)
            for (int x = 0; x < sub.blocks.x; ++x) {
                const glm::ivec3 s(x, y, z);
                const std::size_t i = indexOf(s, sub.blocks);
                if (coded.codes[i] != kLeapCodeInsideBody) {
                    ASSERT_EQ(coded.codes[i], coded.unflagged[i]) << c.name;
                    continue;
                }
                ASSERT_EQ(coded.unflagged[i], 0) << c.name;
                ++marked;
                const glm::ivec3 first = s * sub.blockVoxels;
                const glm::ivec3 quarters = 4 * sub.blockVoxels;
                for (int qz = 0; qz <= quarters.z; ++qz)
                    for (int qy = 0; qy <= quarters.y; ++qy)
                        for (int qx = 0; qx <= quarters.x; ++qx) {
                            const glm::ivec3 q(qx, qy, qz);
                            const glm::dvec3 p = glm::dvec3(first) + glm::dvec3(q) / 4.0;
                            // The sub-block's far face belongs to the next
                            // one, except on the volume's face.
                            bool beyond = false;
                            for (int a = 0; a < 3; ++a)
                                beyond = beyond || (q[a] == quarters[a] && p[a] != c.dimensions[a]);
                            if (beyond || glm::any(glm::greaterThan(p, glm::dvec3(c.dimensions)))) continue;
                            const glm::ivec3 cell = glm::clamp(glm::ivec3(glm::floor(p / glm::dvec3(c.cellVoxels))),
                                                               glm::ivec3(0), mask.cells - 1);
                            ASSERT_EQ(mask.inside[indexOf(cell, mask.cells)], 1)
                                << c.name << ": sub-block " << x << " " << y << " " << z << ", point " << p.x << " "
                                << p.y << " " << p.z;
                        }
            }
    if (c.expected == Expected::InsideBody) {
        EXPECT_GT(marked, 0) << c.name;
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, InsideBodyLeapCodeTest, ::testing::ValuesIn(kCases), [](const auto& testInfo) {
    std::string name;
    for (const char* p = testInfo.param.name; *p; ++p) name += std::isalnum(static_cast<unsigned char>(*p)) ? *p : '_';
    return name;
});

TEST(InsideBodyLeapCodeTest, WithoutABodyNothingIsMarked) {
    const InsideBodyCase& c = kCases[0];
    BodyMask mask = boxMask(c.dimensions, c.cellVoxels, c.insideMin, c.insideMax);
    mask.bodyFound = false;
    const Coded coded = codesFor(c, mask);
    EXPECT_TRUE(coded.ranges.subBlocks.insideBody.empty());
    EXPECT_EQ(coded.codes, coded.unflagged);
}

}  // namespace
}  // namespace volfocus
