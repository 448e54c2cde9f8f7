#include "render/SliceRenderer.h"

#include "core/Format.h"
#include "render/ShaderProgram.h"

#include <glm/gtc/type_ptr.hpp>

namespace volfocus::render {

Result<SliceRenderer> SliceRenderer::create() {
    SliceRenderer r;
    r.vertexArray_ = makeVertexArray();
    return r;
}

namespace {
GLint at(GLuint program, const char* name) { return glGetUniformLocation(program, name); }
}  // namespace

Result<void> SliceRenderer::render(GpuVolume& gpu, const SliceRenderParams& params, const RenderTarget& target) {
    if (!(params.view.viewHeightMm > 0.0)) {
        return Error{format("The slice view is {} mm high; it must be positive.", params.view.viewHeightMm)};
    }
    VOLFOCUS_TRY(gpu.setTransferFunction(params.transfer));
    VOLFOCUS_TRY(gpu.setEffects(params.effects));
    const bool colourMap = !params.colourMap.empty();
    if (colourMap) {
        VOLFOCUS_TRY(gpu.setColourMap(params.colourMap));
    }
    VOLFOCUS_TRY(const GLuint p,
                 programs_.get(sliceDefines(gpu.hasEffects(), gpu.encoding() == VolumeEncoding::Half16, colourMap)));

    target.bind();
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glUseProgram(p);
    gpu.bind(p, params.effects);
    const SliceBasis basis = sliceBasis(params.view.orientation);
    const double mmPerPixel = params.view.viewHeightMm / target.height();
    glUniform2f(at(p, "uViewport"), static_cast<float>(target.width()), static_cast<float>(target.height()));
    setUniform(p, "uCentre", params.view.centreLps);
    setUniform(p, "uRight", basis.right * mmPerPixel);
    setUniform(p, "uUp", basis.up * mmPerPixel);
    const glm::mat4 toTexture(lpsToTexture(gpu.volume().geometry()));
    glUniformMatrix4fv(at(p, "uLpsToTexture"), 1, GL_FALSE, glm::value_ptr(toTexture));
    if (colourMap) glUniform1f(at(p, "uColourMapSize"), static_cast<float>(gpu.colourMapSize()));
    glBindVertexArray(vertexArray_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    if (const char* e = takeGlError())
        return Error{format("Drawing the {} slice raised {}.", toString(params.view.orientation), e)};
    return success();
}

}  // namespace volfocus::render
