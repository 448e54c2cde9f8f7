#include "core/DisplayedBlockGrid.h"

#include <gtest/gtest.h>

namespace volfocus {
namespace {

FocusContext context(MappingKind kind) {
    FocusContextParams p;
    p.mapping = {kind, 2.5, 1.5, 0.25};
    NormalizedFocus f;
    f.axis[0] = {0.4, 0.08};
    f.axis[1] = {0.5, 0.05};
    f.axis[2] = {0.7, 0.1};
    auto c = makeFocusContext(p, f, {0, 0, 1});
    EXPECT_TRUE(c.ok());
    return *c;
}

constexpr glm::ivec3 kVoxels{128, 100, 60};
constexpr glm::ivec3 kBoundaryVoxels{2, 2, 1};

struct GridCase {
    const char* name;
    MappingKind kind;
    LutFormat format;
    CropBox domain;
};

const GridCase kSeparableMappings[] = {
    {"bifocal, float32", MappingKind::Bifocal, LutFormat::Float32, {}},
    {"fisheye, float32", MappingKind::Fisheye, LutFormat::Float32, {}},
    {"bifocal, float16", MappingKind::Bifocal, LutFormat::Float16, {}},
    {"fisheye, unorm8 (no interpolation between texels)", MappingKind::Fisheye, LutFormat::Unorm8, {}},
    {"bifocal in a crop box", MappingKind::Bifocal, LutFormat::Float32, {{0.2, 0.1, 0.0}, {0.7, 0.9, 0.5}}},
};

// The original point a displayed one samples along axis a, as a GPU
// filters the LUT (8-bit weights) and clamps it into the domain.
double sampledOriginal(const EffectLut& lut, const CropBox& domain, int a, double displayed) {
    const double lo = domain.min[a], size = domain.max[a] - domain.min[a];
    if (displayed <= lo || displayed >= lo + size) return displayed;
    const double x = (displayed - lo) / size;
    const double offset = sampleLut(lut, a, lutTextureCoordinate(lut.size, x), 8).x;
    return lo + size * std::clamp(x - offset, 0.0, 1.0);
}

// The same as a shader evaluating the formulas in float does.
double evaluatedOriginal(const FocusContext& effects, int a, double displayed) {
    const CropBox& domain = effects.domain;
    const double lo = domain.min[a], size = domain.max[a] - domain.min[a];
    if (displayed <= lo || displayed >= lo + size) return displayed;
    const float x = static_cast<float>((displayed - lo) / size);
    return lo + size * double(inverseMap(effects.axes[a], x));
}

// A leap that stops at a boundary's `up` (or, the other way, at its `down`)
// must never reach a sample past the boundary's slack, whether the shader
// reads the LUT or evaluates the formulas: that sample could read a voxel
// of a block that shows something.
TEST(DisplayedBlockGridTest, NoDisplayedPointWithinABoundSamplesPastTheBoundary) {
    for (const GridCase& c : kSeparableMappings) {
        FocusContext ctx = context(c.kind);
        ctx.domain = c.domain;
        auto lut = buildEffectLut(ctx, 1024, c.format);
        ASSERT_TRUE(lut.ok());
        const auto grid = displayedBlockGrid(ctx, *lut, kVoxels, kBoundaryVoxels, kLeapSlackVoxels);
        ASSERT_TRUE(grid.has_value()) << c.name;
        for (int a = 0; a < 3; ++a) {
            ASSERT_EQ(grid->boundaries[a], kVoxels[a] / kBoundaryVoxels[a] + 1) << c.name;
            for (int k = 0; k < grid->boundaries[a]; ++k) {
                const double boundary = double(k * kBoundaryVoxels[a]) / kVoxels[a];
                const double slack = kLeapSlackVoxels / kVoxels[a];
                const glm::vec2 b = grid->bounds[a][static_cast<std::size_t>(k)];
                for (int i = 0; i <= 400; ++i) {
                    // Dense just inside each bound, where a violation would be.
                    const double t = double(i) / 400.0;
                    const double belowUp = double(b.x) - t * t * 0.05;
                    const double aboveDown = double(b.y) + t * t * 0.05;
                    ASSERT_LE(sampledOriginal(*lut, c.domain, a, belowUp), boundary + slack + 1e-9)
                        << c.name << ", axis " << a << ", boundary " << k << ", displayed " << belowUp;
                    ASSERT_GE(sampledOriginal(*lut, c.domain, a, aboveDown), boundary - slack - 1e-9)
                        << c.name << ", axis " << a << ", boundary " << k << ", displayed " << aboveDown;
                    ASSERT_LE(evaluatedOriginal(ctx, a, belowUp), boundary + slack + 1e-9)
                        << c.name << ", formulas, axis " << a << ", boundary " << k << ", displayed " << belowUp;
                    ASSERT_GE(evaluatedOriginal(ctx, a, aboveDown), boundary - slack - 1e-9)
                        << c.name << ", formulas, axis " << a << ", boundary " << k << ", displayed " << aboveDown;
                }
            }
        }
    }
}

// The point of the grid: in the magnified focus a block is displayed
// magnified, and the bound says so (within a LUT texel of the exact
// forward map), where the speed bound would shrink every leap.
TEST(DisplayedBlockGridTest, BoundsFollowTheForwardMapToWithinATexel) {
    const FocusContext ctx = context(MappingKind::Bifocal);
    auto lut = buildEffectLut(ctx, 1024);
    ASSERT_TRUE(lut.ok());
    const auto grid = displayedBlockGrid(ctx, *lut, kVoxels, kBoundaryVoxels, kLeapSlackVoxels);
    ASSERT_TRUE(grid.has_value());
    const double texel = 1.0 / 1023.0;
    for (int a = 0; a < 3; ++a) {
        double widestBlock = 0.0;
        for (int k = 0; k < grid->boundaries[a]; ++k) {
            const double boundary = double(k * kBoundaryVoxels[a]) / kVoxels[a];
            const double slack = kLeapSlackVoxels / kVoxels[a];
            const double exactUp = forwardMap(ctx.axes[a], std::min(boundary + slack, 1.0));
            const double exactDown = forwardMap(ctx.axes[a], std::max(boundary - slack, 0.0));
            const glm::vec2 b = grid->bounds[a][static_cast<std::size_t>(k)];
            if (boundary + slack < 1.0) {
                EXPECT_NEAR(b.x, exactUp, texel) << "axis " << a << ", boundary " << k;
            }
            if (boundary - slack > 0.0) {
                EXPECT_NEAR(b.y, exactDown, texel) << "axis " << a << ", boundary " << k;
            }
            if (k > 0) widestBlock = std::max(widestBlock, double(b.x - grid->bounds[a][k - 1].x));
        }
        const double block = double(kBoundaryVoxels[a]) / kVoxels[a];
        EXPECT_GT(widestBlock, 2.0 * block) << "axis " << a << ": the 2.5x focus is displayed magnified";
    }
}

TEST(DisplayedBlockGridTest, WithoutAMappingTheGridIsTheBlockGridPlusTheSlack) {
    FocusContext ctx = context(MappingKind::None);
    auto lut = buildEffectLut(ctx, 1024);
    ASSERT_TRUE(lut.ok());
    const auto grid = displayedBlockGrid(ctx, *lut, kVoxels, kBoundaryVoxels, kLeapSlackVoxels);
    ASSERT_TRUE(grid.has_value());
    for (int a = 0; a < 3; ++a) {
        for (int k = 0; k < grid->boundaries[a]; ++k) {
            const double boundary = double(k * kBoundaryVoxels[a]) / kVoxels[a];
            const double slack = kLeapSlackVoxels / kVoxels[a];
            const glm::vec2 b = grid->bounds[a][static_cast<std::size_t>(k)];
            // Less the larger margin: for a GPU's rounded filter weights (1/64
            // texel) or for the formulas' float evaluation (1/64 voxel).
            const double margin = std::max(1.0 / 1023.0 / 64.0, kFormulaMarginVoxels / kVoxels[a]) + 1e-7;
            EXPECT_LE(b.x, boundary + slack) << "axis " << a << ", boundary " << k;
            EXPECT_GE(b.x, boundary + slack - margin) << "axis " << a << ", boundary " << k;
            EXPECT_GE(b.y, boundary - slack) << "axis " << a << ", boundary " << k;
            EXPECT_LE(b.y, boundary - slack + margin) << "axis " << a << ", boundary " << k;
        }
    }
}

TEST(DisplayedBlockGridTest, TheVolumeLensBlendsTheAxesAndHasNoGrid) {
    const FocusContext ctx = context(MappingKind::VolumeLens);
    auto lut = buildEffectLut(ctx, 1024);
    ASSERT_TRUE(lut.ok());
    EXPECT_FALSE(displayedBlockGrid(ctx, *lut, kVoxels, kBoundaryVoxels, kLeapSlackVoxels).has_value());
}

}  // namespace
}  // namespace volfocus
