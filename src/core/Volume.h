#pragma once
// A CT volume as the viewer holds it: Hounsfield units in int16, x fastest,
// then y, then z, with the geometry that places every voxel in the patient.

#include "core/Result.h"

#include <glm/mat4x4.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

namespace volfocus {

struct VolumeGeometry {
    glm::ivec3 dimensions{0};   // voxels along x, y, z
    glm::dvec3 spacingMm{1.0};  // centre-to-centre distance of voxels, mm
    // Voxel index (i, j, k, 1) -> patient LPS millimetres. Its first three
    // columns have the lengths of spacingMm.
    glm::dmat4 voxelToLps{1.0};

    std::size_t voxelCount() const;
    // Size of the volume along each axis, voxel edge to voxel edge.
    glm::dvec3 extentMm() const { return glm::dvec3(dimensions) * spacingMm; }
};

// An axis-aligned geometry with the given spacing and origin (the LPS
// position of voxel 0).
VolumeGeometry makeAxisAlignedGeometry(glm::ivec3 dimensions, glm::dvec3 spacingMm,
                                       glm::dvec3 originLps = glm::dvec3(0.0));

// Checks everything a consumer relies on: positive dimensions of at most
// kMaxVolumeDimension, finite positive spacing, an invertible finite matrix
// whose columns agree with the spacing.
Result<void> validateGeometry(const VolumeGeometry& geometry);

inline constexpr int kMaxVolumeDimension = 8192;

struct HuRange {
    int16_t min = 0;
    int16_t max = 0;
};

class Volume {
public:
    // Takes ownership of the voxels.
    static Result<Volume> create(const VolumeGeometry& geometry, std::vector<int16_t> voxels);
    // Views voxels owned elsewhere (a memory-mapped volume.raw); `owner`
    // keeps that memory alive for as long as any copy of the Volume lives.
    static Result<Volume> wrap(const VolumeGeometry& geometry, std::span<const int16_t> voxels,
                               std::shared_ptr<const void> owner);

    const VolumeGeometry& geometry() const { return geometry_; }
    glm::ivec3 dimensions() const { return geometry_.dimensions; }
    glm::dvec3 spacingMm() const { return geometry_.spacingMm; }
    std::span<const int16_t> voxels() const { return voxels_; }
    HuRange huRange() const { return range_; }

    // Unchecked: i, j, k must lie inside the dimensions.
    std::size_t index(int i, int j, int k) const;
    int16_t at(int i, int j, int k) const { return voxels_[index(i, j, k)]; }

private:
    Volume(const VolumeGeometry& geometry, std::span<const int16_t> voxels, std::shared_ptr<const void> owner);

    VolumeGeometry geometry_;
    std::shared_ptr<const void> owner_;
    std::span<const int16_t> voxels_;
    HuRange range_;
};

}  // namespace volfocus
