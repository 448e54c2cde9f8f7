// The pick in the 3D view (issue 25): on the full phantom, the pixel that
// shows the aneurysm's centre picks a point on its dome's analytic surface,
// under every mapping, attenuation on and off; the point is on the pixel's
// ray and goes back through the mapping; background picks nothing.
#include "core/VolumePick.h"

#include "UniformVolume.h"
#include "core/CaseDefaults.h"
#include "core/CtaPhantom.h"
#include "core/DisplayedPoint.h"
#include "core/SceneSetup.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace volfocus {
namespace {

constexpr int kWidth = 320, kHeight = 240;

struct FullPhantomScene {
    CtaPhantom phantom;
    BodyMask bodyMask;
    Camera camera;
    const RenderPreset* preset;
};

// Built once: the full phantom (0.45 x 0.45 x 0.70 mm voxels), framed as a
// case opens, in the preset a CT starts with.
const FullPhantomScene& fullPhantom() {
    static const FullPhantomScene scene = [] {
        auto phantom = makeCtaPhantom(ctaPhantomParams(CtaPhantomSize::Full));
        EXPECT_TRUE(phantom.ok());
        auto mask = computeBodyMask(phantom->volume);
        EXPECT_TRUE(mask.ok());
        const std::optional<BodyMask> body = *mask;
        const Camera camera = framedCamera(phantom->volume.geometry(), bodyBox(body),
                                           {Projection::Perspective, static_cast<double>(kWidth) / kHeight});
        const RenderPreset* preset = &startingPreset("", "CT", phantom->volume.huRange());
        return FullPhantomScene{std::move(*phantom), std::move(*mask), camera, preset};
    }();
    return scene;
}

struct PickScene {
    const char* name;
    MappingKind mapping;
    AttenuationMode attenuation;
    // Attenuation off: the skull in front is cropped away, 8 mm before the
    // dome's centre (the camera looks from the front, along +y).
    bool cropFront;
};

const PickScene kPickScenes[] = {
    {"none, cropped", MappingKind::None, AttenuationMode::Off, true},
    {"none, viewpoint attenuation", MappingKind::None, AttenuationMode::Viewpoint, false},
    {"bifocal, cropped", MappingKind::Bifocal, AttenuationMode::Off, true},
    {"bifocal, viewpoint attenuation", MappingKind::Bifocal, AttenuationMode::Viewpoint, false},
    {"fisheye, cropped", MappingKind::Fisheye, AttenuationMode::Off, true},
    {"fisheye, viewpoint attenuation", MappingKind::Fisheye, AttenuationMode::Viewpoint, false},
    {"lens, cropped", MappingKind::VolumeLens, AttenuationMode::Off, true},
    {"lens, viewpoint attenuation", MappingKind::VolumeLens, AttenuationMode::Viewpoint, false},
};

VolumeRenderParams sceneParams(const FullPhantomScene& s, const PickScene& pick) {
    const VolumeGeometry& g = s.phantom.volume.geometry();
    VolumeRenderParams p;
    p.camera = s.camera;
    p.transfer = s.preset->window;
    p.preset = s.preset;
    p.lighting = s.preset->lighting;
    p.bodyMask = &s.bodyMask;
    if (pick.cropFront) {
        const glm::dvec3 front = s.phantom.aneurysmCentreLps - glm::dvec3(0.0, 8.0, 0.0);
        p.raycast.crop.min.y = glm::dvec3(lpsToTexture(g) * glm::dvec4(front, 1.0)).y;
    }
    FocusContextParams effects;
    effects.mapping.kind = pick.mapping;
    effects.mapping.magnification = 2.5;
    effects.attenuation.mode = pick.attenuation;
    auto context = focusContextForCamera(g, s.phantom.defaultFocus, effects, s.camera, p.raycast.crop);
    EXPECT_TRUE(context.ok()) << context.error().message;
    p.effects = *context;
    return p;
}

// Where --locate puts a patient point on the 3D view: its displayed point, projected.
glm::dvec2 locatedPixel(const VolumeGeometry& g, const VolumeRenderParams& p, glm::dvec3 lps) {
    auto displayed = displayedPatientPoint(g, p.effects, lps);
    EXPECT_TRUE(displayed.ok());
    auto pixel = projectToScreen(p.camera, kWidth, kHeight, *displayed);
    EXPECT_TRUE(pixel.has_value());
    return pixel.value_or(glm::dvec2(0.0));
}

double largestSpacing(const VolumeGeometry& g) { return std::max({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z}); }

TEST(VolumePickTest, TheAneurysmsCentrePixelPicksItsDomeUnderEveryMapping) {
    const FullPhantomScene& s = fullPhantom();
    const VolumeGeometry& g = s.phantom.volume.geometry();
    const glm::dvec3 centre = s.phantom.aneurysmCentreLps;
    const glm::dvec3 towardViewer = -cameraFrame(s.camera).forward;
    for (const PickScene& scene : kPickScenes) {
        SCOPED_TRACE(scene.name);
        const VolumeRenderParams p = sceneParams(s, scene);
        const glm::dvec2 pixel = locatedPixel(g, p, centre);
        auto pick = pickVolume(s.phantom.volume, p, kWidth, kHeight, pixel);
        ASSERT_TRUE(pick.ok()) << pick.error().message;
        ASSERT_TRUE(pick->lps.has_value()) << pick->missed;
        EXPECT_NEAR(pick->opacity, kPickOpacity, 1e-12);
        // On the dome's analytic surface, on the side facing the viewer.
        EXPECT_NEAR(glm::distance(*pick->lps, centre), s.phantom.aneurysmRadiusMm, largestSpacing(g));
        EXPECT_GT(glm::dot(*pick->lps - centre, towardViewer), 0.5 * s.phantom.aneurysmRadiusMm);
        // Shown on the pixel's own ray, and that is where the mapping shows the original point.
        const auto back = projectToScreen(p.camera, kWidth, kHeight, pick->displayedLps);
        ASSERT_TRUE(back.has_value());
        EXPECT_NEAR(glm::distance(*back, pixel), 0.0, 1e-6);
        auto shown = displayedPatientPoint(g, p.effects, *pick->lps);
        ASSERT_TRUE(shown.ok()) << shown.error().message;
        EXPECT_NEAR(glm::distance(*shown, pick->displayedLps), 0.0, 1e-6);
    }
}

TEST(VolumePickTest, ThePicturesStepPicksWithinAVoxelOfTheReferencesFineStep) {
    // The GPU draws at 0.5 voxels (qualityLevel Full) where the oracle takes
    // 0.125: the surface the picture shows is the one the pick finds.
    const FullPhantomScene& s = fullPhantom();
    const VolumeGeometry& g = s.phantom.volume.geometry();
    for (const PickScene& scene : kPickScenes) {
        SCOPED_TRACE(scene.name);
        const VolumeRenderParams p = sceneParams(s, scene);
        const glm::dvec2 pixel = locatedPixel(g, p, s.phantom.aneurysmCentreLps);
        ReferenceQuality pictureStep;
        pictureStep.stepVoxels = qualityLevel(Quality::Full).stepVoxels;
        auto fine = pickVolume(s.phantom.volume, p, kWidth, kHeight, pixel);
        auto coarse = pickVolume(s.phantom.volume, p, kWidth, kHeight, pixel, pictureStep);
        ASSERT_TRUE(fine.ok() && coarse.ok());
        ASSERT_TRUE(fine->lps && coarse->lps);
        EXPECT_LT(glm::distance(*fine->lps, *coarse->lps), largestSpacing(g));
    }
}

TEST(VolumePickTest, BackgroundAndPixelsBesideTheCropPickNothingAndSayWhy) {
    const FullPhantomScene& s = fullPhantom();
    const VolumeRenderParams plain = sceneParams(s, kPickScenes[1]);
    // The top-left corner looks past the head, through air.
    auto air = pickVolume(s.phantom.volume, plain, kWidth, kHeight, {2.5, 2.5});
    ASSERT_TRUE(air.ok());
    EXPECT_FALSE(air->lps.has_value());
    EXPECT_LT(air->opacity, kPickOpacity);
    EXPECT_NE(air->missed.find("gathers an opacity of"), std::string::npos) << air->missed;
    EXPECT_EQ(pickText(*air), air->missed);
    // Cropped to the focus region, a ray at the corner passes beside the box.
    VolumeRenderParams cropped = plain;
    auto focus = normalizeFocus(s.phantom.defaultFocus, s.phantom.volume.geometry());
    ASSERT_TRUE(focus.ok());
    for (int a = 0; a < 3; ++a) {
        cropped.raycast.crop.min[a] = focus->axis[a].centre - focus->axis[a].halfSize;
        cropped.raycast.crop.max[a] = focus->axis[a].centre + focus->axis[a].halfSize;
    }
    auto beside = pickVolume(s.phantom.volume, cropped, kWidth, kHeight, {2.5, 2.5});
    ASSERT_TRUE(beside.ok());
    EXPECT_FALSE(beside->lps.has_value());
    EXPECT_NE(beside->missed.find("crop box"), std::string::npos) << beside->missed;
    auto off = pickVolume(s.phantom.volume, plain, kWidth, kHeight, {kWidth + 1.0, 10.0});
    ASSERT_TRUE(off.ok());
    EXPECT_NE(off->missed.find("off the 3D view"), std::string::npos) << off->missed;
}

using test::transferWithOpacity;
using test::uniformVolume;

struct SlabDepth {
    const char* name;
    double opacityPerMm;
    double stepVoxels;
};

const SlabDepth kSlabDepths[] = {
    {"faint, fine step", 0.05, 0.125},
    {"faint, the picture's step", 0.05, 0.5},
    {"dense, fine step", 0.4, 0.125},
    {"dense, coarse step", 0.4, 1.0},
};

TEST(VolumePickTest, InUniformTissueThePickLiesWhereTheOpacityReachesTheLevel) {
    // Eq. 2.3 through uniform tissue: 1 - (1 - a)^L = 1/2 at L = ln 2 / -ln(1 - a)
    // millimetres past the entry, whatever the step.
    const Volume v = uniformVolume({16, 40, 16}, 300);
    for (const SlabDepth& slab : kSlabDepths) {
        SCOPED_TRACE(slab.name);
        VolumeRenderParams p;
        p.camera = frameVolume(v.geometry(), Projection::Orthographic);
        p.transfer = transferWithOpacity(slab.opacityPerMm);
        const CameraFrame frame = cameraFrame(p.camera);
        ReferenceQuality quality;
        quality.stepVoxels = slab.stepVoxels;
        auto pick = pickVolume(v, p, 8, 8, {4.5, 4.5}, quality);
        ASSERT_TRUE(pick.ok()) << pick.error().message;
        ASSERT_TRUE(pick->lps.has_value()) << pick->missed;
        // The entry: where the centre ray meets the volume's face toward the viewer.
        const glm::dvec3 centre = volumeCentreLps(v.geometry());
        const double halfDepth = 0.5 * std::abs(glm::dot(v.geometry().extentMm(), frame.forward));
        const double depth = glm::dot(*pick->lps - centre, frame.forward) + halfDepth;
        EXPECT_NEAR(depth, std::log(2.0) / -std::log(1.0 - slab.opacityPerMm), 1e-6);
    }
}

TEST(VolumePickTest, AMipPicksItsBrightestSample) {
    // A bright block in dim tissue: the MIP's grey comes from the block, and so does the pick.
    const glm::ivec3 n{16, 24, 16};
    std::vector<int16_t> hu(static_cast<std::size_t>(n.x * n.y * n.z), 100);
    for (int k = 6; k < 10; ++k)
        for (int j = 14; j < 18; ++j)
            for (int i = 6; i < 10; ++i) hu[static_cast<std::size_t>((k * n.y + j) * n.x + i)] = 900;
    auto v = Volume::create(makeAxisAlignedGeometry(n, glm::dvec3(1.0)), std::move(hu));
    ASSERT_TRUE(v.ok());
    VolumeRenderParams p;
    p.camera = frameVolume(v->geometry(), Projection::Orthographic);
    p.transfer = {{500.0, 1000.0}, {500.0, 1000.0}};
    p.raycast.mode = CompositeMode::Mip;
    auto pick = pickVolume(*v, p, 16, 16, {8.0, 8.0});
    ASSERT_TRUE(pick.ok()) << pick.error().message;
    ASSERT_TRUE(pick->lps.has_value()) << pick->missed;
    const glm::dvec3 voxel = glm::dvec3(glm::inverse(v->geometry().voxelToLps) * glm::dvec4(*pick->lps, 1.0));
    EXPECT_GE(voxel.y, 13.5);
    EXPECT_LE(voxel.y, 17.5);
    EXPECT_NEAR(pick->opacity, rampValue(p.transfer.colour, 900.0), 1e-9);
}

}  // namespace
}  // namespace volfocus

namespace volfocus {
namespace {

TEST(VolumePickTest, ARulerIsHiddenWhereItPassesBehindTheSurfaceThePictureShows) {
    // A dense slab seen from the front: the pick at the centre pixel is on
    // its face, a little into it; a ruler from there on along the ray lies
    // behind that face, one back toward the viewer in front of it.
    const Volume v = uniformVolume({16, 40, 16}, 300);
    VolumeRenderParams p;
    p.camera = frameVolume(v.geometry(), Projection::Orthographic);
    p.transfer = transferWithOpacity(0.4);
    const PickAt pickAt = [&](glm::dvec2 point) { return pickVolume(v, p, 8, 8, point); };
    auto pick = pickAt({4.5, 4.5});
    ASSERT_TRUE(pick.ok() && pick->lps.has_value());
    const glm::dvec3 forward = cameraFrame(p.camera).forward;
    constexpr int kPieces = 16;
    auto behind = hiddenRulerPieces(v.geometry(), p.camera, p.effects, 8, 8, *pick->lps, *pick->lps + 16.0 * forward,
                                    kPieces, pickAt);
    auto before = hiddenRulerPieces(v.geometry(), p.camera, p.effects, 8, 8, *pick->lps, *pick->lps - 16.0 * forward,
                                    kPieces, pickAt);
    ASSERT_TRUE(behind.ok() && before.ok());
    // A piece's middle within a voxel (1 mm) of the face is not hidden.
    EXPECT_FALSE((*behind)[0]) << "0.5 mm behind the pick";
    for (int i = 2; i < kPieces; ++i) EXPECT_TRUE((*behind)[static_cast<std::size_t>(i)]) << "piece " << i;
    for (int i = 0; i < kPieces; ++i) EXPECT_FALSE((*before)[static_cast<std::size_t>(i)]) << "piece " << i;
}

}  // namespace
}  // namespace volfocus
