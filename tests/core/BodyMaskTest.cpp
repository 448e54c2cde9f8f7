#include "core/BodyMask.h"

#include "core/CtaPhantom.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>

namespace volfocus {
namespace {

constexpr double kThreshold = -500.0;

// Reproducible noise of about +-8 HU, so that no test relies on exact values.
std::int16_t noisy(double hu, std::size_t v) {
    const std::uint64_t h = (v + 1) * 0x9E3779B97F4A7C15ull;
    const double unit = static_cast<double>((h >> 40) & 0xFFFF) / 65535.0 - 0.5;
    return static_cast<std::int16_t>(std::lround(hu + 16.0 * unit));
}

// A volume whose voxel at LPS point p (mm, voxel 0 at the origin) is hu(p).
Volume volumeOf(glm::ivec3 n, glm::dvec3 spacing, const std::function<double(glm::dvec3)>& hu) {
    std::vector<std::int16_t> voxels(static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) *
                                     static_cast<std::size_t>(n.z));
    std::size_t v = 0;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i, ++v) voxels[v] = noisy(hu(glm::dvec3(i, j, k) * spacing), v);
    auto volume = Volume::create(makeAxisAlignedGeometry(n, spacing), std::move(voxels));
    EXPECT_TRUE(volume.ok());
    return std::move(*volume);
}

BodyMask maskOf(const Volume& volume, const BodyMaskParams& params = {}) {
    auto mask = computeBodyMask(volume, params);
    EXPECT_TRUE(mask.ok()) << mask.error().message;
    return mask.ok() ? std::move(*mask) : BodyMask{};
}

// Every voxel for which `wanted` holds is inside (or, with `inside` false,
// hidden); the count of those that are not.
std::int64_t voxelsNot(const BodyMask& mask, const Volume& volume, bool inside,
                       const std::function<bool(glm::ivec3, std::int16_t)>& wanted) {
    std::int64_t wrong = 0;
    const glm::ivec3 n = volume.dimensions();
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i)
                if (wanted({i, j, k}, volume.at(i, j, k)) && mask.insideVoxel({i, j, k}) != inside) ++wrong;
    return wrong;
}

std::int64_t hiddenVoxels(const BodyMask& mask, const Volume& volume) {
    return voxelsNot(mask, volume, true, [](glm::ivec3, std::int16_t) { return true; });
}

struct PhantomCase {
    const char* name;
    CtaPhantomSize size;
};

const PhantomCase kPhantoms[] = {{"tiny", CtaPhantomSize::Tiny}, {"small", CtaPhantomSize::Small}};

TEST(BodyMaskTest, KeepsEveryVoxelOfThePhantomHeadsAndHidesOnlyAir) {
    for (const PhantomCase& c : kPhantoms) {
        SCOPED_TRACE(c.name);
        auto phantom = makeCtaPhantom(ctaPhantomParams(c.size));
        ASSERT_TRUE(phantom.ok()) << phantom.error().message;
        const Volume& v = phantom->volume;
        const BodyMask mask = maskOf(v);
        EXPECT_TRUE(mask.bodyFound);
        // The phantom's air never reaches -500 HU: every such voxel is the head.
        EXPECT_EQ(voxelsNot(mask, v, true, [](glm::ivec3, std::int16_t hu) { return hu >= kThreshold; }), 0);
        EXPECT_GT(mask.outsideVoxels, 0);
        EXPECT_EQ(mask.outsideVoxels, hiddenVoxels(mask, v));
        // The head (74 x 92 mm half axes about (0, 5) mm) spans the volume's
        // height and most of its width and depth.
        const glm::dvec3 lo = glm::dvec3(mask.boundsMin) * v.spacingMm() - 115.0;
        const glm::dvec3 hi = glm::dvec3(mask.boundsMax + 1) * v.spacingMm() - 115.0;
        const double cell = glm::length(glm::dvec3(mask.cellVoxels) * v.spacingMm());
        EXPECT_NEAR(lo.x, -74.0, cell);
        EXPECT_NEAR(hi.x, 74.0, cell);
        EXPECT_NEAR(lo.y, 5.0 - 92.0, cell);
        EXPECT_NEAR(hi.y, 5.0 + 92.0, cell);
        EXPECT_EQ(mask.boundsMin.z, 0);
        EXPECT_EQ(mask.boundsMax.z, v.dimensions().z - 1);
    }
}

// The small phantom lying on its back (posterior is +y, down) on a table:
// the volume grows 50 mm posteriorly; a cushion of -100 HU, 120 mm wide,
// fills the 30 mm between the back of the head (y = 97 mm) and a 10 mm
// table of 300 HU, and the head sinks 1.5 mm into it. Optionally an ear: a
// 3 mm sheet of skin standing 21 mm off the side of the head.
struct OnTheTable {
    Volume volume;
    glm::dvec3 spacing;
    std::function<bool(glm::dvec3)> original;  // inside the phantom's own box
    std::function<bool(glm::dvec3)> cushion;
    std::function<bool(glm::dvec3)> table;
    std::function<bool(glm::dvec3)> ear;
};

constexpr double kHeadBackY = 97.0;
constexpr double kTableTopY = kHeadBackY + 30.0;

OnTheTable phantomOnTheTable(bool withEar) {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Small));
    EXPECT_TRUE(phantom.ok());
    const Volume& head = phantom->volume;
    OnTheTable t{head, head.spacingMm(), {}, {}, {}, {}};
    const glm::ivec3 n0 = head.dimensions();
    const glm::dvec3 s = t.spacing;
    const glm::dvec3 origin(-115.0 + 0.5 * s.x, -115.0 + 0.5 * s.y, -40.0 + 0.5 * s.z);
    const glm::ivec3 n(n0.x, n0.y + static_cast<int>(std::lround(50.0 / s.y)), n0.z);
    t.original = [=](glm::dvec3 p) { return p.y < 115.0; };
    t.cushion = [=](glm::dvec3 p) { return std::abs(p.x) <= 60.0 && p.y >= kHeadBackY - 1.5 && p.y < kTableTopY; };
    t.table = [=](glm::dvec3 p) { return p.y >= kTableTopY && p.y < kTableTopY + 10.0; };
    t.ear = [=](glm::dvec3 p) {
        return withEar && p.x >= 60.0 && p.x <= 95.0 && p.y >= 3.0 && p.y <= 6.0 && p.z >= 0.0 && p.z <= 40.0;
    };
    std::vector<std::int16_t> voxels(static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) *
                                     static_cast<std::size_t>(n.z));
    std::size_t v = 0;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i, ++v) {
                const glm::dvec3 p = origin + glm::dvec3(i, j, k) * s;
                double hu = j < n0.y ? head.at(i, j, k) : -1000.0;
                if (hu < kThreshold) {
                    if (t.cushion(p)) hu = -100.0;
                    if (t.table(p)) hu = 300.0;
                    if (t.ear(p)) hu = 40.0;
                }
                voxels[v] = j < n0.y && hu == head.at(i, j, k) ? static_cast<std::int16_t>(hu) : noisy(hu, v);
            }
    VolumeGeometry g = makeAxisAlignedGeometry(n, s, origin);
    auto volume = Volume::create(g, std::move(voxels));
    EXPECT_TRUE(volume.ok());
    t.volume = std::move(*volume);
    return t;
}

glm::dvec3 lpsOf(const Volume& v, glm::ivec3 i) {
    return glm::dvec3(v.geometry().voxelToLps * glm::dvec4(glm::dvec3(i), 1.0));
}

TEST(BodyMaskTest, HidesATableAndAHeadHolderThatTouchesTheHeadButKeepsTheHead) {
    const OnTheTable t = phantomOnTheTable(false);
    const Volume& v = t.volume;
    const BodyMaskParams params;
    const BodyMask mask = maskOf(v, params);
    ASSERT_TRUE(mask.bodyFound);
    const auto at = [&](glm::ivec3 i) { return lpsOf(v, i); };
    EXPECT_EQ(voxelsNot(mask, v, true,
                        [&](glm::ivec3 i, std::int16_t hu) {
                            const glm::dvec3 p = at(i);
                            return hu >= kThreshold && t.original(p) && !t.cushion(p) && !t.table(p);
                        }),
              0);
    EXPECT_EQ(voxelsNot(mask, v, false, [&](glm::ivec3 i, std::int16_t) { return t.table(at(i)); }), 0);
    // The cushion is hidden but for a band where the head rests on it: what
    // the head's core claims at the contact and the margin around that.
    const double cell = glm::length(glm::dvec3(mask.cellVoxels) * v.spacingMm());
    const double band = params.separationMm + params.marginMm + 2.0 * cell;
    EXPECT_EQ(voxelsNot(mask, v, false,
                        [&](glm::ivec3 i, std::int16_t) {
                            const glm::dvec3 p = at(i);
                            return t.cushion(p) && p.y > kHeadBackY - 1.5 + band;
                        }),
              0);
    std::int64_t cushion = 0;
    const std::int64_t shown = voxelsNot(mask, v, false, [&](glm::ivec3 i, std::int16_t) {
        const bool in = t.cushion(at(i));
        cushion += in;
        return in;
    });
    EXPECT_LT(static_cast<double>(shown), 0.1 * static_cast<double>(cushion)) << shown << " of " << cushion;
    // The body's box is the head's, not the table's.
    EXPECT_LT(at(mask.boundsMax).y, kHeadBackY + band);
}

TEST(BodyMaskTest, KeepsAThinEarThatTheErosionTakesAway) {
    const OnTheTable t = phantomOnTheTable(true);
    const Volume& v = t.volume;
    const BodyMask mask = maskOf(v);
    EXPECT_EQ(
        voxelsNot(mask, v, true, [&](glm::ivec3 i, std::int16_t hu) { return hu >= kThreshold && t.ear(lpsOf(v, i)); }),
        0);
    EXPECT_EQ(voxelsNot(mask, v, false, [&](glm::ivec3 i, std::int16_t) { return t.table(lpsOf(v, i)); }), 0);
}

// A block of tissue, 120 mm on a side in a 160 mm cube of air, with air
// where step 5 fills it (a cavity, and a tunnel through the block along each
// axis: enclosed in the slices across it) and where it does not (a groove on
// one face, running the block's length: open in every slice).
bool inBlock(glm::dvec3 p) {
    return glm::all(glm::greaterThanEqual(p, glm::dvec3(20.0))) && glm::all(glm::lessThan(p, glm::dvec3(140.0)));
}
bool cavity(glm::dvec3 p) { return glm::length(p - glm::dvec3(80.0)) < 12.0; }
bool tunnelAlongX(glm::dvec3 p) { return glm::length(glm::dvec2(p.y - 110.0, p.z - 50.0)) < 5.0; }
bool tunnelAlongY(glm::dvec3 p) { return glm::length(glm::dvec2(p.x - 110.0, p.z - 110.0)) < 5.0; }
bool tunnelAlongZ(glm::dvec3 p) { return glm::length(glm::dvec2(p.x - 50.0, p.y - 50.0)) < 5.0; }
bool groove(glm::dvec3 p) { return p.x >= 116.0 && p.z >= 60.0 && p.z < 86.0; }

struct HolePoint {
    const char* name;
    glm::dvec3 mm;
    bool inside;
};

const HolePoint kHolePoints[] = {
    {"the block's tissue", {30.0, 30.0, 30.0}, true},
    {"the enclosed cavity's centre", {80.0, 80.0, 80.0}, true},
    {"the tunnel along x, mid-block", {80.0, 110.0, 50.0}, true},
    {"the tunnel along y, mid-block", {110.0, 80.0, 110.0}, true},
    {"the tunnel along z, mid-block", {50.0, 50.0, 80.0}, true},
    {"the open groove's middle", {130.0, 80.0, 73.0}, false},
    {"the air beyond the block", {150.0, 150.0, 150.0}, false},
};

TEST(BodyMaskTest, CavitiesAndTunnelsAreFilledButAGrooveOpenInEverySliceIsNot) {
    const Volume v = volumeOf({80, 80, 80}, {2.0, 2.0, 2.0}, [](glm::dvec3 p) {
        const bool air = !inBlock(p) || cavity(p) || tunnelAlongX(p) || tunnelAlongY(p) || tunnelAlongZ(p) || groove(p);
        return air ? -1000.0 : 40.0;
    });
    for (const int threads : {1, 3}) {
        BodyMaskParams params;
        params.threads = threads;
        const BodyMask mask = maskOf(v, params);
        ASSERT_TRUE(mask.bodyFound);
        for (const HolePoint& point : kHolePoints) {
            SCOPED_TRACE(point.name);
            const glm::ivec3 voxel(point.mm / 2.0);
            EXPECT_EQ(mask.insideVoxel(voxel), point.inside) << "threads " << threads;
        }
    }
}

// A scan with nothing outside the body: a crop inside the patient.
struct NothingOutsideCase {
    const char* name;
    std::function<double(glm::dvec3)> hu;
};

const NothingOutsideCase kCrops[] = {
    {"soft tissue only", [](glm::dvec3) { return 40.0; }},
    {"tissue and a bone plate", [](glm::dvec3 p) { return std::abs(p.x - 18.0) < 3.0 ? 1500.0 : 35.0; }},
    {"an air-filled sinus inside",
     [](glm::dvec3 p) { return glm::length(p - glm::dvec3(18, 15, 20)) < 8.0 ? -950.0 : 40.0; }},
    {"fat at -100 HU beside muscle", [](glm::dvec3 p) { return p.x < 10.0 ? -100.0 : 40.0; }},
};

TEST(BodyMaskTest, AScanWithNothingOutsideTheBodyHidesNothing) {
    for (const NothingOutsideCase& c : kCrops) {
        SCOPED_TRACE(c.name);
        const Volume v = volumeOf({60, 50, 40}, {0.6, 0.6, 1.0}, c.hu);
        const BodyMask mask = maskOf(v);
        EXPECT_TRUE(mask.bodyFound);
        EXPECT_EQ(mask.outsideVoxels, 0);
        EXPECT_EQ(hiddenVoxels(mask, v), 0);
        EXPECT_EQ(mask.boundsMin, glm::ivec3(0));
        EXPECT_EQ(mask.boundsMax, v.dimensions() - 1);
    }
}

TEST(BodyMaskTest, WorksInMillimetresOnAnisotropicVoxels) {
    // 0.5 x 0.5 x 3 mm voxels: a head-sized sphere, a table 20 mm below it.
    const glm::dvec3 spacing{0.5, 0.5, 3.0};
    const glm::dvec3 centre{60.0, 55.0, 60.0};
    const auto head = [&](glm::dvec3 p) { return glm::length(p - centre) < 45.0; };
    const auto table = [&](glm::dvec3 p) { return p.y >= centre.y + 65.0 && p.y < centre.y + 73.0; };
    const Volume v = volumeOf({240, 260, 40}, spacing, [&](glm::dvec3 p) {
        return head(p) ? 40.0 : table(p) ? 500.0 : -1000.0;
    });
    const BodyMaskParams params;
    const BodyMask mask = maskOf(v, params);
    EXPECT_EQ(mask.cellVoxels, glm::ivec3(4, 4, 1));
    EXPECT_EQ(voxelsNot(mask, v, true, [&](glm::ivec3 i, std::int16_t) { return head(glm::dvec3(i) * spacing); }), 0);
    EXPECT_EQ(voxelsNot(mask, v, false, [&](glm::ivec3 i, std::int16_t) { return table(glm::dvec3(i) * spacing); }), 0);
    // The margin is in millimetres along every axis, to within a cell.
    const double cell = glm::length(glm::dvec3(mask.cellVoxels) * spacing);
    for (const glm::dvec3 direction : {glm::dvec3(1, 0, 0), glm::dvec3(0, -1, 0), glm::dvec3(0, 0, 1)}) {
        SCOPED_TRACE(testing::PrintToString(direction.x + 2 * direction.y + 3 * direction.z));
        const auto voxelAt = [&](double mm) { return glm::ivec3(glm::round((centre + direction * mm) / spacing)); };
        EXPECT_TRUE(mask.insideVoxel(voxelAt(45.0 + params.marginMm - cell)));
        EXPECT_FALSE(mask.insideVoxel(voxelAt(45.0 + params.marginMm + 2.0 * cell)));
    }
}

TEST(BodyMaskTest, AnAllAirVolumeFindsNoBodyAndHidesNothing) {
    const Volume v = volumeOf({32, 30, 10}, {1.0, 1.0, 2.0}, [](glm::dvec3) { return -1000.0; });
    const BodyMask mask = maskOf(v);
    EXPECT_FALSE(mask.bodyFound);
    EXPECT_EQ(mask.outsideVoxels, 0);
    EXPECT_EQ(hiddenVoxels(mask, v), 0);
    EXPECT_EQ(mask.boundsMin, glm::ivec3(0));
    EXPECT_EQ(mask.boundsMax, v.dimensions() - 1);
}

TEST(BodyMaskTest, SpecksAndOneVoxelVolumesFindNoBody) {
    // Noise and a 2 mm bead are thinner than the erosion: no core, no body.
    const Volume bead = volumeOf({40, 40, 40}, {0.5, 0.5, 0.5}, [](glm::dvec3 p) {
        return glm::length(p - glm::dvec3(10.0)) < 1.0 ? 200.0 : -1000.0;
    });
    EXPECT_FALSE(maskOf(bead).bodyFound);
    EXPECT_EQ(maskOf(bead).outsideVoxels, 0);
    const Volume one = volumeOf({1, 1, 1}, {1.0, 1.0, 1.0}, [](glm::dvec3) { return 40.0; });
    const BodyMask mask = maskOf(one);
    EXPECT_TRUE(mask.insideVoxel({0, 0, 0}));
    EXPECT_EQ(mask.outsideVoxels, 0);
}

TEST(BodyMaskTest, VoxelMaskMatchesTheCells) {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(phantom.ok());
    const BodyMask mask = maskOf(phantom->volume);
    const std::vector<std::uint8_t> voxels = voxelMask(mask);
    ASSERT_EQ(voxels.size(), phantom->volume.voxels().size());
    std::int64_t hidden = 0;
    const glm::ivec3 n = mask.dimensions;
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                const std::uint8_t in = voxels[phantom->volume.index(i, j, k)];
                ASSERT_EQ(in != 0, mask.insideVoxel({i, j, k}));
                hidden += !in;
            }
    EXPECT_EQ(hidden, mask.outsideVoxels);
}

struct BadParamsCase {
    const char* name;
    BodyMaskParams params;
    const char* mentions;
};

BodyMaskParams with(double BodyMaskParams::*field, double value) {
    BodyMaskParams p;
    p.*field = value;
    return p;
}

TEST(BodyMaskTest, BadParametersAreRefusedWithTheirValue) {
    const BadParamsCase cases[] = {
        {"a threshold that is not a number", with(&BodyMaskParams::thresholdHu, std::nan("")), "nan HU"},
        {"a negative margin", with(&BodyMaskParams::marginMm, -1.0), "margin is -1 mm"},
        {"an infinite reclaim distance", with(&BodyMaskParams::reclaimMm, std::numeric_limits<double>::infinity()),
         "reclaim distance is inf"},
        {"cells of no size", with(&BodyMaskParams::cellMm, 0.0), "cell size is 0 mm"},
    };
    const Volume v = volumeOf({4, 4, 4}, {1.0, 1.0, 1.0}, [](glm::dvec3) { return 40.0; });
    for (const BadParamsCase& c : cases) {
        SCOPED_TRACE(c.name);
        auto mask = computeBodyMask(v, c.params);
        ASSERT_FALSE(mask.ok());
        EXPECT_NE(mask.error().message.find(c.mentions), std::string::npos) << mask.error().message;
    }
}

}  // namespace
}  // namespace volfocus
