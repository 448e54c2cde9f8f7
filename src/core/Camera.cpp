#include "core/Camera.h"

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

namespace volfocus {

const char* toString(Projection projection) {
    return projection == Projection::Orthographic ? "orthographic" : "perspective";
}

glm::dmat4 textureToLps(const VolumeGeometry& g) {
    glm::dmat4 m = glm::scale(glm::dmat4(1.0), glm::dvec3(g.dimensions));
    m = glm::translate(glm::dmat4(1.0), glm::dvec3(-0.5)) * m;
    return g.voxelToLps * m;
}

glm::dmat4 lpsToTexture(const VolumeGeometry& g) { return glm::inverse(textureToLps(g)); }

glm::dvec3 viewerDirectionInVolume(const VolumeGeometry& g, const Camera& camera, glm::dvec3 pointLps) {
    const CameraFrame f = cameraFrame(camera);
    const glm::dvec3 towardViewer = camera.projection == Projection::Perspective ? f.eye - pointLps : -f.forward;
    // LPS -> voxel index steps -> millimetres along the volume's axes.
    const glm::dvec3 voxels = glm::inverse(glm::dmat3(g.voxelToLps)) * towardViewer;
    return voxels * g.spacingMm;
}

glm::dvec3 volumeCentreLps(const VolumeGeometry& g) {
    return glm::dvec3(textureToLps(g) * glm::dvec4(0.5, 0.5, 0.5, 1.0));
}

double volumeRadiusMm(const VolumeGeometry& g) {
    const glm::dmat4 m = textureToLps(g);
    const glm::dvec3 c = volumeCentreLps(g);
    double r = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 t((corner & 1) ? 1.0 : 0.0, (corner & 2) ? 1.0 : 0.0, (corner & 4) ? 1.0 : 0.0, 1.0);
        r = std::max(r, glm::length(glm::dvec3(m * t) - c));
    }
    return r;
}

Camera frameVolume(const VolumeGeometry& geometry, Projection projection) {
    Camera c;
    c.projection = projection;
    c.target = volumeCentreLps(geometry);
    c.sceneRadiusMm = volumeRadiusMm(geometry);
    c.viewHeightMm = 2.0 * c.sceneRadiusMm;
    // Camera axes in world: right = +x (L), up = +z (S), back = -y (A): the
    // eye sits anterior of the patient.
    const glm::dmat3 axes(glm::dvec3(1.0, 0.0, 0.0), glm::dvec3(0.0, 0.0, 1.0), glm::dvec3(0.0, -1.0, 0.0));
    c.orientation = glm::quat_cast(axes);
    return c;
}

std::array<glm::dvec3, 8> voxelBoxCornersLps(const VolumeGeometry& g, glm::ivec3 lo, glm::ivec3 hi) {
    std::array<glm::dvec3, 8> corners;
    for (std::size_t c = 0; c < corners.size(); ++c) {
        const glm::dvec3 v((c & 1) ? hi.x + 0.5 : lo.x - 0.5, (c & 2) ? hi.y + 0.5 : lo.y - 0.5,
                           (c & 4) ? hi.z + 0.5 : lo.z - 0.5);
        corners[c] = glm::dvec3(g.voxelToLps * glm::dvec4(v, 1.0));
    }
    return corners;
}

Camera frameBox(const Camera& camera, std::span<const glm::dvec3> points, double aspect, double margin) {
    if (points.empty() || !(aspect > 0.0) || !std::isfinite(aspect) || !(margin >= 0.0 && margin <= 0.45))
        return camera;
    glm::dvec3 lo = points[0];
    glm::dvec3 hi = points[0];
    for (const glm::dvec3& p : points) {
        lo = glm::min(lo, p);
        hi = glm::max(hi, p);
    }
    Camera c = camera;
    c.target = 0.5 * (lo + hi);
    const CameraFrame f = cameraFrame(c);
    // The picture's half extents (normalized device units) the points may use.
    const double inner = 1.0 - 2.0 * margin;
    if (camera.projection == Projection::Orthographic) {
        double halfHeight = 0.0;
        for (const glm::dvec3& p : points) {
            const glm::dvec3 d = p - c.target;
            halfHeight = std::max(
                {halfHeight, std::abs(glm::dot(d, f.right)) / (inner * aspect), std::abs(glm::dot(d, f.up)) / inner});
        }
        if (halfHeight > 0.0) c.viewHeightMm = 2.0 * halfHeight;
        return c;
    }
    // A point at (x, y) across and z along the view from the target is in
    // the picture when |x| <= inner * t * aspect * (z + eye distance), and
    // likewise for y: each gives the least eye distance that shows it.
    const double t = std::tan(0.5 * c.fieldOfViewY);
    double distance = 0.0;
    double nearest = 0.0;  // the eye must stay in front of every point
    for (const glm::dvec3& p : points) {
        const glm::dvec3 d = p - c.target;
        const double z = glm::dot(d, f.forward);
        distance = std::max({distance, std::abs(glm::dot(d, f.right)) / (inner * t * aspect) - z,
                             std::abs(glm::dot(d, f.up)) / (inner * t) - z});
        nearest = std::max(nearest, -z);
    }
    distance = std::max(distance, nearest + 1.0);
    c.viewHeightMm = 2.0 * distance * t;
    return c;
}

double eyeDistanceMm(const Camera& c) {
    if (c.projection == Projection::Perspective) {
        return 0.5 * c.viewHeightMm / std::tan(0.5 * c.fieldOfViewY);
    }
    // Orthographic: any point behind the scene; rays start there.
    return 2.0 * c.sceneRadiusMm + 1.0;
}

CameraFrame cameraFrame(const Camera& c) {
    const glm::dquat q = glm::normalize(c.orientation);
    CameraFrame f;
    f.right = q * glm::dvec3(1.0, 0.0, 0.0);
    f.up = q * glm::dvec3(0.0, 1.0, 0.0);
    f.forward = q * glm::dvec3(0.0, 0.0, -1.0);
    f.eye = c.target - f.forward * eyeDistanceMm(c);
    return f;
}

glm::dvec2 imagePlaneHalfExtent(const Camera& c, int width, int height) {
    const double aspect = static_cast<double>(width) / static_cast<double>(height);
    const double halfHeight =
        c.projection == Projection::Perspective ? std::tan(0.5 * c.fieldOfViewY) : 0.5 * c.viewHeightMm;
    return {halfHeight * aspect, halfHeight};
}

Ray pixelRay(const Camera& c, int width, int height, glm::dvec2 point) {
    const CameraFrame f = cameraFrame(c);
    const glm::dvec2 half = imagePlaneHalfExtent(c, width, height);
    const double sx = 2.0 * point.x / width - 1.0;
    const double sy = 1.0 - 2.0 * point.y / height;
    Ray r;
    if (c.projection == Projection::Perspective) {
        r.origin = f.eye;
        r.direction = glm::normalize(f.forward + f.right * (sx * half.x) + f.up * (sy * half.y));
    } else {
        r.origin = f.eye + f.right * (sx * half.x) + f.up * (sy * half.y);
        r.direction = f.forward;
    }
    return r;
}

std::optional<glm::dvec2> projectToScreen(const Camera& c, int width, int height, glm::dvec3 p) {
    const CameraFrame f = cameraFrame(c);
    const glm::dvec2 half = imagePlaneHalfExtent(c, width, height);
    const glm::dvec3 v = p - f.eye;
    const double depth = glm::dot(v, f.forward);
    double sx = 0.0, sy = 0.0;
    if (c.projection == Projection::Perspective) {
        if (!(depth > 1e-9)) return std::nullopt;
        sx = glm::dot(v, f.right) / depth / half.x;
        sy = glm::dot(v, f.up) / depth / half.y;
    } else {
        sx = glm::dot(v, f.right) / half.x;
        sy = glm::dot(v, f.up) / half.y;
    }
    return glm::dvec2((sx + 1.0) * 0.5 * width, (1.0 - sy) * 0.5 * height);
}

glm::dvec2 sliceScreenPoint(const SliceView& view, int width, int height, glm::dvec3 p) {
    const SliceBasis b = sliceBasis(view.orientation);
    const double pixelsPerMm = height / view.viewHeightMm;
    const glm::dvec3 d = p - view.centreLps;
    return {0.5 * width + glm::dot(d, b.right) * pixelsPerMm, 0.5 * height - glm::dot(d, b.up) * pixelsPerMm};
}

namespace {
// Shoemake's arcball: a screen point on the unit sphere (or its rim).
glm::dvec3 arcballPoint(glm::dvec2 p) {
    const double d = glm::dot(p, p);
    if (d <= 1.0) return {p.x, p.y, std::sqrt(1.0 - d)};
    return glm::dvec3(p / std::sqrt(d), 0.0);
}
}  // namespace

Camera trackball(const Camera& camera, glm::dvec2 from, glm::dvec2 to) {
    const glm::dvec3 a = arcballPoint(from);
    const glm::dvec3 b = arcballPoint(to);
    const glm::dvec3 axis = glm::cross(a, b);
    const double axisLength = glm::length(axis);
    if (!(axisLength > 1e-12)) return camera;
    const double angle = std::atan2(axisLength, glm::dot(a, b));
    // Dragging turns the scene with the pointer, so the camera turns the other way.
    Camera c = camera;
    const glm::dquat turn = glm::angleAxis(-angle, axis / axisLength);
    c.orientation = glm::normalize(camera.orientation * turn);
    return c;
}

Camera pan(const Camera& camera, glm::dvec2 delta, double aspect) {
    const CameraFrame f = cameraFrame(camera);
    Camera c = camera;
    // The picture follows the pointer, so the target moves the other way.
    c.target -= f.right * (0.5 * delta.x * camera.viewHeightMm * aspect) + f.up * (0.5 * delta.y * camera.viewHeightMm);
    return c;
}

Camera zoom(const Camera& camera, double factor) {
    Camera c = camera;
    if (factor > 0.0 && std::isfinite(factor)) c.viewHeightMm = camera.viewHeightMm / factor;
    return c;
}

Camera roll(const Camera& camera, double angleRadians) {
    Camera c = camera;
    // About the camera's +z (toward the viewer): counter-clockwise turns the
    // picture counter-clockwise, so the camera rolls the other way.
    c.orientation = glm::normalize(camera.orientation * glm::angleAxis(-angleRadians, glm::dvec3(0.0, 0.0, 1.0)));
    return c;
}

Camera orbit(const Camera& camera, glm::dvec3 axis, double angleRadians) {
    const double length = glm::length(axis);
    if (!(length > 0.0)) return camera;
    Camera c = camera;
    c.orientation = glm::normalize(glm::angleAxis(angleRadians, axis / length) * camera.orientation);
    return c;
}

std::string directionLetters(glm::dvec3 d) {
    static constexpr char kPositive[] = {'L', 'P', 'S'};
    static constexpr char kNegative[] = {'R', 'A', 'I'};
    std::array<std::pair<double, char>, 3> parts;
    double largest = 0.0;
    for (int a = 0; a < 3; ++a) {
        parts[static_cast<std::size_t>(a)] = {std::abs(d[a]), d[a] >= 0.0 ? kPositive[a] : kNegative[a]};
        largest = std::max(largest, std::abs(d[a]));
    }
    std::sort(parts.begin(), parts.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    std::string letters;
    // Components under a quarter of the dominant one (about 14 degrees) are
    // left out, as scanner consoles do.
    for (const auto& [size, letter] : parts) {
        if (largest > 0.0 && size >= 0.25 * largest) letters += letter;
    }
    return letters;
}

EdgeLetters edgeLetters(glm::dvec3 right, glm::dvec3 up) {
    return {directionLetters(-right), directionLetters(right), directionLetters(up), directionLetters(-up)};
}

SliceBasis sliceBasis(SliceOrientation o) {
    switch (o) {
    case SliceOrientation::Axial:  // from the feet: normal toward the viewer is -S
        return {{1.0, 0.0, 0.0}, {0.0, -1.0, 0.0}, {0.0, 0.0, -1.0}};
    case SliceOrientation::Coronal:  // from the front: toward the viewer is A (-y)
        return {{1.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, {0.0, -1.0, 0.0}};
    case SliceOrientation::Sagittal:  // from the patient's left: toward the viewer is +x
        return {{0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, {1.0, 0.0, 0.0}};
    }
    return {};
}

SliceView frameSlice(const VolumeGeometry& geometry, SliceOrientation orientation, glm::dvec3 centreLps) {
    const SliceBasis b = sliceBasis(orientation);
    const glm::dmat4 m = textureToLps(geometry);
    double extent = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const glm::dvec4 t((corner & 1) ? 1.0 : 0.0, (corner & 2) ? 1.0 : 0.0, (corner & 4) ? 1.0 : 0.0, 1.0);
        const glm::dvec3 p = glm::dvec3(m * t) - centreLps;
        extent = std::max({extent, std::abs(glm::dot(p, b.right)), std::abs(glm::dot(p, b.up))});
    }
    return {orientation, centreLps, 2.0 * extent};
}

glm::dvec3 slicePoint(const SliceView& view, int width, int height, glm::dvec2 point) {
    const SliceBasis b = sliceBasis(view.orientation);
    const double mmPerPixel = view.viewHeightMm / height;
    const double x = (point.x - 0.5 * width) * mmPerPixel;
    const double y = (0.5 * height - point.y) * mmPerPixel;
    return view.centreLps + b.right * x + b.up * y;
}

EdgeLetters sliceEdgeLetters(SliceOrientation orientation) {
    const SliceBasis b = sliceBasis(orientation);
    return edgeLetters(b.right, b.up);
}

}  // namespace volfocus
