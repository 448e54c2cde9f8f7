#pragma once
// How screen pixels map into the patient, for the 3D view (orthographic or
// perspective camera orbiting a target) and for the slice views (a plane
// through the patient in the radiological convention). Plain data and free
// functions; the GPU renderer and the CPU reference renderer both build
// their rays from pixelRay, so they see the same scene.
//
// World space is patient LPS millimetres (DICOM's patient coordinate system:
// +x to the patient's left, +y posterior, +z superior).

#include "core/SliceOrientation.h"
#include "core/Volume.h"

#include <glm/gtc/quaternion.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <array>
#include <optional>
#include <span>
#include <string>

namespace volfocus {

enum class Projection { Orthographic, Perspective };

const char* toString(Projection projection);

struct Camera {
    Projection projection = Projection::Perspective;
    glm::dvec3 target{0.0};  // LPS mm; rotation orbits it, zoom keeps it still
    // Camera-to-world rotation: the camera looks along its -z, up is its +y.
    glm::dquat orientation{1.0, 0.0, 0.0, 0.0};
    double viewHeightMm = 250.0;   // height of the visible picture at the target
    double fieldOfViewY = 0.5;     // radians, perspective only
    double sceneRadiusMm = 200.0;  // bounds what the camera must keep in front of it
};

struct CameraFrame {
    glm::dvec3 eye{0.0};
    glm::dvec3 forward{0.0, 0.0, -1.0};
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, 1.0, 0.0};
};

struct Ray {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0, 0.0, -1.0};  // unit length
};

// Looks at the volume from the front (anterior), superior up, so the
// patient's left is on screen right, with the whole volume in view.
Camera frameVolume(const VolumeGeometry& geometry, Projection projection);

glm::dvec3 volumeCentreLps(const VolumeGeometry& geometry);
double volumeRadiusMm(const VolumeGeometry& geometry);

// The 8 corners in LPS of the voxels minVoxel..maxVoxel (inclusive indices),
// out to the voxels' outer faces: a box that is oblique in LPS when the
// volume is (gantry tilt, oblique slices).
std::array<glm::dvec3, 8> voxelBoxCornersLps(const VolumeGeometry& geometry, glm::ivec3 minVoxel, glm::ivec3 maxVoxel);

// The camera aimed at the centre of the points' bounding box and zoomed so
// that the points, as projected, fill a pane of width / height `aspect` up
// to `marginFraction` of the pane's width and height on each side: the
// points touch that margin along the axis that limits (both sides for an
// orthographic camera; the nearer side may reach it first in perspective)
// and lie inside it along the other. The view direction, projection and
// field of view stay; viewHeightMm changes (for a perspective camera that
// is the eye's distance). Unchanged when there are no points or the aspect
// or margin make no pane (aspect <= 0, margin outside 0..0.45).
// For the body mask's box (core/BodyMask.h) through voxelBoxCornersLps.
Camera frameBox(const Camera& camera, std::span<const glm::dvec3> pointsLps, double aspect,
                double marginFraction = 0.05);

// The eye (for orthographic cameras: a point on the axis behind the whole
// scene) and the unit axes of the camera in world space.
CameraFrame cameraFrame(const Camera& camera);

// Distance from the eye to the target.
double eyeDistanceMm(const Camera& camera);

// Ray through the screen point (x, y) of a width x height image; (0, 0) is
// the top-left corner of the top-left pixel, so pixel centres are at +0.5.
Ray pixelRay(const Camera& camera, int width, int height, glm::dvec2 point);

// The screen point (pixels, (0, 0) top-left) where a world point appears:
// the inverse of pixelRay. Empty for points at or behind the eye.
std::optional<glm::dvec2> projectToScreen(const Camera& camera, int width, int height, glm::dvec3 pointLps);

// Half extents of the image plane at unit distance (perspective) or in mm
// (orthographic): what the shader multiplies its normalized device
// coordinates by.
glm::dvec2 imagePlaneHalfExtent(const Camera& camera, int width, int height);

// Interaction, in normalized device coordinates (-1..1, y up).
// Arcball rotation about the target taking screen point `from` to `to`.
Camera trackball(const Camera& camera, glm::dvec2 from, glm::dvec2 to);
// Moves the target with the picture: `delta` in normalized device units.
Camera pan(const Camera& camera, glm::dvec2 delta, double aspect);
// factor > 1 magnifies (shows a smaller part of the scene).
Camera zoom(const Camera& camera, double factor);
// Rotates about the viewing axis, counter-clockwise on screen for angle > 0.
Camera roll(const Camera& camera, double angleRadians);

// Turns the camera about the world axis `axis` through the target (a
// turntable orbit for benchmarks and playback: the patient's superior axis).
Camera orbit(const Camera& camera, glm::dvec3 axis, double angleRadians);

// Letters naming the patient direction of a world vector: "L", "P", "S",
// or combinations such as "LA" for oblique vectors (dominant first).
std::string directionLetters(glm::dvec3 directionLps);

struct EdgeLetters {
    std::string left, right, top, bottom;
};

EdgeLetters edgeLetters(glm::dvec3 screenRightLps, glm::dvec3 screenUpLps);

struct SliceView {
    SliceOrientation orientation = SliceOrientation::Axial;
    glm::dvec3 centreLps{0.0};  // the point shown at the centre of the image
    double viewHeightMm = 250.0;
};

struct SliceBasis {
    glm::dvec3 right{1.0, 0.0, 0.0};
    glm::dvec3 up{0.0, -1.0, 0.0};
    glm::dvec3 normal{0.0, 0.0, 1.0};  // toward the viewer
};

SliceBasis sliceBasis(SliceOrientation orientation);

// The slice through `centreLps`, showing the whole cross-section of the volume.
SliceView frameSlice(const VolumeGeometry& geometry, SliceOrientation orientation, glm::dvec3 centreLps);

// The patient point under screen point (x, y), pixel centres at +0.5.
glm::dvec3 slicePoint(const SliceView& view, int width, int height, glm::dvec2 point);

// The screen point of a patient point on a slice view (its component along
// the slice normal is ignored): the inverse of slicePoint.
glm::dvec2 sliceScreenPoint(const SliceView& view, int width, int height, glm::dvec3 pointLps);

EdgeLetters sliceEdgeLetters(SliceOrientation orientation);

// The direction from a patient point to the viewer, in millimetres along
// the volume's own axes (what makeFocusContext takes as focusToViewerMm):
// toward the eye for perspective, against the view direction for
// orthographic cameras.
glm::dvec3 viewerDirectionInVolume(const VolumeGeometry& geometry, const Camera& camera, glm::dvec3 pointLps);

// Voxel index (i, j, k) -> normalized texture coordinate and back: texel
// centres at (i + 0.5) / n, as a GPU samples them.
glm::dmat4 textureToLps(const VolumeGeometry& geometry);
glm::dmat4 lpsToTexture(const VolumeGeometry& geometry);

}  // namespace volfocus
