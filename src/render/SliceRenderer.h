#pragma once
// The slice (MPR) views: shaders/slice.frag.glsl over a render target, the
// image core's renderReferenceSlice defines. Orientation letters for the
// overlay come from core's sliceEdgeLetters.

#include "core/RenderParams.h"
#include "core/Result.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"
#include "render/ShaderProgram.h"

namespace volfocus::render {

class SliceRenderer {
public:
    static Result<SliceRenderer> create();

    Result<void> render(GpuVolume& gpu, const SliceRenderParams& params, const RenderTarget& target);

private:
    SliceRenderer() = default;

    VertexArray vertexArray_;
    ProgramCache programs_{"fullscreen.vert.glsl", "slice.frag.glsl"};
};

}  // namespace volfocus::render
