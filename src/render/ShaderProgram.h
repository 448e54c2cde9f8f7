#pragma once
// Compiling and linking the embedded shaders into programs, with the
// compiler's log in the error.

#include "core/Result.h"
#include "render/GlObjects.h"

#include <string>
#include <vector>

namespace volfocus::render {

Result<Shader> compileShader(GLenum stage, const std::string& name, const std::string& source);

// Both shaders come from shaders/ by file name, with the same defines.
Result<Program> buildProgram(const std::string& vertexName, const std::string& fragmentName,
                             const std::vector<std::string>& defines);

// The variants the renderers compile, named by their defines; the shader
// validation test runs glslangValidator on every one of them.
// `direct` evaluates the effects' formulas in the shader instead of reading
// the LUTs (only with `effects`).
// `highlight` (only with `effects`) tints by eq. 5.5; without it the
// highlight channel is known to be 0 and the tint is left out.
std::vector<std::string> raycastDefines(bool effects, bool mip, bool halfVolume, bool limit, bool direct = false,
                                        bool highlight = true);
std::vector<std::string> sliceDefines(bool effects, bool halfVolume, bool colourMap = false);

struct ShaderVariant {
    std::string vertex;
    std::string fragment;
    std::vector<std::string> defines;
};

std::vector<ShaderVariant> allShaderVariants();

} // namespace volfocus::render
