#pragma once
// The slice (MPR) views: shaders/slice.frag.glsl over a render target, the
// image core's renderReferenceSlice defines. Orientation letters for the
// overlay come from core's sliceEdgeLetters.

#include "core/ReferenceRenderer.h"
#include "core/Result.h"
#include "render/GpuVolume.h"
#include "render/RenderTarget.h"

#include <map>

namespace volfocus::render {

class SliceRenderer {
public:
    static Result<SliceRenderer> create();

    Result<void> render(GpuVolume& gpu, const SliceRenderParams& params, const RenderTarget& target);

private:
    SliceRenderer() = default;
    Result<GLuint> program(bool effects, bool halfVolume, bool colourMap);

    VertexArray vertexArray_;
    std::map<int, Program> programs_;
};

} // namespace volfocus::render
