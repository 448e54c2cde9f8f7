#pragma once
// The 3D view: the ray caster of shaders/raycast.frag.glsl drawn over a
// render target. It approximates the image model of core/RayModel.h, which
// the CPU reference (core/ReferenceRenderer.h) renders exactly.

#include "core/EmptySpaceMap.h"
#include "core/RefinementBands.h"
#include "core/RenderParams.h"
#include "core/Result.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/ShaderProgram.h"

#include <glm/vector_relational.hpp>

#include <optional>

namespace volfocus::render {

struct GpuRaycastOptions {
    // Clip rays to the part of the volume the transfer function can show
    // (EmptySpaceMap::occupiedVoxels, carried through the mapping by
    // displayedBox) and leap over empty blocks inside it (composite only).
    bool emptySpaceSkipping = true;
    // Off (benchmark only): the clip to the occupied box without the leaps.
    bool blockLeaping = true;
    // Leap through a separable mapping on its displayed block grid
    // (core/DisplayedBlockGrid.h); off (benchmark, tests): by the speed
    // bound, as the volume lens always does.
    bool displayedBlockGrid = true;
    // Benchmark only: the same rays fetching the volume and nothing else.
    bool limitShader = false;
    // Evaluate the effects' formulas per sample, the mapping's Jacobian
    // included, instead of reading the LUTs: no texture fetches for them
    // (bench/render/README.md, fetches per pixel). Off: the LUTs, the
    // benchmark's comparison and what the slices read.
    bool directEffects = true;
    // Skip the LUT fetches of samples where the LUTs read the identity
    // (effectSupport); off only to measure what the fetches cost.
    bool effectSupportSkipping = true;
    // Tests and benchmark: each pixel holds the number of samples its ray
    // took, r + 256 g + 65536 b of the 8-bit image (samplesPerRay).
    bool countSamples = false;
    // Tests and benchmark: each pixel holds the number of texture fetches of
    // this kind that its ray made, encoded as countSamples' samples
    // (fetchesPerImage); one kind per pass, and not with countSamples.
    std::optional<FetchKind> countFetches = std::nullopt;
};

// A box in displayed texture coordinates; min > max on an axis: empty.
struct SupportBox {
    glm::dvec3 min{1.0};
    glm::dvec3 max{0.0};
    bool empty() const { return glm::any(glm::greaterThan(min, max)); }
};

// Where the effect LUTs can read anything but the identity (no
// displacement, attenuation 1, highlight 0), from their texels as the GPU
// filters them, widened by two texels for the linear filter and float
// rounding. A sample outside `mapping` and `highlight` and inside
// `unattenuated` reads exactly the identity, so the shader need not fetch
// the three LUTs there: the volume lens, distance attenuation inside the
// focus region and restricted highlighting leave most of a volume alone.
struct EffectSupport {
    SupportBox mapping;       // the displacement can be non-zero (6.8: offset x masks)
    SupportBox highlight;     // all three highlight factors can be non-zero
    SupportBox unattenuated;  // all three attenuation factors are 1
    // Identity everywhere: the plain ray caster gives the same image.
    bool none() const {
        return mapping.empty() && highlight.empty() &&
               glm::all(glm::lessThanEqual(unattenuated.min, glm::dvec3(0.0))) &&
               glm::all(glm::greaterThanEqual(unattenuated.max, glm::dvec3(1.0)));
    }
};

EffectSupport effectSupport(const EffectLut& lut);

// Where in displayed coordinates an original box can appear: per axis the
// displayed point x' samples between x' and inverseMap(x') (the lens mask
// blends the two), so the box grows to its forward image.
CropBox displayedBox(const CropBox& original, const std::optional<FocusContext>& effects);

// The part of the crop box where a composite ray can meet anything that is
// not transparent: the crop box cut to the occupied blocks of `emptySpace`
// (EmptySpaceMap::occupiedVoxels) where `effects` display them. None when
// nothing can show.
std::optional<CropBox> visibleCropBox(const CropBox& crop, const EmptySpaceMap& emptySpace,
                                      const std::optional<FocusContext>& effects);

// The total of the samples that the rays of an image rendered with
// GpuRaycastOptions::countSamples took (r + 256 g + 65536 b per pixel).
long long samplesPerImage(const Image& counts);

// The same total of an image rendered with GpuRaycastOptions::countFetches:
// the fetches of its kind that all its rays made.
long long fetchesPerImage(const Image& counts);

class VolumeRenderer {
public:
    static Result<VolumeRenderer> create();

    // Sets the LUTs of `gpu` from `params` and draws into `target`; with
    // `piece`, into its pixels only (the scissor), leaving the others as
    // they are: a pixel's ray does not depend on the pixels drawn with it.
    Result<void> render(GpuVolume& gpu, const VolumeRenderParams& params, const RenderTarget& target,
                        const GpuRaycastOptions& options = {}, std::optional<RefinePiece> piece = std::nullopt);

private:
    VolumeRenderer() = default;

    VertexArray vertexArray_;
    ProgramCache programs_{"fullscreen.vert.glsl", "raycast.frag.glsl"};
};

}  // namespace volfocus::render
