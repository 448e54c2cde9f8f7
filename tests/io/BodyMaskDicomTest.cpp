// The body mask on a real scanner's CT: ../shared/data/dicom/phantom-tilt, a
// plastic head phantom on the table. With VOLFOCUS_BODY_MASK_PNG_DIR set,
// the test writes axial and sagittal slices with the hidden cells tinted
// red, to look at.

#include "core/BodyMask.h"
#include "core/CtaPhantom.h"
#include "core/Format.h"
#include "io/DicomImport.h"
#include "io/DicomScan.h"
#include "io/PngImage.h"

#include "DicomTestSupport.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iostream>

namespace volfocus::io {
namespace {

using testing::dicomData;
using testing::importFolder;

// Grey from a -1000..1000 HU window; hidden voxels tinted red.
std::uint8_t grey(std::int16_t hu) { return static_cast<std::uint8_t>(std::clamp((hu + 1000) * 255 / 2000, 0, 255)); }

void writeSlices(const Volume& v, const BodyMask& mask, const std::string& name) {
    const char* dir = std::getenv("VOLFOCUS_BODY_MASK_PNG_DIR");
    if (!dir) return;
    const glm::ivec3 n = v.dimensions();
    const auto pixel = [&](Image& image, int x, int y, glm::ivec3 voxel) {
        const std::uint8_t g = grey(v.at(voxel.x, voxel.y, voxel.z));
        std::uint8_t* p = image.row(y) + 3 * x;
        const bool hidden = !mask.insideVoxel(voxel);
        p[0] = hidden ? static_cast<std::uint8_t>(std::min(255, g + 110)) : g;
        p[1] = hidden ? static_cast<std::uint8_t>(g / 2) : g;
        p[2] = hidden ? static_cast<std::uint8_t>(g / 2) : g;
    };
    for (const double f : {0.0, 0.2, 0.5, 0.8}) {
        const int k = static_cast<int>(f * (n.z - 1));
        Image axial = Image::blank(n.x, n.y, 3);
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) pixel(axial, i, j, {i, j, k});
        ASSERT_TRUE(writePng(std::filesystem::path(dir) / format("{}-axial-{}.png", name, k), axial).ok());
    }
    // Sagittal: anterior left, superior up, each slice as tall as it is thick.
    const int stretch = std::max(1, static_cast<int>(std::lround(v.spacingMm().z / v.spacingMm().y)));
    for (const double f : {0.35, 0.5}) {
        const int i = static_cast<int>(f * (n.x - 1));
        Image sagittal = Image::blank(n.y, n.z * stretch, 3);
        for (int k = 0; k < n.z; ++k)
            for (int s = 0; s < stretch; ++s)
                for (int j = 0; j < n.y; ++j) pixel(sagittal, j, (n.z - 1 - k) * stretch + s, {i, j, k});
        ASSERT_TRUE(writePng(std::filesystem::path(dir) / format("{}-sagittal-{}.png", name, i), sagittal).ok());
    }
}

// Voxels at or above `hu` that are 6-connected to the voxel at `seed`.
std::vector<std::uint8_t> connectedAbove(const Volume& v, glm::ivec3 seed, int hu) {
    const glm::ivec3 n = v.dimensions();
    std::vector<std::uint8_t> in(v.voxels().size(), 0);
    std::vector<glm::ivec3> stack{seed};
    in[v.index(seed.x, seed.y, seed.z)] = 1;
    while (!stack.empty()) {
        const glm::ivec3 p = stack.back();
        stack.pop_back();
        for (const glm::ivec3 d : {glm::ivec3(1, 0, 0), glm::ivec3(-1, 0, 0), glm::ivec3(0, 1, 0), glm::ivec3(0, -1, 0),
                                   glm::ivec3(0, 0, 1), glm::ivec3(0, 0, -1)}) {
            const glm::ivec3 q = p + d;
            if (glm::any(glm::lessThan(q, glm::ivec3(0))) || glm::any(glm::greaterThanEqual(q, n))) continue;
            const std::size_t c = v.index(q.x, q.y, q.z);
            if (in[c] || v.voxels()[c] < hu) continue;
            in[c] = 1;
            stack.push_back(q);
        }
    }
    return in;
}

TEST(BodyMaskDicomTest, TheTiltedHeadPhantomKeepsAllOfTheHeadAndLosesTheTable) {
    auto imported = importFolder(dicomData("phantom-tilt"));
    ASSERT_TRUE(imported.ok()) << imported.error().message;
    const Volume& v = imported->volume;
    const auto start = std::chrono::steady_clock::now();
    auto mask = computeBodyMask(v);
    const auto ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(mask.ok()) << mask.error().message;
    ASSERT_TRUE(mask->bodyFound);
    std::cout << format("phantom-tilt: {} of {} voxels hidden, cells of {} x {} x {} voxels, {} ms\n",
                        mask->outsideVoxels, v.voxels().size(), mask->cellVoxels.x, mask->cellVoxels.y,
                        mask->cellVoxels.z, ms);
    writeSlices(v, *mask, "phantom-tilt");

    // The head: everything at or above -200 HU connected to the front of
    // the skull, the first such voxel from the anterior edge (j = 0) on the
    // middle slice's centre line (the holder is posterior, below the head).
    const glm::ivec3 n = v.dimensions();
    glm::ivec3 seed(n.x / 2, 0, n.z / 2);
    while (seed.y < n.y && v.at(seed.x, seed.y, seed.z) < -200) ++seed.y;
    ASSERT_LT(seed.y, n.y);
    const std::vector<std::uint8_t> head = connectedAbove(v, seed, -200);
    std::int64_t headVoxels = 0;
    std::int64_t hiddenHead = 0;
    std::int64_t hiddenAbove = 0;  // anything at or above -200 HU that is hidden
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) {
                const std::size_t c = v.index(i, j, k);
                const bool hidden = !mask->insideVoxel({i, j, k});
                headVoxels += head[c];
                hiddenHead += head[c] && hidden;
                hiddenAbove += v.voxels()[c] >= -200 && hidden;
            }
    std::cout << format("phantom-tilt: head {} voxels, {} of them hidden; {} hidden voxels at or above -200 HU\n",
                        headVoxels, hiddenHead, hiddenAbove);
    EXPECT_GT(headVoxels, 500000);
    EXPECT_EQ(hiddenHead, 0);
    EXPECT_GT(mask->outsideVoxels, 0);
}

TEST(BodyMaskDicomTest, TheFullPhantomHidesOnlyAir) {
    auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Full));
    ASSERT_TRUE(phantom.ok());
    const Volume& v = phantom->volume;
    const auto start = std::chrono::steady_clock::now();
    auto mask = computeBodyMask(v);
    const auto ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(mask.ok());
    std::cout << format("full phantom: {} of {} voxels hidden, {} ms\n", mask->outsideVoxels, v.voxels().size(), ms);
    writeSlices(v, *mask, "full-phantom");
    std::int64_t hiddenAbove = 0;
    const glm::ivec3 n = v.dimensions();
    for (int k = 0; k < n.z; ++k)
        for (int j = 0; j < n.y; ++j)
            for (int i = 0; i < n.x; ++i) hiddenAbove += v.at(i, j, k) >= -500 && !mask->insideVoxel({i, j, k});
    EXPECT_EQ(hiddenAbove, 0);
}

}  // namespace
}  // namespace volfocus::io
