// The pick in the 3D view (core/VolumePick.h) against the picture the GPU
// draws: a pixel picks something exactly where the picture is more than
// half covered, and on the real, tilted CT of ../shared/data/dicom/
// phantom-tilt the centre pixel picks the skull's outer surface where the
// slices' values show it.
#include "RenderTestSupport.h"

#include "core/CaseDefaults.h"
#include "core/VolumePick.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/VolumeRenderer.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <optional>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

constexpr int kWidth = 64, kHeight = 48;

// The tilted CT as volfocus-render and the kiosk open it: the preset a CT
// starts with, its body mask, the camera framed on the body.
struct TiltScene {
    const RenderPreset* preset;
    BodyMask bodyMask;
    Camera camera;
};

const TiltScene& tiltScene() {
    static const TiltScene scene = [] {
        const Volume& v = tiltedPhantom();
        auto mask = computeBodyMask(v);
        EXPECT_TRUE(mask.ok());
        const std::optional<BodyMask> body = *mask;
        const Camera camera =
            framedCamera(v.geometry(), bodyBox(body), {Projection::Perspective, static_cast<double>(kWidth) / kHeight});
        return TiltScene{&startingPreset("", "CT", v.huRange()), std::move(*mask), camera};
    }();
    return scene;
}

VolumeRenderParams tiltParams() {
    const TiltScene& s = tiltScene();
    VolumeRenderParams p;
    p.camera = s.camera;
    p.transfer = s.preset->window;
    p.preset = s.preset;
    p.lighting = s.preset->lighting;
    p.bodyMask = &s.bodyMask;
    return p;
}

TEST(PickGLTest, APixelPicksExactlyWhereThePictureIsMoreThanHalfCovered) {
    const Volume& v = tiltedPhantom();
    const VolumeRenderParams params = tiltParams();
    auto gpu = GpuVolume::create(glContext().info(), v);
    ASSERT_TRUE(gpu.ok()) << gpu.error().message;
    auto renderer = VolumeRenderer::create();
    auto target = RenderTarget::create(kWidth, kHeight);
    ASSERT_TRUE(renderer.ok() && target.ok());
    ASSERT_TRUE(renderer->render(*gpu, params, *target).ok());
    auto image = target->read();
    ASSERT_TRUE(image.ok());
    writeImage("pick-tilt", *image);
    // The picture's alpha against the pick at the picture's own step; pixels
    // within 0.05 of the level, where 8-bit alpha and float rays may fall
    // either side, are left out and counted.
    int picked = 0, compared = 0, nearTheLevel = 0;
    for (int y = 0; y < kHeight; ++y)
        for (int x = 0; x < kWidth; ++x) {
            const double alpha = image->row(y)[x * 4 + 3] / 255.0;
            if (std::abs(alpha - kPickOpacity) < 0.05) {
                ++nearTheLevel;
                continue;
            }
            auto pick = pickVolume(v, params, kWidth, kHeight, {x + 0.5, y + 0.5}, sameSamples(params));
            ASSERT_TRUE(pick.ok()) << pick.error().message;
            EXPECT_EQ(pick->lps.has_value(), alpha > kPickOpacity)
                << "pixel (" << x << ", " << y << "), alpha " << alpha << ": " << pickText(*pick);
            picked += pick->lps ? 1 : 0;
            ++compared;
        }
    EXPECT_GT(picked, compared / 10) << "the head covers the picture's middle";
    EXPECT_LT(picked, compared) << "the corners are background";
    EXPECT_LT(nearTheLevel, kWidth * kHeight / 20);
}

TEST(PickGLTest, OnTheTiltedCtTheCentrePixelPicksTheSkullsOuterSurface) {
    const Volume& v = tiltedPhantom();
    const VolumeGeometry& g = v.geometry();
    const VolumeRenderParams params = tiltParams();
    const glm::dvec2 centre(0.5 * kWidth, 0.5 * kHeight);
    auto pick = pickVolume(v, params, kWidth, kHeight, centre);
    ASSERT_TRUE(pick.ok()) << pick.error().message;
    ASSERT_TRUE(pick->lps.has_value()) << pick->missed;
    // Along the pixel's ray, the slices' values (trilinear, as the slice
    // renderer samples) rise from air to the skull's plateau; its outer
    // surface is where they pass half-way (the half-maximum edge).
    const Ray ray = pixelRay(params.camera, kWidth, kHeight, centre);
    const glm::dvec3 d = glm::normalize(ray.direction);
    const glm::dmat4 toTexture = lpsToTexture(g);
    const auto hu = [&](double along) {
        return sampleTrilinear(v, glm::dvec3(toTexture * glm::dvec4(*pick->lps + along * d, 1.0)));
    };
    const double air = hu(-15.0);
    double peak = air;
    for (double s = -15.0; s <= 10.0; s += 0.05) peak = std::max(peak, hu(s));
    ASSERT_GT(peak - air, 500.0) << "bone behind the surface";
    double edge = -15.0;
    while (edge < 10.0 && hu(edge) < 0.5 * (air + peak)) edge += 0.01;
    // One voxel along the ray: its edges' lengths projected on it.
    double voxel = 0.0;
    for (int a = 0; a < 3; ++a) voxel += std::abs(glm::dot(glm::dvec3(g.voxelToLps[a]), d));
    EXPECT_LT(std::abs(edge), voxel) << "the half-maximum edge lies " << edge << " mm along the ray from the pick";
    std::cout << "tilt: the centre pixel picks " << pickText(*pick) << ", " << edge
              << " mm from the skull's half-maximum edge along the ray (a voxel there: " << voxel << " mm)\n";
}

}  // namespace
}  // namespace volfocus::test
