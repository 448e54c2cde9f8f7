#include "core/Volume.h"

#include "core/Assert.h"
#include "core/Format.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>
#include <glm/matrix.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

std::size_t VolumeGeometry::voxelCount() const {
    return static_cast<std::size_t>(dimensions.x) * static_cast<std::size_t>(dimensions.y) *
           static_cast<std::size_t>(dimensions.z);
}

VolumeGeometry makeAxisAlignedGeometry(glm::ivec3 dimensions, glm::dvec3 spacingMm, glm::dvec3 originLps) {
    VolumeGeometry g;
    g.dimensions = dimensions;
    g.spacingMm = spacingMm;
    g.voxelToLps = glm::dmat4(1.0);
    g.voxelToLps[0][0] = spacingMm.x;
    g.voxelToLps[1][1] = spacingMm.y;
    g.voxelToLps[2][2] = spacingMm.z;
    g.voxelToLps[3] = glm::dvec4(originLps, 1.0);
    return g;
}

Result<void> validateGeometry(const VolumeGeometry& g) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        const int n = g.dimensions[a];
        if (n < 1 || n > kMaxVolumeDimension) {
            return Error{
                format("The volume has {} voxels along {}; it must have 1 to {}.", n, kAxis[a], kMaxVolumeDimension)};
        }
        const double s = g.spacingMm[a];
        if (!std::isfinite(s) || s <= 0.0) {
            return Error{format("The voxel spacing along {} is {} mm; it must be a positive number.", kAxis[a], s)};
        }
    }
    for (int c = 0; c < 4; ++c) {
        for (int r = 0; r < 4; ++r) {
            if (!std::isfinite(g.voxelToLps[c][r])) {
                return Error{"The voxel-to-patient matrix contains a value that is not finite."};
            }
        }
    }
    const glm::dmat3 linear(g.voxelToLps);
    for (int a = 0; a < 3; ++a) {
        const double length = glm::length(linear[a]);
        if (std::abs(length - g.spacingMm[a]) > 1e-4 * g.spacingMm[a]) {
            return Error{format("The voxel-to-patient matrix steps {} mm per voxel along {}, but the "
                                "spacing is {} mm.",
                                length, kAxis[a], g.spacingMm[a])};
        }
    }
    const double det = glm::determinant(linear);
    const double scale = g.spacingMm.x * g.spacingMm.y * g.spacingMm.z;
    if (std::abs(det) < 1e-6 * scale) {
        return Error{"The voxel-to-patient matrix is singular: its axes are (nearly) parallel."};
    }
    return success();
}

namespace {
// Written so that it vectorizes (see CMakeLists.txt): the 96 MB of a
// 512 x 512 x 183 case scan in a few milliseconds, where
// std::minmax_element's branchy walk took about 200 ms of every case load.
HuRange scanRange(std::span<const int16_t> v) {
    int16_t lo = v[0], hi = v[0];
    for (const int16_t x : v) {
        lo = x < lo ? x : lo;
        hi = x > hi ? x : hi;
    }
    return {lo, hi};
}
}  // namespace

Result<Volume> Volume::create(const VolumeGeometry& geometry, std::vector<int16_t> voxels) {
    auto owned = std::make_shared<std::vector<int16_t>>(std::move(voxels));
    std::span<const int16_t> view(*owned);
    return wrap(geometry, view, std::move(owned));
}

Result<Volume> Volume::wrap(const VolumeGeometry& geometry, std::span<const int16_t> voxels,
                            std::shared_ptr<const void> owner) {
    if (auto valid = validateGeometry(geometry); !valid) {
        return valid.error();
    }
    const std::size_t expected = geometry.voxelCount();
    if (voxels.size() != expected) {
        return Error{format("The volume has {} voxels of data, but its dimensions {} x {} x {} need {}.", voxels.size(),
                            geometry.dimensions.x, geometry.dimensions.y, geometry.dimensions.z, expected)};
    }
    return Volume(geometry, voxels, std::move(owner));
}

Volume::Volume(const VolumeGeometry& geometry, std::span<const int16_t> voxels, std::shared_ptr<const void> owner)
    : geometry_(geometry), owner_(std::move(owner)), voxels_(voxels) {
    range_ = scanRange(voxels_);
}

std::size_t Volume::index(int i, int j, int k) const {
    VOLFOCUS_ASSERT(i >= 0 && j >= 0 && k >= 0 && i < geometry_.dimensions.x && j < geometry_.dimensions.y &&
                        k < geometry_.dimensions.z,
                    "the voxel lies outside the volume; callers clamp to the dimensions first");
    const auto nx = static_cast<std::size_t>(geometry_.dimensions.x);
    const auto ny = static_cast<std::size_t>(geometry_.dimensions.y);
    return static_cast<std::size_t>(i) + nx * (static_cast<std::size_t>(j) + ny * static_cast<std::size_t>(k));
}

}  // namespace volfocus
