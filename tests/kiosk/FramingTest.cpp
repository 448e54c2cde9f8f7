// The 3D camera starts (case open, reset) with the body's box filling the
// 3D pane up to kFrameMargin, whatever the pane's aspect: four panes and
// maximised, wide and tall screens.
#include "UiTestSupport.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace volfocus;
using namespace volfocus::ui;
using namespace volfocus::ui::test;

namespace {

// The largest |x| and |y| of the box's corners in normalized device
// coordinates of a pane of width / height `aspect`: 1 is the pane's edge.
glm::dvec2 extentOnScreen(const Scene& s, double aspect, glm::ivec3 lo, glm::ivec3 hi) {
    const int h = 1000, w = static_cast<int>(std::lround(h * aspect));
    const CameraFrame f = cameraFrame(s.camera);
    const glm::dvec2 half = imagePlaneHalfExtent(s.camera, w, h);
    glm::dvec2 most(0.0);
    for (const glm::dvec3& p : voxelBoxCornersLps(s.geometry, lo, hi)) {
        const glm::dvec3 v = p - f.eye;
        const double depth = glm::dot(v, f.forward);
        most = glm::max(most, glm::abs(glm::dvec2(glm::dot(v, f.right), glm::dot(v, f.up)) / depth / half));
    }
    return most;
}

// The aspect rounding of the test's pane (w in whole pixels) moves an edge by
// under a pixel in 1000.
constexpr double kTolerance = 2e-3;
constexpr double kEdge = 1.0 - 2.0 * kFrameMargin;

}  // namespace

TEST(FramingTest, TheBodyFillsThePaneUpToTheMarginAtEveryAspect) {
    const CaseLook look = testLook();
    for (double aspect : {0.4, 0.75, 1.0, volumePaneAspect(1920, 1080, Layout{}), 16.0 / 9.0, 2.5, 4.0}) {
        const Scene s = makeScene("phantom", testGeometry(), testFocus(), look, aspect);
        const glm::dvec2 most = extentOnScreen(s, aspect, look.bodyBox->first, look.bodyBox->second);
        EXPECT_LE(std::max(most.x, most.y), kEdge + kTolerance) << "inside the margin at aspect " << aspect;
        EXPECT_GE(std::max(most.x, most.y), kEdge - kTolerance) << "and touching it at aspect " << aspect;
        EXPECT_TRUE(cameraIsFramed(s, aspect));
    }
}

TEST(FramingTest, WithoutABodyTheWholeVolumeIsFramed) {
    CaseLook look = testLook();
    look.bodyBox.reset();
    const Scene s = makeScene("phantom", testGeometry(), testFocus(), look, 1.5);
    const glm::dvec2 most = extentOnScreen(s, 1.5, glm::ivec3(0), testGeometry().dimensions - 1);
    EXPECT_NEAR(std::max(most.x, most.y), kEdge, kTolerance);
}

TEST(FramingTest, TheBodyIsFramedOnceMoreWhenThe3DPaneIsMaximisedUntilTheCameraMoves) {
    UiMachine m(testCases(), 1920, 1080);
    Driver d(m, Device::Joystick);
    d.openCase(0);
    m.handle(loaded(loadedScene("phantom", 1920, 1080)));
    const double quad = volumePaneAspect(1920, 1080, Layout{});
    Layout maximised;
    maximised.maximised = Pane::Volume;
    const double full = volumePaneAspect(1920, 1080, maximised);
    // The four panes halve the screen both ways, so maximising keeps the
    // aspect but for a pixel's rounding; the camera must stay framed.
    EXPECT_NEAR(full, quad, 0.01);
    ASSERT_TRUE(cameraIsFramed(m.scene(), quad)) << "framed when the case opens";

    d.selectMode(Mode::View);
    d.option();
    ASSERT_EQ(m.scene().layout.maximised, Pane::Volume);
    EXPECT_TRUE(cameraIsFramed(m.scene(), full)) << "framed for the maximised pane";
    d.option();
    EXPECT_TRUE(cameraIsFramed(m.scene(), quad)) << "and for four panes again";

    d.selectMode(Mode::Rotate);
    d.params(0.5, 0.0);
    const Camera turned = m.scene().camera;
    d.selectMode(Mode::View);
    d.option();
    EXPECT_EQ(m.scene().camera.viewHeightMm, turned.viewHeightMm) << "a camera the user moved stays";
    EXPECT_EQ(m.scene().camera.orientation, turned.orientation);

    d.holdReset(kHoldSeconds + 0.1);
    EXPECT_FALSE(m.scene().layout.maximised.has_value());
    EXPECT_TRUE(cameraIsFramed(m.scene(), quad)) << "reset frames the body for the four panes";
}

TEST(FramingTest, ATallScreenFramesTheBodyForItsOwnPane) {
    for (auto [w, h] : {std::pair{1080, 1920}, std::pair{1280, 1024}, std::pair{3840, 2160}}) {
        UiMachine m(testCases(), w, h);
        Driver d(m, Device::Joystick);
        d.openCase(0);
        m.handle(loaded(loadedScene("phantom", w, h)));
        const double aspect = volumePaneAspect(w, h, Layout{});
        const Rect pane = *m.layout().panes[static_cast<std::size_t>(Pane::Volume)];
        EXPECT_NEAR(aspect, pane.w / pane.h, 1e-12);
        EXPECT_TRUE(cameraIsFramed(m.scene(), aspect)) << w << "x" << h;
        const glm::dvec2 most =
            extentOnScreen(m.scene(), aspect, testLook().bodyBox->first, testLook().bodyBox->second);
        EXPECT_NEAR(std::max(most.x, most.y), kEdge, kTolerance) << w << "x" << h;
    }
}
