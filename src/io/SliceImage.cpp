#include "io/SliceImage.h"

#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::io {

namespace {

// Screen right, screen down and the slice normal as LPS directions.
struct PlaneAxes {
    glm::dvec3 right;
    glm::dvec3 down;
    glm::dvec3 normal;
};

PlaneAxes planeAxes(SliceOrientation orientation) {
    switch (orientation) {
    case SliceOrientation::Axial: return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    case SliceOrientation::Coronal: return {{1, 0, 0}, {0, 0, -1}, {0, 1, 0}};
    case SliceOrientation::Sagittal: return {{0, 1, 0}, {0, 0, -1}, {1, 0, 0}};
    }
    return {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
}

// The volume axis closest to an LPS direction, and whether it runs against it.
struct VolumeAxis {
    int axis = 0;
    bool flipped = false;
};

VolumeAxis closestAxis(const glm::dmat3& linear, glm::dvec3 direction, int exclude1, int exclude2) {
    VolumeAxis best;
    double bestCos = -1.0;
    for (int a = 0; a < 3; ++a) {
        if (a == exclude1 || a == exclude2) continue;
        const glm::dvec3 column = linear[a] / std::sqrt(glm::dot(linear[a], linear[a]));
        const double c = glm::dot(column, direction);
        if (std::abs(c) > bestCos) {
            bestCos = std::abs(c);
            best = {a, c < 0.0};
        }
    }
    return best;
}

// The volume axes closest to an orientation's PlaneAxes.
struct ScreenAxes {
    VolumeAxis right;
    VolumeAxis down;
    VolumeAxis normal;
};

ScreenAxes screenAxes(const Volume& volume, SliceOrientation orientation) {
    const glm::dmat3 linear(volume.geometry().voxelToLps);
    const PlaneAxes p = planeAxes(orientation);
    ScreenAxes axes;
    axes.normal = closestAxis(linear, p.normal, -1, -1);
    axes.right = closestAxis(linear, p.right, axes.normal.axis, -1);
    axes.down = closestAxis(linear, p.down, axes.normal.axis, axes.right.axis);
    return axes;
}

std::uint8_t grey(const WindowRamp& window, int hu) {
    return static_cast<std::uint8_t>(std::lround(255.0 * rampValue(window, hu)));
}

int indexAlong(const VolumeAxis& axis, int n, int i) { return axis.flipped ? n - 1 - i : i; }

}  // namespace

Image renderSlice(const Volume& volume, SliceOrientation orientation, double position, const WindowRamp& window) {
    const ScreenAxes axes = screenAxes(volume, orientation);
    const glm::ivec3 n = volume.dimensions();
    const int width = n[axes.right.axis];
    const int height = n[axes.down.axis];
    const int depth = n[axes.normal.axis];
    const int slice =
        indexAlong(axes.normal, depth, std::clamp(static_cast<int>(std::floor(position * depth)), 0, depth - 1));
    Image image = Image::blank(width, height, 1);
    glm::ivec3 voxel;
    voxel[axes.normal.axis] = slice;
    for (int y = 0; y < height; ++y) {
        voxel[axes.down.axis] = indexAlong(axes.down, height, y);
        std::uint8_t* row = image.row(y);
        for (int x = 0; x < width; ++x) {
            voxel[axes.right.axis] = indexAlong(axes.right, width, x);
            row[x] = grey(window, volume.at(voxel.x, voxel.y, voxel.z));
        }
    }
    return image;
}

Image renderThumbnail(const Volume& volume, SliceOrientation orientation, double position, const WindowRamp& window,
                      int maxSide) {
    const Image full = renderSlice(volume, orientation, position, window);
    const ScreenAxes axes = screenAxes(volume, orientation);
    const double widthMm = full.width * volume.spacingMm()[axes.right.axis];
    const double heightMm = full.height * volume.spacingMm()[axes.down.axis];
    const double scale = static_cast<double>(std::max(maxSide, 1)) / std::max(widthMm, heightMm);
    const int w = std::max(1, static_cast<int>(std::lround(widthMm * scale)));
    const int h = std::max(1, static_cast<int>(std::lround(heightMm * scale)));
    Image thumb = Image::blank(w, h, 1);
    for (int y = 0; y < h; ++y) {
        const int y0 = y * full.height / h;
        const int y1 = std::max(y0 + 1, (y + 1) * full.height / h);
        for (int x = 0; x < w; ++x) {
            const int x0 = x * full.width / w;
            const int x1 = std::max(x0 + 1, (x + 1) * full.width / w);
            int sum = 0;
            for (int sy = y0; sy < y1; ++sy)
                for (int sx = x0; sx < x1; ++sx) sum += full.row(sy)[sx];
            thumb.row(y)[x] = static_cast<std::uint8_t>(sum / ((y1 - y0) * (x1 - x0)));
        }
    }
    return thumb;
}

}  // namespace volfocus::io
