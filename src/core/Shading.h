#pragma once
// Gradient-based Blinn-Phong shading with a headlight: the one definition
// that the CPU reference renderer evaluates and shaders/raycast.frag.glsl
// mirrors line for line.
//
// Shading under the mapping. The displayed volume is the original one seen
// through the inverse mapping M (displayed texture point x' -> original x):
// f_displayed(x') = f(M(x')). Its gradient, the normal of a displayed
// surface, is therefore the original gradient through the Jacobian,
//   grad_displayed = J^T grad_original,   J = dM / dx'
// (both in texture coordinates; A^T takes them to LPS millimetres, with A the
// linear part of lpsToTexture). For the bifocal and the fisheye J is the
// diagonal of the per-axis slopes; the volume lens' mask couples the axes
// and adds the terms off the diagonal (6.8: original_a = x'_a - offset_a
// mask_b mask_c). A sphere magnified along x has become an ellipsoid, and it
// is lit as one.
//
// The thesis renders unshaded ("as is", 2.11); that stays one step away:
// VolumeRenderParams::lighting empty.

#include "core/Result.h"
#include "core/Volume.h"

#include <glm/mat3x3.hpp>
#include <glm/vec3.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

namespace volfocus {

struct Lighting {
    // Slicer's CT presets: ambient 0.1, diffuse 0.9, specular 0.2, power 10.
    double ambient = 0.1;
    double diffuse = 0.9;
    double specular = 0.2;
    double specularPower = 10.0;
    // The gradient magnitude (HU per mm, of the original volume) gates the
    // shading: below gateStart a sample keeps its unshaded colour, from
    // gateFull on it is fully lit, smoothstep between. In near-uniform
    // tissue the gradient is noise (CT noise of 10-20 HU gives central
    // differences of about that many HU/mm) and its normals would speckle.
    double gateStartHuPerMm = 20.0;
    double gateFullHuPerMm = 80.0;

    bool operator==(const Lighting&) const = default;
};

Result<void> validateLighting(const Lighting& lighting);

// How much of the lit colour a sample with this gradient magnitude takes:
// smoothstep(gateStart, gateFull, |gradient|), 0 to 1.
double shadingWeight(const Lighting& lighting, double gradientHuPerMm);

// The shaded colour of a sample of colour `rgb`: with the headlight the
// light and the view direction are one, so the half vector is the view
// direction and the specular term is (n . v)^power. Two-sided: a surface
// seen from behind (the inner face of the skull) is lit as well.
//   lit = (ambient + diffuse |n.v|) rgb + specular |n.v|^power
//   out = mix(rgb, lit, shadingWeight(|gradientLps|))
// `gradientLps` is the displayed gradient in HU per mm (displayedGradient),
// `toViewer` a unit vector; a zero gradient leaves rgb unchanged.
glm::dvec3 shade(const Lighting& lighting, glm::dvec3 rgb, glm::dvec3 gradientLps, glm::dvec3 toViewer,
                 double originalGradientHuPerMm);

// The displayed gradient in LPS (HU per mm) from the original gradient in
// texture coordinates (HU per texture unit), the inverse mapping's Jacobian
// J (texture units per texture unit; the identity without a mapping) and
// the linear part A of lpsToTexture: A^T J^T g.
glm::dvec3 displayedGradient(const glm::dmat3& lpsToTextureLinear, const glm::dmat3& jacobian,
                             glm::dvec3 originalGradientTexture);

// The ray caster's precomputed variant (bench/render): the gradient of every
// voxel in HU per voxel, by central differences on the voxel grid with the
// edge voxel repeated (what GL_CLAMP_TO_EDGE makes of the on-the-fly
// differences), as three IEEE half floats (RGB16F, 6 bytes a voxel). Central
// differences of a trilinear field are the trilinear interpolation of the
// voxels' central differences, so a linear filter of these is the on-the-fly
// gradient to within the halves' 11 bits. The encoding must stay linear: an
// 8-bit direction with a separate magnitude (4 bytes) was measured and
// dropped, since filtering unit directions of a vessel's two sides cancels
// them (31-36 dB against the reference where attenuation opens the skull).
std::vector<std::uint16_t> packGradients(const Volume& volume);

// The gradient texture is made where its 6 bytes a voxel stay within this:
// the full phantom's 48 M voxels (288 MB) fit, a 512 x 512 x 600 CTA's
// 157 M (900 MB) do not and are lit from the neighbours. GL cannot tell how
// much memory a GPU has left, so the budget is fixed; an upload the driver
// refuses falls back to the neighbours as well (render/GpuVolume.h).
inline constexpr std::size_t kGradientTextureBudgetBytes = std::size_t{512} << 20;
bool gradientTextureFits(glm::ivec3 voxels);

}  // namespace volfocus
