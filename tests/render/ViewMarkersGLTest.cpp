// The focus region outline in 3D, the slice outline and slice axes: their
// geometry, and that GL draws them where the geometry says.
#include "RenderTestSupport.h"

#include "core/SceneSetup.h"
#include "render/ViewMarkers.h"

#include <gtest/gtest.h>

#include <cmath>

namespace volfocus::test {
namespace {

using namespace volfocus::render;

struct Scene {
    VolumeGeometry geometry = makeAxisAlignedGeometry({40, 40, 20}, {1.0, 1.0, 2.0});
    FocusRegion focus{{20.0, 16.0, 20.0}, {5.0, 4.0, 6.0}};
    FocusContext context;
};

Scene makeScene(MappingKind kind) {
    Scene s;
    FocusContextParams fp;
    fp.mapping.kind = kind;
    auto c = focusContextForCamera(s.geometry, s.focus, fp, frameVolume(s.geometry, Projection::Orthographic));
    EXPECT_TRUE(c.ok());
    s.context = *c;
    return s;
}

bool litNear(const Image& image, glm::dvec2 p) {
    for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) {
            const int x = static_cast<int>(std::floor(p.x)) + dx, y = static_cast<int>(std::floor(p.y)) + dy;
            if (x < 0 || y < 0 || x >= image.width || y >= image.height) continue;
            if (image.row(y)[x * 4] > 128 && image.row(y)[x * 4 + 1] > 100) return true;
        }
    return false;
}

TEST(ViewMarkersGLTest, FocusBoxEdgesAreTheMagnifiedBoxAndAreDrawnWhereProjected) {
    const Scene s = makeScene(MappingKind::Bifocal);
    glm::dvec3 lo, hi;
    displayedFocusBox(s.context, lo, hi);
    // Magnified: the displayed box is larger than the focus region itself.
    EXPECT_LT(lo.x, (s.focus.centreMm.x - s.focus.halfSizeMm.x) / 40.0);
    EXPECT_GT(hi.x, (s.focus.centreMm.x + s.focus.halfSizeMm.x) / 40.0);
    const Camera camera = orbit(frameVolume(s.geometry, Projection::Perspective), {0.0, 0.0, 1.0}, 0.5);
    const auto lines = focusBoxLines(camera, s.geometry, s.context, 96, 72);
    ASSERT_EQ(lines.size(), 12u);

    glContext();
    auto target = RenderTarget::create(96, 72);
    auto markers = ViewMarkerRenderer::create();
    ASSERT_TRUE(target.ok() && markers.ok()) << (markers.ok() ? "" : markers.error().message);
    target->bind();
    glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    ASSERT_TRUE(markers->draw(lines, *target).ok());
    auto image = target->read();
    ASSERT_TRUE(image.ok());
    writeImage("view-markers-focus-box", *image);
    for (const ViewMarkerLine& l : lines) {
        EXPECT_TRUE(litNear(*image, 0.5 * (l.from + l.to))) << "edge midpoint not drawn";
    }
    EXPECT_FALSE(litNear(*image, {2.0, 2.0}));
}

TEST(ViewMarkersGLTest, SliceOutlineIsWhereTheSliceCutsTheDisplayedFocusBox) {
    const Scene s = makeScene(MappingKind::None);
    const glm::dvec3 centre = focusCentreLps(s.geometry, s.focus);
    const SliceView axial = frameSlice(s.geometry, SliceOrientation::Axial, centre);
    const auto lines = sliceMarkerLines(axial, s.geometry, s.context, centre, 80, 80);
    // Two slice axes and the four sides of the focus rectangle.
    ASSERT_EQ(lines.size(), 6u);
    double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
    for (std::size_t i = 2; i < lines.size(); ++i) {
        for (const glm::dvec2 p : {lines[i].from, lines[i].to}) {
            minX = std::min(minX, p.x);
            maxX = std::max(maxX, p.x);
            minY = std::min(minY, p.y);
            maxY = std::max(maxY, p.y);
        }
    }
    const double pixelsPerMm = 80.0 / axial.viewHeightMm;
    EXPECT_NEAR(maxX - minX, 2.0 * s.focus.halfSizeMm.x * pixelsPerMm, 1e-6);
    EXPECT_NEAR(maxY - minY, 2.0 * s.focus.halfSizeMm.y * pixelsPerMm, 1e-6);
    // The axes cross at the focus centre, which is the picture's centre here.
    EXPECT_NEAR(lines[0].from.x, 40.0, 1e-9);
    EXPECT_NEAR(lines[1].from.y, 40.0, 1e-9);
    // A slice that misses the focus region shows only the axes.
    SliceView far = axial;
    far.centreLps.z += 30.0;
    EXPECT_EQ(sliceMarkerLines(far, s.geometry, s.context, centre, 80, 80).size(), 2u);
}

}  // namespace
}  // namespace volfocus::test
