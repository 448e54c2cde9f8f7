// core/Shading.h: the lighting model, the mapping's Jacobian that normals go
// through, and a magnified sphere lit as the ellipsoid it has become.
#include "core/Shading.h"
#include "core/Camera.h"
#include "core/FocusContext.h"
#include "core/ReferenceRenderer.h"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <numbers>
#include <string>

namespace volfocus {
namespace {

constexpr glm::dvec3 kRed{0.8, 0.2, 0.1};

TEST(ShadingTest, ASurfaceFacingTheHeadlightTakesAmbientDiffuseAndSpecular) {
    const Lighting l;
    const glm::dvec3 out = shade(l, kRed, {0.0, 0.0, -500.0}, {0.0, 0.0, 1.0}, 500.0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], (l.ambient + l.diffuse) * kRed[c] + l.specular, 1e-12);
}

TEST(ShadingTest, ASurfaceSeenEdgeOnKeepsOnlyTheAmbientTerm) {
    const Lighting l;
    const glm::dvec3 out = shade(l, kRed, {500.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 500.0);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(out[c], l.ambient * kRed[c], 1e-12);
}

TEST(ShadingTest, ASurfaceSeenFromBehindIsLitAsFromTheFront) {
    const Lighting l;
    const glm::dvec3 front = shade(l, kRed, {0.0, 300.0, -400.0}, {0.0, 0.0, 1.0}, 500.0);
    const glm::dvec3 back = shade(l, kRed, {0.0, -300.0, 400.0}, {0.0, 0.0, 1.0}, 500.0);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(front[c], back[c]);
}

TEST(ShadingTest, NearUniformTissueBelowTheGateKeepsItsUnshadedColour) {
    const Lighting l;
    // Edge-on, so that any shading would darken it to the ambient term.
    const glm::dvec3 below = shade(l, kRed, {l.gateStartHuPerMm, 0.0, 0.0}, {0.0, 0.0, 1.0}, l.gateStartHuPerMm);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(below[c], kRed[c]);
    const double halfway = 0.5 * (l.gateStartHuPerMm + l.gateFullHuPerMm);
    EXPECT_DOUBLE_EQ(shadingWeight(l, halfway), 0.5);
    EXPECT_DOUBLE_EQ(shadingWeight(l, l.gateFullHuPerMm), 1.0);
    EXPECT_DOUBLE_EQ(shadingWeight(l, 0.0), 0.0);
}

TEST(ShadingTest, AZeroGradientLeavesTheColourAlone) {
    const glm::dvec3 out = shade(Lighting{}, kRed, glm::dvec3(0.0), {0.0, 0.0, 1.0}, 1000.0);
    for (int c = 0; c < 3; ++c) EXPECT_DOUBLE_EQ(out[c], kRed[c]);
}

struct BadLighting {
    const char* name;
    Lighting lighting;
    const char* words;
};

const BadLighting kBadLightings[] = {
    {"NegativeAmbient", {.ambient = -0.1}, "ambient -0.1"},
    {"NaNDiffuse", {.diffuse = std::nan("")}, "diffuse nan"},
    {"PowerBelowOne", {.specularPower = 0.5}, "specular power is 0.5"},
    {"GateUpsideDown", {.gateStartHuPerMm = 80.0, .gateFullHuPerMm = 20.0}, "from 80 to 20 HU/mm"},
};

class BadLightingTest : public ::testing::TestWithParam<BadLighting> {};

TEST_P(BadLightingTest, IsRefusedWithASentenceNamingTheValue) {
    const auto v = validateLighting(GetParam().lighting);
    ASSERT_FALSE(v.ok());
    EXPECT_NE(v.error().message.find(GetParam().words), std::string::npos) << v.error().message;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadLightingTest, ::testing::ValuesIn(kBadLightings),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

TEST(ShadingTest, TheDefaultLightingIsValid) { EXPECT_TRUE(validateLighting(Lighting{}).ok()); }

// The Jacobian that normals go through is the derivative of the mapping the
// renderers sample by, for every kind; the lens' terms off the diagonal
// included.
struct JacobianCase {
    const char* name;
    MappingKind kind;
    bool offDiagonal;
};

const JacobianCase kJacobianCases[] = {
    {"Bifocal", MappingKind::Bifocal, false},
    {"Fisheye", MappingKind::Fisheye, false},
    {"VolumeLens", MappingKind::VolumeLens, true},
};

class MappingJacobianTest : public ::testing::TestWithParam<JacobianCase> {};

TEST_P(MappingJacobianTest, IsTheDerivativeOfTheInverseMapping) {
    FocusContextParams params;
    params.mapping.kind = GetParam().kind;
    params.mapping.magnification = 3.0;
    NormalizedFocus focus;
    for (int a = 0; a < 3; ++a) focus.axis[a] = {0.45 + 0.05 * a, 0.06};
    const CropBox domain{{0.1, 0.0, 0.2}, {0.9, 1.0, 0.8}};
    auto context = makeFocusContext(params, focus, {0.0, 0.0, 1.0}, domain);
    ASSERT_TRUE(context.ok()) << context.error().message;
    double largestOffDiagonal = 0.0;
    // A grid across the focus, the lens ring and the context around it,
    // off the knots.
    for (int i = 0; i < 512; ++i) {
        const glm::dvec3 cell(i % 8, (i / 8) % 8, i / 64);
        const glm::dvec3 inDomain = glm::dvec3(0.45, 0.5, 0.55) - 0.2113 + 0.0597 * cell;
        const glm::dvec3 x = domain.min + domain.size() * inDomain;
        const glm::dmat3 j = mappingJacobianInVolume(*context, x);
        for (int b = 0; b < 3; ++b) {
            glm::dvec3 step(0.0);
            step[b] = 1e-6;
            const glm::dvec3 column = (evaluateEffectsInVolume(*context, x + step).original -
                                       evaluateEffectsInVolume(*context, x - step).original) /
                                      2e-6;
            for (int a = 0; a < 3; ++a) {
                EXPECT_NEAR(j[b][a], column[a], 1e-3 * std::max(1.0, std::abs(column[a])))
                    << "d original_" << a << " / d displayed_" << b << " at point " << i;
                if (a != b) largestOffDiagonal = std::max(largestOffDiagonal, std::abs(j[b][a]));
            }
        }
    }
    if (GetParam().offDiagonal) {
        EXPECT_GT(largestOffDiagonal, 0.05) << "the lens ring couples the axes";
    } else {
        EXPECT_EQ(largestOffDiagonal, 0.0);
    }
}

INSTANTIATE_TEST_SUITE_P(Cases, MappingJacobianTest, ::testing::ValuesIn(kJacobianCases),
                         [](const auto& testInfo) { return std::string(testInfo.param.name); });

// A sphere of radius 8 mm, magnified twice along y and z (the focus region
// spans the whole x axis, so x keeps its scale): on screen it is an
// ellipsoid of semi-axes 8, 16 and 16 mm, and must be lit as one.
constexpr int kN = 64;
constexpr double kRadiusMm = 8.0;
constexpr double kMagnification = 2.0;
const glm::dvec3 kCentreVoxel{31.5, 31.5, 31.5};

// Bone in air with an edge of about 2 mm, as a scanner blurs it; `scale`
// divides the coordinates, so scale (1, m, m) gives the magnified shape.
Volume ball(glm::dvec3 scale) {
    const VolumeGeometry g = makeAxisAlignedGeometry(glm::ivec3(kN), glm::dvec3(1.0));
    std::vector<std::int16_t> voxels(static_cast<std::size_t>(kN * kN * kN));
    for (int k = 0; k < kN; ++k)
        for (int j = 0; j < kN; ++j)
            for (int i = 0; i < kN; ++i) {
                const double r = glm::length((glm::dvec3(i, j, k) - kCentreVoxel) / scale);
                const double inside = std::clamp(0.5 - (r - kRadiusMm) / 2.0, 0.0, 1.0);
                voxels[static_cast<std::size_t>((k * kN + j) * kN + i)] =
                    static_cast<std::int16_t>(std::lround(-1000.0 + 2000.0 * inside));
            }
    return std::move(*Volume::create(g, std::move(voxels)));
}

const glm::dvec3 kEllipsoidScale{1.0, kMagnification, kMagnification};

FocusContext magnifyingYAndZ() {
    FocusContextParams params;
    params.mapping.kind = MappingKind::Bifocal;
    params.mapping.magnification = kMagnification;
    NormalizedFocus focus;
    const double centre = (kCentreVoxel.x + 0.5) / kN;
    focus.axis[0] = {centre, 1.0};
    focus.axis[1] = focus.axis[2] = {centre, 10.0 / kN};
    const auto context = makeFocusContext(params, focus, {0.0, -1.0, 0.0});
    EXPECT_TRUE(context.ok());
    return *context;
}

TEST(MagnifiedSphereTest, TheBifocalMagnifiesOnlyTheAxesWithContextAroundTheFocus) {
    const FocusContext c = magnifyingYAndZ();
    EXPECT_DOUBLE_EQ(c.axes[0].magnificationPlus, 1.0);
    EXPECT_NEAR(c.axes[1].magnificationPlus, kMagnification, 1e-9);
    EXPECT_NEAR(c.axes[2].magnificationMinus, kMagnification, 1e-9);
}

// The normal of the displayed surface, from the sphere's gradient through the
// Jacobian, is the analytic normal of the ellipsoid; the sphere's own
// gradient is tens of degrees off it.
TEST(MagnifiedSphereTest, NormalsThroughTheJacobianAreTheEllipsoidsNormals) {
    const Volume sphere = ball(glm::dvec3(1.0));
    const FocusContext c = magnifyingYAndZ();
    const glm::dmat3 toTexture(lpsToTexture(sphere.geometry()));
    double worstWith = 0.0, worstWithout = 0.0;
    for (int i = 0; i < 24; ++i) {
        const double theta = std::numbers::pi * (i + 0.5) / 24.0;
        const double phi = 2.0 * std::numbers::pi * i * 0.381966;
        const glm::dvec3 u(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta));
        // A point on the displayed ellipsoid, in voxels and texture units.
        const glm::dvec3 onEllipsoid = kCentreVoxel + u * kRadiusMm * kEllipsoidScale;
        const glm::dvec3 displayed = (onEllipsoid + 0.5) / double(kN);
        const glm::dvec3 original = evaluateEffectsInVolume(c, displayed).original;
        const glm::dvec3 g = centralGradient(sphere, original);
        const glm::dvec3 with = glm::normalize(displayedGradient(toTexture, mappingJacobianInVolume(c, displayed), g));
        const glm::dvec3 without = glm::normalize(displayedGradient(toTexture, glm::dmat3(1.0), g));
        // The ellipsoid's outward normal is -(gradient of HU): (u / s) / |u / s|.
        const glm::dvec3 truth = -glm::normalize(u / kEllipsoidScale);
        const auto angle = [&](glm::dvec3 n) { return std::acos(std::clamp(glm::dot(n, truth), -1.0, 1.0)); };
        worstWith = std::max(worstWith, angle(with));
        worstWithout = std::max(worstWithout, angle(without));
    }
    // Central differences on the 1 mm grid leave the sphere's own normals up
    // to 4.4 degrees off; the flattening of the ellipsoid takes that to 5.
    constexpr double kDegree = std::numbers::pi / 180.0;
    EXPECT_LT(worstWith, 6.0 * kDegree) << "through the Jacobian";
    EXPECT_GT(worstWithout, 15.0 * kDegree) << "the sphere's own normals";
}

// The picture: the magnified sphere, lit, against a real ellipsoid of the
// shape it shows, lit, both by the reference renderer. Unlit, the two are
// flat shapes of the same outline, so the shading is what is compared.
TEST(MagnifiedSphereTest, RendersLikeTheEllipsoidItHasBecome) {
    const Volume sphere = ball(glm::dvec3(1.0));
    const Volume ellipsoid = ball(kEllipsoidScale);
    VolumeRenderParams params;
    params.camera = zoom(frameVolume(sphere.geometry(), Projection::Orthographic), 2.0);
    // Opaque from 0 HU on: the picture is the surface and its lighting.
    params.transfer = {{-950.0, 100.0}, {-100.0, 100.0}};
    params.lighting = Lighting{};
    params.raycast.jitter = false;
    constexpr int kSize = 48;
    params.effects = magnifyingYAndZ();
    auto magnified = renderReferenceVolume(sphere, params, kSize, kSize, {0.25});
    ASSERT_TRUE(magnified.ok()) << magnified.error().message;
    params.effects.reset();
    auto trueEllipsoid = renderReferenceVolume(ellipsoid, params, kSize, kSize, {0.25});
    ASSERT_TRUE(trueEllipsoid.ok());
    auto e = compareImages(*magnified, *trueEllipsoid);
    ASSERT_TRUE(e.ok());
    // Measured: 37.6 dB; with the sphere's own normals (no Jacobian) 26.5 dB,
    // its highlight a round spot on the elongated shape.
    std::cout << "magnified sphere against the ellipsoid: " << e->psnr << " dB, max " << e->maxAbs << "\n";
    EXPECT_GT(e->psnr, 33.0);
}

}  // namespace
}  // namespace volfocus
