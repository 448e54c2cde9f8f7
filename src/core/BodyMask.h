#pragma once
// The patient's body in a CT volume, found once on the loading thread, so
// that the 3D view and its empty-space map can hide what lies outside it:
// the table, the head holder, cables, noise in the air. The slice views
// always show everything. For CT only: the threshold is in Hounsfield units,
// so the caller decides (from the modality) whether a volume gets a mask.
//
// Never removing anatomy comes first; every step errs on keeping:
//  1. threshold at thresholdHu, on cells of about cellMm (a cell holds the
//     body if any of its voxels does, so nothing thin is lost), and fill
//     the holes (step 5) so that air inside cannot split the body in 2;
//  2. erode by separationMm: this breaks bridges and pulls apart bodies
//     that touch. Two round or flat bodies that touch are joined over a
//     patch where the air between them is thinner than a cell; the erosion
//     must reach past that patch's rim (for a head of 60 mm curvature sunk
//     1.5 mm into a flat cushion, about 20 mm away), hence 20 mm;
//  3. the largest 6-connected component of what is left is the body's core;
//  4. the core and every other eroded component grow back into the
//     thresholded cells, the nearest (geodesically) claiming each cell. The
//     body's core starts a few mm ahead, so that at a contact its skin never
//     goes to the cushion, and it reaches thin structures without a core of
//     their own (ears, the nose, a thin holder shell) up to reclaimMm
//     beyond the depth the erosion took;
//  5. holes are filled in every slice along each axis (sinuses, airways,
//     the mouth), which also fills every enclosed cavity in 3D;
//  6. the result grows by marginMm, so that skin and partial-volume edges
//     below the threshold stay inside.
//
// A body of separate parts (arms beside a trunk) keeps only the part with
// the largest core. A cushion of tissue-like HU that the head sinks deeper
// into, or one moulded to the head, cannot be told from the scalp and stays
// visible; so does a thin shell near the body (within reclaimMm).
//
// One core, shared with other work (load 2 to 4 on 2 cores): 0.35 to 0.6 s
// for the full phantom (512 x 512 x 183), 0.2 s for phantom-tilt; the
// regrowth (step 4) is the largest part.

#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <cstdint>
#include <vector>

namespace volfocus {

struct BodyMaskParams {
    double thresholdHu = -500.0;  // between air (-1000) and fat (-100)
    double separationMm = 20.0;
    double reclaimMm = 80.0;  // phantom-tilt's zygomatic arches need 30 to 50
    double marginMm = 5.0;
    // The mask's resolution: the largest whole number of voxels per axis that
    // fits in cellMm (at least one). 2 mm: 1.5 M cells for 512 x 512 x 183.
    double cellMm = 2.0;
    // Threads for the steps done slice by slice or line by line (1, 5, 6
    // and the erosion's distances; 0: every available core,
    // core/ParallelFor.h); the regrowth (4) runs on one. The mask is the
    // same, byte for byte, for any number. 1 by default: the kiosk finds
    // the mask on its loading thread beside the render thread; the importer
    // (io/DicomCaseImport.h) asks for every core.
    int threads = 1;
};

struct BodyMask {
    glm::ivec3 dimensions{0};  // the volume's, in voxels
    glm::ivec3 cellVoxels{1};  // voxels per cell along each axis
    glm::ivec3 cells{0};       // ceil(dimensions / cellVoxels)
    // Per cell, x fastest as the volume's voxels: 1 shown, 0 hidden. Cells,
    // not voxels: 1.5 MB instead of 48 for the full phantom, small enough to
    // be a texture beside the volume's.
    std::vector<std::uint8_t> inside;
    std::int64_t outsideVoxels = 0;  // voxels of the volume in hidden cells
    // False when nothing of a body was found (all air, or nothing thicker
    // than 2 x separationMm): then nothing is hidden.
    bool bodyFound = false;
    // The body before the margin, as an inclusive voxel box to the cell; the
    // whole volume when no body was found.
    glm::ivec3 boundsMin{0};
    glm::ivec3 boundsMax{-1};

    bool insideVoxel(glm::ivec3 voxel) const;
};

Result<BodyMask> computeBodyMask(const Volume& volume, const BodyMaskParams& params = {});

// One byte per voxel, x fastest, in the volume's order: for a caller that
// samples the mask at the voxels' own resolution.
std::vector<std::uint8_t> voxelMask(const BodyMask& mask);

}  // namespace volfocus
