#pragma once
// The 3D view: the ray caster of shaders/raycast.frag.glsl drawn over a
// render target, with the scene of core/ReferenceRenderer.h (which defines
// the image it must approximate).

#include "core/ReferenceRenderer.h"
#include "core/Result.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"

#include <map>
#include <optional>

namespace volfocus::render {

struct GpuRaycastOptions {
    // Clip rays to the part of the volume the transfer function can show
    // (occupiedBox), carried through the mapping (displayedBox).
    bool emptySpaceSkipping = true;
    // Benchmark only: the same rays fetching the volume and nothing else.
    bool limitShader = false;
    // Evaluate the effects' formulas per sample instead of reading the LUTs
    // (the benchmark's comparison; the LUTs are the product's path).
    bool directEffects = false;
};

// The texture box outside which every sample is transparent under `tf`:
// voxels whose HU the opacity ramp maps to 0 cannot contribute, and a
// trilinear sample only sees the voxels of its cell. Empty when nothing is
// visible.
std::optional<CropBox> occupiedBox(const Volume& volume, const TransferFunction& tf);

// Where in displayed coordinates an original box can appear: per axis the
// displayed point x' samples between x' and inverseMap(x') (the lens mask
// blends the two), so the box grows to its forward image.
CropBox displayedBox(const CropBox& original, const std::optional<FocusContext>& effects);

class VolumeRenderer {
public:
    static Result<VolumeRenderer> create();

    // Sets the LUTs of `gpu` from `params` and draws into `target`.
    Result<void> render(GpuVolume& gpu, const VolumeRenderParams& params, const RenderTarget& target,
                        const GpuRaycastOptions& options = {});

private:
    VolumeRenderer() = default;
    Result<GLuint> program(bool effects, bool mip, bool halfVolume, bool limit, bool direct);

    VertexArray vertexArray_;
    std::map<int, Program> programs_;
    // occupiedBox scans the whole volume; it is kept per opacity ramp.
    const Volume* skipVolume_ = nullptr;
    WindowRamp skipRamp_{};
    std::optional<CropBox> skipBox_;
};

} // namespace volfocus::render
