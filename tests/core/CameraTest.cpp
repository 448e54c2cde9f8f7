#include "core/Camera.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

namespace volfocus {
namespace {

constexpr double kEps = 1e-9;

VolumeGeometry headGeometry() { return makeAxisAlignedGeometry({64, 48, 32}, {0.5, 0.75, 2.0}, {-20.0, 10.0, 5.0}); }

void expectNear(glm::dvec3 a, glm::dvec3 b, double eps = kEps) {
    EXPECT_NEAR(a.x, b.x, eps);
    EXPECT_NEAR(a.y, b.y, eps);
    EXPECT_NEAR(a.z, b.z, eps);
}

TEST(CameraTest, FramedVolumeIsSeenFromTheFrontWithTheLeftOnScreenRight) {
    const VolumeGeometry g = headGeometry();
    for (const Projection p : {Projection::Perspective, Projection::Orthographic}) {
        const Camera c = frameVolume(g, p);
        const CameraFrame f = cameraFrame(c);
        expectNear(c.target, volumeCentreLps(g));
        expectNear(f.forward, {0.0, 1.0, 0.0});  // toward posterior: the eye is anterior
        expectNear(f.right, {1.0, 0.0, 0.0});    // patient's left
        expectNear(f.up, {0.0, 0.0, 1.0});       // superior
        EXPECT_LT(f.eye.y, c.target.y - volumeRadiusMm(g));
        // The centre of the image looks at the target.
        const Ray r = pixelRay(c, 40, 30, {20.0, 15.0});
        expectNear(glm::normalize(c.target - r.origin), r.direction, 1e-9);
    }
}

TEST(CameraTest, PerspectiveRaysFanOutAndOrthographicRaysAreParallel) {
    const VolumeGeometry g = headGeometry();
    Camera c = frameVolume(g, Projection::Perspective);
    const Ray topLeft = pixelRay(c, 40, 30, {0.0, 0.0});
    const Ray bottomRight = pixelRay(c, 40, 30, {40.0, 30.0});
    const CameraFrame f = cameraFrame(c);
    EXPECT_NEAR(glm::dot(topLeft.direction, f.forward), glm::dot(bottomRight.direction, f.forward), kEps);
    EXPECT_LT(glm::dot(topLeft.direction, f.right), 0.0);
    EXPECT_GT(glm::dot(topLeft.direction, f.up), 0.0);
    // The picture at the target is viewHeightMm high.
    const double slope = glm::dot(topLeft.direction, f.up) / glm::dot(topLeft.direction, f.forward);
    EXPECT_NEAR(2.0 * slope * eyeDistanceMm(c), c.viewHeightMm, 1e-9);

    c.projection = Projection::Orthographic;
    const Ray a = pixelRay(c, 40, 30, {0.0, 0.0});
    const Ray b = pixelRay(c, 40, 30, {40.0, 30.0});
    expectNear(a.direction, b.direction);
    EXPECT_NEAR(glm::dot(b.origin - a.origin, cameraFrame(c).up), -c.viewHeightMm, 1e-9);
    EXPECT_NEAR(glm::dot(b.origin - a.origin, cameraFrame(c).right), c.viewHeightMm * 40.0 / 30.0, 1e-9);
}

TEST(CameraTest, TrackballOrbitsTheTargetAndFollowsThePointer) {
    const Camera c = frameVolume(headGeometry(), Projection::Perspective);
    const Camera same = trackball(c, {0.2, 0.1}, {0.2, 0.1});
    expectNear(cameraFrame(same).eye, cameraFrame(c).eye);
    // Dragging to the right turns the front of the scene to the right: the
    // eye moves toward the patient's right (-x) while up stays up.
    const Camera turned = trackball(c, {0.0, 0.0}, {0.5, 0.0});
    const CameraFrame f = cameraFrame(turned);
    EXPECT_NEAR(glm::length(f.eye - turned.target), eyeDistanceMm(c), 1e-9);
    expectNear(f.up, cameraFrame(c).up, 1e-9);
    EXPECT_LT(f.eye.x, c.target.x - 1.0);
    expectNear(turned.target, c.target);
}

TEST(CameraTest, PanZoomAndRollChangeOnlyWhatTheyName) {
    const Camera c = frameVolume(headGeometry(), Projection::Orthographic);
    const Camera zoomed = zoom(c, 2.0);
    EXPECT_NEAR(zoomed.viewHeightMm, c.viewHeightMm / 2.0, kEps);
    EXPECT_EQ(zoom(c, 0.0).viewHeightMm, c.viewHeightMm);
    EXPECT_EQ(zoom(c, -1.0).viewHeightMm, c.viewHeightMm);
    // The picture follows the pointer: panning right moves the target left.
    const Camera panned = pan(c, {0.5, 0.0}, 1.0);
    EXPECT_NEAR(panned.target.x - c.target.x, -0.25 * c.viewHeightMm, 1e-9);
    EXPECT_NEAR(panned.target.y, c.target.y, 1e-9);
    const Camera rolled = roll(c, 0.3);
    expectNear(cameraFrame(rolled).forward, cameraFrame(c).forward, 1e-9);
    EXPECT_NEAR(glm::dot(cameraFrame(rolled).up, cameraFrame(c).up), std::cos(0.3), 1e-9);
    // Counter-clockwise picture: the camera's up leans to the old right.
    EXPECT_GT(glm::dot(cameraFrame(rolled).up, cameraFrame(c).right), 0.0);
}

TEST(CameraTest, DirectionLettersNameTheDominantPatientDirectionsFirst) {
    struct Case {
        glm::dvec3 direction;
        const char* letters;
    };
    const Case cases[] = {
        {{1, 0, 0}, "L"},  {{-1, 0, 0}, "R"},    {{0, 1, 0}, "P"},   {{0, -1, 0}, "A"},    {{0, 0, 1}, "S"},
        {{0, 0, -1}, "I"}, {{1, -0.5, 0}, "LA"}, {{1, 0.2, 0}, "L"}, {{-0.3, 0, 1}, "SR"}, {{0, 0, 0}, ""},
    };
    for (const Case& c : cases) EXPECT_EQ(directionLetters(c.direction), c.letters);
}

TEST(CameraTest, SliceViewsFollowTheRadiologicalConvention) {
    struct Case {
        SliceOrientation orientation;
        const char* letters;  // left, right, top, bottom
    };
    const Case cases[] = {
        {SliceOrientation::Axial, "RLAP"}, {SliceOrientation::Coronal, "RLSI"}, {SliceOrientation::Sagittal, "APSI"}};
    const VolumeGeometry g = headGeometry();
    for (const Case& c : cases) {
        const EdgeLetters e = sliceEdgeLetters(c.orientation);
        EXPECT_EQ(e.left + e.right + e.top + e.bottom, c.letters) << toString(c.orientation);
        const SliceView v = frameSlice(g, c.orientation, volumeCentreLps(g));
        const SliceBasis b = sliceBasis(c.orientation);
        // Screen right is one pixel along basis.right, the centre is the centre.
        expectNear(slicePoint(v, 10, 10, {5.0, 5.0}), v.centreLps);
        expectNear(slicePoint(v, 10, 10, {6.0, 5.0}) - slicePoint(v, 10, 10, {5.0, 5.0}),
                   b.right * (v.viewHeightMm / 10.0));
        expectNear(glm::cross(b.right, b.up), b.normal);
    }
}

TEST(CameraTest, TextureCoordinatesPutVoxelCentresAtHalfTexels) {
    const VolumeGeometry g = headGeometry();
    const glm::dmat4 toLps = textureToLps(g);
    const glm::dvec3 firstCentre(toLps * glm::dvec4(0.5 / 64, 0.5 / 48, 0.5 / 32, 1.0));
    expectNear(firstCentre, {-20.0, 10.0, 5.0});
    const glm::dvec3 back(lpsToTexture(g) * glm::dvec4(firstCentre, 1.0));
    expectNear(back, {0.5 / 64, 0.5 / 48, 0.5 / 32}, 1e-12);
}

TEST(CameraTest, ViewerDirectionIsInMillimetresAlongTheVolumeAxes) {
    VolumeGeometry g = headGeometry();
    // A volume whose i axis runs to the patient's right (-x): the direction
    // to a viewer on the patient's left is -i in volume terms.
    g.voxelToLps[0] = glm::dvec4(-0.5, 0.0, 0.0, 0.0);
    Camera c = frameVolume(g, Projection::Orthographic);
    c = trackball(c, {0.0, 0.0}, {-1.0, 0.0});  // a quarter turn: looking from the left
    const glm::dvec3 d = viewerDirectionInVolume(g, c, volumeCentreLps(g));
    EXPECT_LT(d.x, -0.99);
    EXPECT_NEAR(glm::length(d), 1.0, 1e-9);
}

}  // namespace
}  // namespace volfocus

namespace volfocus {
namespace {

TEST(CameraTest, OrbitTurnsAboutTheWorldAxisThroughTheTarget) {
    const Camera c = frameVolume(makeAxisAlignedGeometry({8, 8, 8}, glm::dvec3(1.0)), Projection::Perspective);
    const Camera quarter = orbit(c, {0.0, 0.0, 1.0}, 0.5 * 3.14159265358979323846);
    const CameraFrame f = cameraFrame(quarter);
    EXPECT_NEAR(f.up.z, 1.0, 1e-9);
    EXPECT_NEAR(glm::length(f.eye - c.target), eyeDistanceMm(c), 1e-9);
    // A quarter turn about +z (right-hand rule) takes the eye from anterior
    // (-y) to the patient's left (+x), looking toward the right.
    EXPECT_GT(f.eye.x, c.target.x + 1.0);
    EXPECT_NEAR(f.forward.x, -1.0, 1e-9);
    EXPECT_EQ(orbit(c, glm::dvec3(0.0), 1.0).orientation, c.orientation);
}

}  // namespace
}  // namespace volfocus

namespace volfocus {
namespace {

TEST(CameraTest, ProjectionIsTheInverseOfThePixelRays) {
    const VolumeGeometry g = makeAxisAlignedGeometry({30, 20, 10}, {1.0, 1.5, 3.0});
    for (const Projection p : {Projection::Perspective, Projection::Orthographic}) {
        const Camera c = zoom(trackball(frameVolume(g, p), {0.1, 0.0}, {0.4, 0.3}), 1.5);
        for (const glm::dvec2 pixel : {glm::dvec2(3.5, 7.25), glm::dvec2(60.0, 1.0), glm::dvec2(32.0, 24.0)}) {
            const Ray r = pixelRay(c, 64, 48, pixel);
            const auto back = projectToScreen(c, 64, 48, r.origin + r.direction * 250.0);
            ASSERT_TRUE(back.has_value());
            EXPECT_NEAR(back->x, pixel.x, 1e-9);
            EXPECT_NEAR(back->y, pixel.y, 1e-9);
        }
    }
    const Camera c = frameVolume(g, Projection::Perspective);
    EXPECT_FALSE(projectToScreen(c, 64, 48, cameraFrame(c).eye - cameraFrame(c).forward).has_value());
    const SliceView v = frameSlice(g, SliceOrientation::Coronal, volumeCentreLps(g));
    const glm::dvec3 p = slicePoint(v, 40, 30, {12.5, 3.5});
    const glm::dvec2 s = sliceScreenPoint(v, 40, 30, p + sliceBasis(v.orientation).normal * 7.0);
    EXPECT_NEAR(s.x, 12.5, 1e-9);
    EXPECT_NEAR(s.y, 3.5, 1e-9);
}

}  // namespace
}  // namespace volfocus

namespace volfocus {
namespace {

struct PaneCase {
    const char* name;
    int width;
    int height;
    char limitingAxis;  // for the box below, about as wide, deep and high
};

// The body's box of the phantom-like head: 148 x 184 x 128 mm, off the
// volume's centre, in a volume tilted as a gantry tilt shears it.
TEST(CameraTest, FramingABoxFillsThePaneToTheMarginAtAnyAspectAndViewDirection) {
    VolumeGeometry g = makeAxisAlignedGeometry({200, 240, 64}, {0.8, 0.8, 2.0}, {-80.0, -90.0, -40.0});
    g.voxelToLps[1] = glm::dvec4(0.0, 0.8 * 0.948, -0.8 * 0.317, 0.0);  // columns tilted by 18.5 degrees
    const auto corners = voxelBoxCornersLps(g, {10, 5, 0}, {194, 234, 63});
    const PaneCase panes[] = {
        {"portrait 1:2", 360, 720, 'x'},
        {"square", 500, 500, 'y'},
        {"16:9", 1280, 720, 'y'},
        {"4:1", 1600, 400, 'y'},
    };
    constexpr double kMargin = 0.05;
    for (const Projection projection : {Projection::Orthographic, Projection::Perspective}) {
        for (const double turn : {0.0, 0.7, 2.0}) {
            const Camera start = orbit(orbit(frameVolume(g, projection), {0.0, 0.0, 1.0}, turn),
                                       cameraFrame(frameVolume(g, projection)).right, 0.3 * turn);
            for (const PaneCase& pane : panes) {
                SCOPED_TRACE(testing::Message() << toString(projection) << ", turned " << turn << ", " << pane.name);
                const double aspect = static_cast<double>(pane.width) / pane.height;
                const Camera c = frameBox(start, corners, aspect, kMargin);
                EXPECT_DOUBLE_EQ(glm::dot(cameraFrame(c).forward, cameraFrame(start).forward), 1.0);
                glm::dvec2 lo(1e9), hi(-1e9);
                for (const glm::dvec3& p : corners) {
                    const auto s = projectToScreen(c, pane.width, pane.height, p);
                    ASSERT_TRUE(s.has_value());
                    lo = glm::min(lo, *s);
                    hi = glm::max(hi, *s);
                }
                const glm::dvec2 size(pane.width, pane.height);
                const glm::dvec2 margin = kMargin * size;
                constexpr double kPixel = 1e-6;
                EXPECT_GE(lo.x, margin.x - kPixel);
                EXPECT_GE(lo.y, margin.y - kPixel);
                EXPECT_LE(hi.x, size.x - margin.x + kPixel);
                EXPECT_LE(hi.y, size.y - margin.y + kPixel);
                const bool touchesX = std::abs(lo.x - margin.x) < kPixel || std::abs(hi.x - size.x + margin.x) < kPixel;
                const bool touchesY = std::abs(lo.y - margin.y) < kPixel || std::abs(hi.y - size.y + margin.y) < kPixel;
                EXPECT_TRUE(touchesX || touchesY);
                if (turn == 0.0) {
                    // Seen from the front the box is 148 mm wide and, sheared by the
                    // tilt, 186 mm high.
                    EXPECT_EQ(touchesX ? 'x' : 'y', pane.limitingAxis);
                }
                if (projection == Projection::Orthographic) {
                    // Centred: both sides of the limiting axis touch.
                    EXPECT_NEAR(lo.x + hi.x, size.x, 1e-6);
                    EXPECT_NEAR(lo.y + hi.y, size.y, 1e-6);
                }
            }
        }
    }
}

TEST(CameraTest, FramingNothingOrInAPaneOfNoSizeKeepsTheCamera) {
    const Camera c = frameVolume(headGeometry(), Projection::Perspective);
    const std::array<glm::dvec3, 1> one{glm::dvec3(1.0)};
    EXPECT_EQ(frameBox(c, {}, 1.0).viewHeightMm, c.viewHeightMm);
    EXPECT_EQ(frameBox(c, one, 0.0).viewHeightMm, c.viewHeightMm);
    EXPECT_EQ(frameBox(c, one, 1.0, 0.6).viewHeightMm, c.viewHeightMm);
}

}  // namespace
}  // namespace volfocus
