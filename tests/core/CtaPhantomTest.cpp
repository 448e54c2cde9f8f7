#include "core/CtaPhantom.h"

#include "core/BodyMask.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <queue>
#include <vector>

namespace volfocus {
namespace {

const CtaPhantom& smallPhantom() {
    static const CtaPhantom phantom = [] {
        auto made = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Small));
        EXPECT_TRUE(made.ok()) << made.error().message;
        return std::move(made).value();
    }();
    return phantom;
}

glm::ivec3 voxelAtLps(const Volume& volume, glm::dvec3 lps) {
    const glm::dvec3 origin(volume.geometry().voxelToLps[3]);
    return glm::ivec3(glm::round((lps - origin) / volume.spacingMm()));
}

// Mean over the 3x3x3 voxels around a point: tissue values without the noise.
double meanAround(const Volume& volume, glm::ivec3 c) {
    double sum = 0.0;
    for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) sum += volume.at(c.x + di, c.y + dj, c.z + dk);
    return sum / 27.0;
}

// The brightest of those voxels: the lumen of a vessel thinner than them.
double peakAround(const Volume& volume, glm::ivec3 c) {
    double peak = -2000.0;
    for (int dk = -1; dk <= 1; ++dk)
        for (int dj = -1; dj <= 1; ++dj)
            for (int di = -1; di <= 1; ++di) peak = std::max<double>(peak, volume.at(c.x + di, c.y + dj, c.z + dk));
    return peak;
}

TEST(CtaPhantomTest, PresetsHaveTheDocumentedSizesAndAnisotropicSpacing) {
    struct Row {
        CtaPhantomSize size;
        const char* name;
        glm::ivec3 dimensions;
    };
    const Row rows[] = {
        {CtaPhantomSize::Tiny, "tiny", {64, 64, 48}},
        {CtaPhantomSize::Small, "small", {128, 128, 96}},
        {CtaPhantomSize::Full, "full", {512, 512, 183}},
        {CtaPhantomSize::Noisy, "noisy", {512, 512, 183}},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.name);
        const CtaPhantomParams p = ctaPhantomParams(row.size);
        EXPECT_EQ(p.dimensions, row.dimensions);
        const glm::dvec3 spacing = p.extentMm / glm::dvec3(p.dimensions);
        EXPECT_DOUBLE_EQ(spacing.x, spacing.y);
        EXPECT_NE(spacing.x, spacing.z);
        auto parsed = parseCtaPhantomSize(row.name);
        ASSERT_TRUE(parsed.ok());
        EXPECT_EQ(parsed.value(), row.size);
    }
    EXPECT_FALSE(ctaPhantomParams(CtaPhantomSize::Full).onCouch);
    EXPECT_TRUE(ctaPhantomParams(CtaPhantomSize::Noisy).onCouch);
    EXPECT_GE(ctaPhantomParams(CtaPhantomSize::Noisy).noiseHu, 30.0);
    auto bad = parseCtaPhantomSize("huge");
    ASSERT_FALSE(bad.ok());
    EXPECT_NE(bad.error().message.find("'huge'"), std::string::npos);
}

TEST(CtaPhantomTest, GeometryIsAxisAlignedLpsWithTheRequestedSpacing) {
    const Volume& v = smallPhantom().volume;
    EXPECT_EQ(v.dimensions(), glm::ivec3(128, 128, 96));
    EXPECT_NEAR(v.spacingMm().x, 230.0 / 128.0, 1e-12);
    EXPECT_NEAR(v.spacingMm().z, 128.0 / 96.0, 1e-12);
    EXPECT_TRUE(validateGeometry(v.geometry()).ok());
    // i runs to the patient's left: the matrix's first column is +x of LPS.
    EXPECT_GT(v.geometry().voxelToLps[0][0], 0.0);
    EXPECT_GT(v.geometry().voxelToLps[1][1], 0.0);
    EXPECT_GT(v.geometry().voxelToLps[2][2], 0.0);
}

TEST(CtaPhantomTest, IsDeterministicAndTheSeedOnlyChangesTheNoise) {
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Tiny);
    auto a = makeCtaPhantom(p);
    auto b = makeCtaPhantom(p);
    ASSERT_TRUE(a.ok() && b.ok());
    EXPECT_TRUE(std::ranges::equal(a->volume.voxels(), b->volume.voxels()));

    p.seed = 2;
    auto c = makeCtaPhantom(p);
    ASSERT_TRUE(c.ok());
    double sumSq = 0.0;
    std::size_t differing = 0;
    const auto va = a->volume.voxels();
    const auto vc = c->volume.voxels();
    for (std::size_t i = 0; i < va.size(); ++i) {
        const double d = va[i] - vc[i];
        sumSq += d * d;
        differing += d != 0.0 ? 1u : 0u;
    }
    EXPECT_GT(differing, va.size() / 2);
    // Two independent noise fields of 8 HU differ by 8 * sqrt(2) HU RMS
    // (less where the CT range clamps the air).
    const double rms = std::sqrt(sumSq / static_cast<double>(va.size()));
    EXPECT_GT(rms, 9.0);
    EXPECT_LT(rms, 12.5);

    p.noiseHu = 0.0;
    auto quiet = makeCtaPhantom(p);
    ASSERT_TRUE(quiet.ok());
    EXPECT_EQ(quiet->volume.at(0, 0, 0), -1000);
}

// FNV-1a over the voxels' bytes, for comparing whole phantoms with values
// kept from before.
std::uint64_t voxelHash(const Volume& volume) {
    std::uint64_t h = 14695981039346656037ull;
    for (const std::int16_t v : volume.voxels()) {
        const auto u = static_cast<std::uint16_t>(v);
        for (int byte = 0; byte < 2; ++byte) {
            h ^= (u >> (8 * byte)) & 0xFFu;
            h *= 1099511628211ull;
        }
    }
    return h;
}

TEST(CtaPhantomTest, CleanPhantomsAreTheSameAsBeforeTheCouch) {
    // Hashes of the phantoms made before onCouch existed: the benchmarks'
    // and tests' numbers stay comparable across that change.
    auto tiny = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Tiny));
    ASSERT_TRUE(tiny.ok());
    EXPECT_EQ(voxelHash(tiny->volume), 0x0db9c3e18e851fcdull);
    EXPECT_EQ(voxelHash(smallPhantom().volume), 0x3ed3cc00b277ec6full);
    CtaPhantomParams strip = ctaPhantomParams(CtaPhantomSize::Full);
    strip.dimensions.y = 16;
    strip.noiseHu = 0.0;
    auto full = makeCtaPhantom(strip);
    ASSERT_TRUE(full.ok());
    EXPECT_EQ(voxelHash(full->volume), 0x4b72f3bb159dceacull);
}

TEST(CtaPhantomTest, OnTheCouchTheHeadLiesInAHolderOnACarbonFibreCouch) {
    // The noisy phantom's 0.45 mm pixels along y, a voxel centre on the
    // midline and at z = 10 mm, without noise: the 2.5 mm shell and the 2 mm
    // skins are resolved, and their partial-volume edges are thin.
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Noisy);
    p.dimensions.x = 15;
    p.dimensions.z = 32;
    p.noiseHu = 0.0;
    auto made = makeCtaPhantom(p);
    ASSERT_TRUE(made.ok()) << made.error().message;
    const Volume& v = made->volume;
    // Posterior (+y: the patient is supine) of the back of the head, which is
    // at y = 97 mm here.
    const auto huAt = [&](double y) {
        const glm::ivec3 c = voxelAtLps(v, {0.0, y, 10.0});
        return static_cast<double>(v.at(c.x, c.y, c.z));
    };
    const auto peakIn = [&](double from, double to) {
        std::pair<double, double> best{-2000.0, 0.0};  // HU, y
        for (double y = from; y <= to; y += 0.05) best = std::max(best, std::pair{huAt(y), y});
        return best;
    };
    EXPECT_NEAR(huAt(101.5), CtaPhantomHu::holderFoam, 1.0) << "the holder's foam pad";
    const auto [shellHu, shellY] = peakIn(104.0, 110.0);
    EXPECT_NEAR(shellHu, CtaPhantomHu::holderShell, 5.0) << "the holder's shell";
    EXPECT_GT(shellY, 106.0);
    EXPECT_LT(shellY, 108.5);
    EXPECT_EQ(huAt(109.25), CtaPhantomHu::air) << "between the holder and the couch";
    const auto [couchHu, couchY] = peakIn(109.5, 113.0);
    EXPECT_NEAR(couchHu, CtaPhantomHu::couchSkin, 5.0) << "the couch's top skin";
    EXPECT_GT(couchY, 110.0);
    EXPECT_LT(couchY, 112.0);
    EXPECT_NEAR(huAt(114.5), CtaPhantomHu::couchCore, 1.0) << "the couch's foam core";
}

TEST(CtaPhantomTest, TheBodyMaskHidesTheCouchAndTheHolderAndKeepsTheNeck) {
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Noisy);
    p.dimensions = {128, 128, 96};
    auto made = makeCtaPhantom(p);
    ASSERT_TRUE(made.ok()) << made.error().message;
    const Volume& v = made->volume;
    auto mask = computeBodyMask(v);
    ASSERT_TRUE(mask.ok()) << mask.error().message;
    ASSERT_TRUE(mask->bodyFound);
    struct Row {
        const char* what;
        glm::dvec3 lps;
        bool inside;
        double minHu = -2000.0;  // of the 3 x 3 x 3 mean: 35 HU noise / sqrt(27) = 7 HU
        double maxHu = 4000.0;
    };
    const Row rows[] = {
        {"the holder's shell behind the head", {0.0, 107.25, 10.0}, false},
        {"the holder's shell behind the nape", {0.0, 104.25, -30.0}, false},
        {"the couch's top skin at the side", {-100.0, 96.7, 60.0}, false},
        {"the couch's core at the side", {-100.0, 105.0, 60.0}, false, -930.0, -870.0},
        {"the couch's core beside the neck", {80.0, 108.0, -30.0}, false, -930.0, -870.0},
        // Within the mask's margin of the skin, where it is transparent.
        {"the holder's foam behind the head", {0.0, 99.7, 10.0}, true, -780.0, -720.0},
        {"brain", {-30.0, 20.0, 40.0}, true, 15.0, 55.0},
        {"the nape behind the skull at the inferior edge", {0.0, 85.0, -37.0}, true, 15.0, 65.0},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        const glm::ivec3 c = voxelAtLps(v, row.lps);
        const double hu = meanAround(v, c);
        EXPECT_GE(hu, row.minHu);
        EXPECT_LE(hu, row.maxHu);
        EXPECT_EQ(mask->insideVoxel(c), row.inside);
    }
}

TEST(CtaPhantomTest, NoiseInTheBrainHasTheRequestedDeviation) {
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Noisy);
    p.dimensions = {128, 128, 96};
    auto made = makeCtaPhantom(p);
    ASSERT_TRUE(made.ok()) << made.error().message;
    const Volume& v = made->volume;
    // Uniform white matter, away from vessels and bone: 17 x 17 x 13 voxels.
    const glm::ivec3 c = voxelAtLps(v, {-30.0, 20.0, 40.0});
    double sum = 0.0, sumSq = 0.0, n = 0.0;
    for (int k = c.z - 6; k <= c.z + 6; ++k)
        for (int j = c.y - 8; j <= c.y + 8; ++j)
            for (int i = c.x - 8; i <= c.x + 8; ++i) {
                const double hu = v.at(i, j, k);
                sum += hu;
                sumSq += hu * hu;
                n += 1.0;
            }
    const double mean = sum / n;
    const double deviation = std::sqrt(sumSq / n - mean * mean);
    EXPECT_NEAR(mean, CtaPhantomHu::brain, 3.0);
    EXPECT_NEAR(deviation, p.noiseHu, 0.1 * p.noiseHu);
}

TEST(CtaPhantomTest, TissuesHaveTheirCtValues) {
    const Volume& v = smallPhantom().volume;
    struct Row {
        const char* tissue;
        glm::dvec3 lps;
        double minHu;
        double maxHu;
    };
    const Row rows[] = {
        {"air in front of the face", {0.0, -105.0, 40.0}, -1010.0, -990.0},
        {"white matter above the circle of Willis", {-30.0, 20.0, 40.0}, 30.0, 40.0},
        {"brain of the posterior fossa", {20.0, 60.0, -30.0}, 30.0, 40.0},
        {"skull base", {-40.0, -30.0, -20.0}, 1200.0, 1400.0},
        {"sphenoid sinus", {0.0, -12.0, -32.0}, -910.0, -890.0},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.tissue);
        const double hu = meanAround(v, voxelAtLps(v, row.lps));
        EXPECT_GE(hu, row.minHu);
        EXPECT_LE(hu, row.maxHu);
    }
    const Row arteries[] = {
        {"basilar", {0.0, 15.5, -13.0}, 350.0, 450.0},
        {"left internal carotid below the skull base", {20.5, 2.5, -35.0}, 350.0, 470.0},
        {"right middle cerebral", {-30.0, -6.5, 2.0}, 300.0, 440.0},
    };
    for (const Row& row : arteries) {
        SCOPED_TRACE(row.tissue);
        const double hu = peakAround(v, voxelAtLps(v, row.lps));
        EXPECT_GE(hu, row.minHu);
        EXPECT_LE(hu, row.maxHu);
    }
}

TEST(CtaPhantomTest, SkullHasCorticalTablesAndDiploeAtFullResolution) {
    // The full phantom's 0.45 mm sampling along x only, so the 2 mm tables
    // are resolved without generating 48 million voxels.
    CtaPhantomParams p = ctaPhantomParams(CtaPhantomSize::Full);
    p.dimensions.y = 16;
    p.dimensions.z = 16;
    p.noiseHu = 0.0;
    auto full = makeCtaPhantom(p);
    ASSERT_TRUE(full.ok()) << full.error().message;
    const Volume& v = full->volume;
    // Along +x from the head's centre at the height of the circle of Willis.
    const glm::ivec3 start = voxelAtLps(v, {0.0, 5.0, 10.0});
    std::vector<double> profile;
    double peak = -2000.0;
    for (int i = start.x; i < v.dimensions().x; ++i) {
        profile.push_back(v.at(i, start.y, start.z));
        peak = std::max(peak, profile.back());
    }
    EXPECT_GE(peak, 1700.0);
    // Walking outwards: brain, inner table (> 1500), diploe (< 1000), outer
    // table (> 1500), scalp, air.
    int phase = 0;
    for (double hu : profile) {
        if (phase == 0 && hu > 1500.0) phase = 1;
        if (phase == 1 && hu < 1000.0) phase = 2;
        if (phase == 2 && hu > 1500.0) phase = 3;
        if (phase == 3 && hu < 100.0) phase = 4;
        if (phase == 4 && hu < -990.0) phase = 5;
    }
    EXPECT_EQ(phase, 5);
    EXPECT_GE(v.huRange().max, 1700);
    EXPECT_EQ(v.huRange().min, -1000);
}

TEST(CtaPhantomTest, AneurysmIsContrastFilledAndFiveMillimetresAcross) {
    const CtaPhantom& phantom = smallPhantom();
    const Volume& v = phantom.volume;
    EXPECT_GE(2.0 * phantom.aneurysmRadiusMm, 4.0);
    EXPECT_LE(2.0 * phantom.aneurysmRadiusMm, 6.0);
    const glm::dvec3 fromVoxel = glm::dvec3(v.geometry().voxelToLps * glm::dvec4(phantom.aneurysmCentreVoxel, 1.0));
    EXPECT_NEAR(glm::length(fromVoxel - phantom.aneurysmCentreLps), 0.0, 1e-9);

    const glm::ivec3 c(glm::round(phantom.aneurysmCentreVoxel));
    const double centreHu = v.at(c.x, c.y, c.z);
    EXPECT_GE(centreHu, 300.0);
    EXPECT_LE(centreHu, 450.0);
    // 2 mm beyond the dome, away from the parent artery, is brain.
    const glm::dvec3 outward = glm::normalize(glm::dvec3(0.45, -0.6, 0.45));
    const glm::dvec3 beyond = phantom.aneurysmCentreLps + (phantom.aneurysmRadiusMm + 2.0) * outward;
    EXPECT_LT(v.at(voxelAtLps(v, beyond).x, voxelAtLps(v, beyond).y, voxelAtLps(v, beyond).z), 120);
}

// The neck's corners lie on the dome's outline in its axial plane, the
// neck faces the parent artery (contrast beyond it) and is narrower than the
// dome, as a saccular aneurysm's is.
TEST(CtaPhantomTest, AneurysmNeckFacesItsParentArteryInTheAxialSlice) {
    const CtaPhantom& phantom = smallPhantom();
    const Volume& v = phantom.volume;
    const glm::dvec3 c = phantom.aneurysmCentreLps;
    for (const glm::dvec3& corner : phantom.aneurysmNeckLps) {
        EXPECT_NEAR(glm::distance(corner, c), phantom.aneurysmRadiusMm, 1e-9);
        EXPECT_NEAR(corner.z, c.z, 1e-12);
    }
    const auto& [a, b] = phantom.aneurysmNeckLps;
    const double neckMm = glm::distance(a, b);
    EXPECT_GT(neckMm, 2.0);
    EXPECT_LT(neckMm, 2.0 * phantom.aneurysmRadiusMm - 1.0);
    const glm::dvec3 towardNeck = glm::normalize(0.5 * (a + b) - c);
    auto huAt = [&](glm::dvec3 lps) {
        const glm::ivec3 i = voxelAtLps(v, lps);
        return v.at(i.x, i.y, i.z);
    };
    EXPECT_GT(huAt(c + (phantom.aneurysmRadiusMm + 0.8) * towardNeck), 300) << "the parent artery beyond the neck";
    EXPECT_LT(huAt(c - (phantom.aneurysmRadiusMm + 0.8) * towardNeck), 120) << "brain beyond the dome";
}

TEST(CtaPhantomTest, AneurysmLiesWithinAFewMillimetresOfBone) {
    const CtaPhantom& phantom = smallPhantom();
    const Volume& v = phantom.volume;
    const glm::dvec3 s = v.spacingMm();
    const glm::ivec3 c(glm::round(phantom.aneurysmCentreVoxel));
    double nearestBoneMm = 1e9;
    for (int k = c.z - 8; k <= c.z + 8; ++k)
        for (int j = c.y - 8; j <= c.y + 8; ++j)
            for (int i = c.x - 8; i <= c.x + 8; ++i)
                if (v.at(i, j, k) > 800) {
                    const glm::dvec3 d = glm::dvec3(glm::ivec3(i, j, k) - c) * s;
                    nearestBoneMm = std::min(nearestBoneMm, glm::length(d));
                }
    // Bone within 7 mm of the centre: the dome (2.5 mm) is at most a few
    // millimetres from it, the paraclinoid situation.
    EXPECT_LE(nearestBoneMm, 7.0);
    EXPECT_GE(nearestBoneMm, phantom.aneurysmRadiusMm);
}

// Flood fill through contrast (> 150 HU but below bone): the aneurysm is
// part of one connected arterial tree that reaches both carotids, the
// basilar and both middle cerebral arteries.
TEST(CtaPhantomTest, VesselsFormOneConnectedTreeWithTheAneurysm) {
    const CtaPhantom& phantom = smallPhantom();
    const Volume& v = phantom.volume;
    const glm::ivec3 n = v.dimensions();
    std::vector<char> seen(v.voxels().size(), 0);
    const auto contrast = [&](glm::ivec3 p) {
        const int hu = v.at(p.x, p.y, p.z);
        return hu > 150 && hu < 600;
    };
    std::queue<glm::ivec3> todo;
    const glm::ivec3 start(glm::round(phantom.aneurysmCentreVoxel));
    ASSERT_TRUE(contrast(start));
    todo.push(start);
    seen[v.index(start.x, start.y, start.z)] = 1;
    std::size_t reached = 0;
    while (!todo.empty()) {
        const glm::ivec3 p = todo.front();
        todo.pop();
        ++reached;
        for (int dk = -1; dk <= 1; ++dk)
            for (int dj = -1; dj <= 1; ++dj)
                for (int di = -1; di <= 1; ++di) {
                    const glm::ivec3 q = p + glm::ivec3(di, dj, dk);
                    if (q.x < 0 || q.y < 0 || q.z < 0 || q.x >= n.x || q.y >= n.y || q.z >= n.z) continue;
                    char& s = seen[v.index(q.x, q.y, q.z)];
                    if (!s && contrast(q)) {
                        s = 1;
                        todo.push(q);
                    }
                }
    }
    struct Row {
        const char* artery;
        glm::dvec3 lps;
    };
    const Row rows[] = {
        {"right internal carotid", {-20.5, 2.5, -35.0}},
        {"left internal carotid", {20.5, 2.5, -35.0}},
        {"basilar", {0.0, 15.5, -13.0}},
        {"right middle cerebral", {-35.0, -7.0, 2.7}},
        {"left middle cerebral", {35.0, -7.0, 2.7}},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.artery);
        const glm::ivec3 p = voxelAtLps(v, row.lps);
        bool hit = false;
        for (int dk = -1; dk <= 1 && !hit; ++dk)
            for (int dj = -1; dj <= 1 && !hit; ++dj)
                for (int di = -1; di <= 1 && !hit; ++di) hit = seen[v.index(p.x + di, p.y + dj, p.z + dk)] != 0;
        EXPECT_TRUE(hit);
    }
    // A tree, not the whole brain: the contrast is a small part of the head.
    EXPECT_LT(reached, v.voxels().size() / 50);
}

TEST(CtaPhantomTest, DefaultFocusSurroundsTheAneurysm) {
    const CtaPhantom& phantom = smallPhantom();
    const glm::dvec3 s = phantom.volume.spacingMm();
    const glm::dvec3 centreMm = (phantom.aneurysmCentreVoxel + 0.5) * s;
    EXPECT_NEAR(glm::length(phantom.defaultFocus.centreMm - centreMm), 0.0, 1e-9);
    for (int a = 0; a < 3; ++a) EXPECT_GT(phantom.defaultFocus.halfSizeMm[a], phantom.aneurysmRadiusMm);
    EXPECT_TRUE(normalizeFocus(phantom.defaultFocus, phantom.volume.geometry()).ok());
}

TEST(CtaPhantomTest, RejectsParametersItCannotHonour) {
    struct Row {
        const char* what;
        CtaPhantomParams params;
        const char* mentions;
    };
    CtaPhantomParams zero = ctaPhantomParams(CtaPhantomSize::Tiny);
    zero.dimensions.y = 0;
    CtaPhantomParams negative = ctaPhantomParams(CtaPhantomSize::Tiny);
    negative.extentMm.x = -1.0;
    CtaPhantomParams noisy = ctaPhantomParams(CtaPhantomSize::Tiny);
    noisy.noiseHu = std::nan("");
    CtaPhantomParams shallow = ctaPhantomParams(CtaPhantomSize::Tiny);
    shallow.extentMm.z = 20.0;  // ends below the aneurysm
    const Row rows[] = {
        {"no voxels along y", zero, "along y"},
        {"negative extent", negative, "-1 mm"},
        {"NaN noise", noisy, "noise"},
        {"slab missing the aneurysm", shallow, "aneurysm"},
    };
    for (const Row& row : rows) {
        SCOPED_TRACE(row.what);
        auto made = makeCtaPhantom(row.params);
        ASSERT_FALSE(made.ok());
        EXPECT_NE(made.error().message.find(row.mentions), std::string::npos) << made.error().message;
    }
}

}  // namespace
}  // namespace volfocus
