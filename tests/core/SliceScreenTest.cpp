// From slice-view pixels to patient millimetres and back, through every
// mapping, over the framework's hard cases (DESIGN.md "The framework, made
// robust"): a focus at an edge, a clamped magnification, thin, anisotropic
// and tilted volumes, a crop box.
#include "core/SliceScreen.h"
#include "MappingGrid.h"
#include "core/DisplayedPoint.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <string>
#include <vector>

namespace volfocus {
namespace {

struct GeometryCase {
    std::string name;
    VolumeGeometry geometry;
};

VolumeGeometry tilted() {
    // A gantry tilt of 20 degrees as a series keeps it before resampling:
    // the slice axis leans in the sagittal plane (y-z), so voxelToLps is
    // sheared, not a rotation.
    VolumeGeometry g = makeAxisAlignedGeometry({80, 80, 30}, {0.5, 0.5, 2.0}, {-20, -20, -30});
    const double t = 20.0 * 3.14159265358979 / 180.0;
    g.voxelToLps[2] = glm::dvec4(0.0, 2.0 * std::sin(t), 2.0 * std::cos(t), 0.0);
    return g;
}

std::vector<GeometryCase> geometries() {
    return {
        {"isotropic", makeAxisAlignedGeometry({96, 96, 96}, {0.5, 0.5, 0.5}, {-24, -24, -24})},
        {"anisotropic", makeAxisAlignedGeometry({100, 90, 24}, {0.45, 0.45, 2.5}, {-22, -20, -30})},
        {"thin two slices", makeAxisAlignedGeometry({64, 64, 2}, {0.6, 0.6, 3.0}, {-19, -19, -3})},
        {"tilted", tilted()},
    };
}

struct EffectCase {
    std::string name;
    MappingParams mapping;
    AxisFocus focus;
    CropBox crop;
};

std::vector<EffectCase> effectCases() {
    const MappingParams none{MappingKind::None};
    const MappingParams bifocal{MappingKind::Bifocal, 2.5};
    const MappingParams fisheye{MappingKind::Fisheye, 1.0, 1.5};
    const MappingParams lens{MappingKind::VolumeLens, 2.5, 0.0, 0.25};
    const MappingParams strongLens{MappingKind::VolumeLens, 10.0, 0.0, 0.25};
    const CropBox whole;
    const CropBox cropped{{0.1, 0.15, 0.0}, {0.8, 0.9, 1.0}};
    return {
        {"none", none, {0.5, 0.1}, whole},
        {"bifocal centred", bifocal, {0.5, 0.1}, whole},
        {"bifocal at an edge", bifocal, {0.02, 0.1}, whole},
        {"bifocal clamped", {MappingKind::Bifocal, 10.0}, {0.9, 0.2}, whole},
        {"bifocal cropped", bifocal, {0.45, 0.1}, cropped},
        {"fisheye centred", fisheye, {0.5, 0.1}, whole},
        {"fisheye at an edge", {MappingKind::Fisheye, 1.0, 20.0}, {0.98, 0.05}, whole},
        {"lens centred", lens, {0.5, 0.1}, whole},
        {"lens at an edge", lens, {0.03, 0.15}, whole},
        {"lens clamped", strongLens, {0.85, 0.25}, whole},
        {"lens cropped", lens, {0.45, 0.1}, cropped},
    };
}

FocusContext context(const EffectCase& e) {
    FocusContextParams p;
    p.mapping = e.mapping;
    NormalizedFocus focus;
    for (auto& a : focus.axis) a = e.focus;
    auto c = makeFocusContext(p, focus, {0, 0, 1}, e.crop);
    EXPECT_TRUE(c.ok()) << e.name << ": " << c.error().message;
    return *c;
}

glm::dvec3 lpsOfTexture(const VolumeGeometry& g, glm::dvec3 t) {
    return glm::dvec3(textureToLps(g) * glm::dvec4(t, 1.0));
}

SliceScreen screenFor(const VolumeGeometry& g, const EffectCase& e, SliceOrientation o) {
    SliceScreen s;
    s.geometry = g;
    if (e.mapping.kind != MappingKind::None) s.effects = context(e);
    // The slice views are locked to the focus centre (DESIGN.md "The UI").
    const glm::dvec3 centre = fromBox(e.crop, glm::dvec3(e.focus.centre));
    s.view = frameSlice(g, o, lpsOfTexture(g, centre));
    s.width = 200;
    s.height = 160;
    return s;
}

TEST(SliceScreenTest, EveryPixelThatShowsTissueComesBackToItselfThroughThePatientPoint) {
    for (const GeometryCase& g : geometries()) {
        for (const EffectCase& e : effectCases()) {
            for (SliceOrientation o :
                 {SliceOrientation::Axial, SliceOrientation::Coronal, SliceOrientation::Sagittal}) {
                const SliceScreen s = screenFor(g.geometry, e, o);
                const std::string where = g.name + ", " + e.name + ", " + toString(o);
                int shown = 0, tried = 0;
                double worst = 0.0;
                for (double y = 0.5; y < s.height; y += 5.0) {
                    for (double x = 0.5; x < s.width; x += 5.0) {
                        ++tried;
                        auto lps = patientPointAt(s, {x, y});
                        if (!lps) continue;
                        ++shown;
                        auto back = pixelShowing(s, *lps);
                        ASSERT_TRUE(back.ok()) << where << " pixel " << x << "," << y << ": " << back.error().message;
                        worst = std::max(worst, glm::length(*back - glm::dvec2(x, y)));
                    }
                }
                // A focus at an edge puts the volume's edge at the view's
                // centre, and a thin volume is a strip across two views.
                EXPECT_GE(shown, 10) << where << ": the view shows almost no tissue, of " << tried;
                EXPECT_LT(worst, 1e-4) << where << ": a pixel came back this far (pixels)";
            }
        }
    }
}

TEST(SliceScreenTest, TheForwardMappingIsFoundForEveryHardCaseOfTheMappingGrid) {
    int solved = 0;
    for (const test::MappingCase& m : test::mappingGrid()) {
        FocusContextParams p;
        p.mapping = m.params;
        NormalizedFocus focus;
        for (auto& a : focus.axis) a = m.focus;
        auto c = makeFocusContext(p, focus, {0, 0, 1});
        if (!c) continue;
        for (double z : {0.0, 0.3, 0.5, 0.77, 1.0}) {
            for (double y : {0.0, 0.2, 0.5, 0.61, 1.0}) {
                for (double x : {0.0, 0.1, 0.49, 0.5, 0.9, 1.0}) {
                    const glm::dvec3 original{x, y, z};
                    auto d = displayedPoint(*c, original);
                    ASSERT_TRUE(d.ok()) << m.name << ": " << d.error().message;
                    const glm::dvec3 again = evaluateEffectsInVolume(*c, *d).original;
                    ASSERT_LT(glm::length(again - original), 1e-8) << m.name << " at " << x << "," << y << "," << z;
                    ++solved;
                }
            }
        }
    }
    EXPECT_GT(solved, 10000);
}

// Two points 6 mm apart around the focus centre: magnified views show them at
// other pixels, and measuring between those pixels gives the same distance.
TEST(SliceScreenTest, ADistanceMeasuredOnAMagnifiedViewIsTheTrueDistance) {
    const VolumeGeometry g = makeAxisAlignedGeometry({128, 128, 64}, {0.4, 0.4, 0.8}, {-25.6, -25.6, -25.6});
    const glm::dvec3 centre = lpsOfTexture(g, glm::dvec3(0.5));
    const glm::dvec3 a = centre + glm::dvec3(-2.0, 1.2, 0.0);
    const glm::dvec3 b = centre + glm::dvec3(3.0, -1.9, 0.0);
    const double truth = glm::length(b - a);
    glm::dvec2 plainA{0.0}, plainB{0.0};
    for (const EffectCase& e : effectCases()) {
        if (e.crop != CropBox{} || e.focus.centre != 0.5) continue;
        SliceScreen s = screenFor(g, e, SliceOrientation::Axial);
        s.view.viewHeightMm = 40.0;
        auto pa = pixelShowing(s, a);
        auto pb = pixelShowing(s, b);
        ASSERT_TRUE(pa.ok() && pb.ok()) << e.name;
        if (e.mapping.kind == MappingKind::None) {
            plainA = *pa;
            plainB = *pb;
        } else {
            EXPECT_GT(glm::length(*pa - plainA) + glm::length(*pb - plainB), 2.0) << e.name << " did not move them";
            EXPECT_GT(glm::length(*pb - *pa), glm::length(plainB - plainA)) << e.name << " did not magnify";
        }
        // The user clicks the nearest pixel centre.
        const glm::dvec2 clickA = glm::floor(*pa) + 0.5;
        const glm::dvec2 clickB = glm::floor(*pb) + 0.5;
        auto ma = patientPointAt(s, clickA);
        auto mb = patientPointAt(s, clickB);
        ASSERT_TRUE(ma.ok() && mb.ok()) << e.name;
        EXPECT_NEAR(glm::length(*mb - *ma), truth, 0.5 * 0.4) << e.name << ": within half a voxel";
        auto exactA = patientPointAt(s, *pa);
        ASSERT_TRUE(exactA.ok());
        EXPECT_LT(glm::length(*exactA - a), 1e-6) << e.name;
    }
}

struct RefusalCase {
    std::string name;
    glm::dvec3 offsetMm;
    std::string says;
};

TEST(SliceScreenTest, APointTheSliceDoesNotShowIsRefusedWithTheReason) {
    const VolumeGeometry g = makeAxisAlignedGeometry({64, 64, 32}, {0.5, 0.5, 1.0}, {-16, -16, -16});
    const glm::dvec3 centre = lpsOfTexture(g, glm::dvec3(0.5));
    const std::vector<RefusalCase> cases{
        {"in front of the slice", {0, 0, 2.0}, "not on this axial slice"},
        {"outside the volume", {40.0, 0, 0}, "outside the volume"},
    };
    for (const EffectCase& e : effectCases()) {
        const SliceScreen s = screenFor(g, e, SliceOrientation::Axial);
        for (const RefusalCase& r : cases) {
            auto p = pixelShowing(s, centre + r.offsetMm);
            ASSERT_FALSE(p.ok()) << e.name << ", " << r.name;
            EXPECT_NE(p.error().message.find(r.says), std::string::npos) << p.error().message;
        }
        auto off = patientPointAt(s, {-3.0, 10.0});
        ASSERT_FALSE(off.ok());
        EXPECT_NE(off.error().message.find("off the axial view"), std::string::npos) << off.error().message;
    }
}

double worstDistanceFromChord(const std::vector<glm::dvec2>& curve) {
    const glm::dvec2 a = curve.front(), b = curve.back();
    const glm::dvec2 n = glm::normalize(glm::dvec2(b.y - a.y, a.x - b.x));
    double worst = 0.0;
    for (glm::dvec2 p : curve) worst = std::max(worst, std::abs(glm::dot(p - a, n)));
    return worst;
}

TEST(SliceScreenTest, ARulerIsStraightOnAPlainViewAndBendsWhereAFisheyeDistortsIt) {
    const VolumeGeometry g = makeAxisAlignedGeometry({96, 96, 32}, {0.5, 0.5, 1.0}, {-24, -24, -16});
    const glm::dvec3 centre = lpsOfTexture(g, glm::dvec3(0.5));
    // A diagonal through the distortion: the fisheye is separable, so a
    // segment along a volume axis would stay straight.
    const glm::dvec3 a = centre + glm::dvec3(-15.0, -4.0, 0.0);
    const glm::dvec3 b = centre + glm::dvec3(15.0, 9.0, 0.0);
    for (const EffectCase& e : effectCases()) {
        if (e.name != "none" && e.name != "fisheye centred") continue;
        const SliceScreen s = screenFor(g, e, SliceOrientation::Axial);
        const std::vector<glm::dvec2> curve = segmentOnSlice(s, a, b);
        ASSERT_EQ(curve.size(), 65u);
        EXPECT_LT(glm::length(curve.front() - *pixelShowing(s, a)), 1e-6);
        EXPECT_LT(glm::length(curve.back() - *pixelShowing(s, b)), 1e-6);
        if (e.mapping.kind == MappingKind::None) {
            EXPECT_LT(worstDistanceFromChord(curve), 1e-9);
        } else {
            EXPECT_GT(worstDistanceFromChord(curve), 2.0) << "pixels off the chord";
        }
    }
}

}  // namespace
}  // namespace volfocus
