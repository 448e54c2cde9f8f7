#pragma once
// A deterministic synthetic CT angiography of the head: the case every test
// and demo can use without patient data. Air outside, scalp, a skull with
// outer table, diploe and inner table, brain, a skull base with a sphenoid
// sinus and an anterior clinoid process, contrast-filled arteries forming a
// simplified circle of Willis, and a small saccular aneurysm at the
// ICA-ophthalmic bifurcation a few millimetres above the clinoid bone (a
// paraclinoid aneurysm, the hard case of the thesis: vessel next to bone).
// With onCouch (the "noisy" phantom) the head lies as a patient's does: in a
// foam head holder on the scanner's couch, the neck reaching the volume's
// inferior edge, under a thin-slice CTA's noise.
//
// The anatomy is defined in millimetres, so every size shows the same head:
// only the sampling changes. Edges carry partial-volume blur (each voxel
// gets the fraction of it that a structure covers, to first order) and the
// voxels get reproducible noise from a counter-based hash of their index.

#include "core/FocusRegion.h"
#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec3.hpp>

#include <array>

#include <cstdint>
#include <string_view>

namespace volfocus {

enum class CtaPhantomSize {
    Tiny,   //  64 x  64 x  48, for quick unit tests
    Small,  // 128 x 128 x  96, for tests
    Full,   // 512 x 512 x 183, like the thesis' small-aneurysm case
    // Full on the couch with a CTA's noise: as hard as a patient's head for
    // empty-space skipping and the body mask, which the clean phantom's
    // empty air flatters.
    Noisy,
};

struct CtaPhantomParams {
    glm::ivec3 dimensions{128, 128, 96};
    // The box imaged, voxel edge to voxel edge; spacing = extent / dimensions,
    // anisotropic as a real CTA (thin pixels, thicker slices).
    glm::dvec3 extentMm{230.0, 230.0, 128.0};
    double noiseHu = 8.0;  // standard deviation of the added noise; 0 for none
    std::uint64_t seed = 1;
    // What a patient's CT holds besides the head: a curved carbon-fibre couch
    // and a foam head holder cup behind the head (the patient supine), both
    // for the body mask to hide, and the soft tissue of the neck down to the
    // volume's inferior edge.
    bool onCouch = false;
};

CtaPhantomParams ctaPhantomParams(CtaPhantomSize size);
// "tiny", "small", "full" or "noisy".
Result<CtaPhantomSize> parseCtaPhantomSize(std::string_view name);

// Reference values of the tissues, in HU, before noise and blur.
struct CtaPhantomHu {
    static constexpr double air = -1000.0;
    static constexpr double softTissue = 40.0;
    static constexpr double brain = 35.0;
    static constexpr double corticalBone = 1750.0;  // outer and inner table
    static constexpr double diploe = 750.0;
    static constexpr double skullBase = 1300.0;
    static constexpr double sinusAir = -900.0;
    static constexpr double aneurysm = 380.0;
    static constexpr double fat = -100.0;  // under the skin of the neck
    // onCouch: the couch's carbon-fibre skins around a rigid foam core, the
    // holder's foam pad and its plastic shell. The pad stays below the body
    // mask's threshold (-500 HU) by more than 5 noise deviations, as real
    // pads do, so it does not join the head to the shell.
    static constexpr double couchSkin = 250.0;
    static constexpr double couchCore = -900.0;
    static constexpr double holderFoam = -750.0;
    static constexpr double holderShell = 100.0;
};

struct CtaPhantom {
    Volume volume;
    // Continuous voxel index of the aneurysm centre (voxel i's centre is i).
    glm::dvec3 aneurysmCentreVoxel{0.0};
    glm::dvec3 aneurysmCentreLps{0.0};
    double aneurysmRadiusMm = 0.0;
    // The neck as the axial slice through the dome's centre shows it: the
    // two points where the dome's outline meets its parent artery's, the
    // corners a neck is measured between.
    std::array<glm::dvec3, 2> aneurysmNeckLps{};
    // A focus region around the aneurysm, large enough to hold its parent
    // vessel and the nearby bone.
    FocusRegion defaultFocus;
};

// The volume's patient geometry is axis aligned: i runs to the patient's
// left, j to posterior, k to superior (an axial series), and LPS (0, 0, 0) is
// the centre of the circle of Willis.
Result<CtaPhantom> makeCtaPhantom(const CtaPhantomParams& params);

}  // namespace volfocus
