#pragma once
// The GLSL ES 3.00 sources of shaders/, embedded at build time, and the one
// way variants are made from them: #defines inserted after the #version line,
// and each `#include "FILE"` line replaced by shaders/FILE, a text the shaders
// share (the same text tests hand to glslangValidator).

#include "core/Result.h"

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::render {

struct ShaderSource {
    std::string_view name;  // file name under shaders/, e.g. "raycast.frag.glsl"
    std::string_view text;
};

std::span<const ShaderSource> embeddedShaders();

Result<std::string_view> findShader(std::string_view name);

// "NAME" or "NAME VALUE" per entry, each becoming "#define NAME VALUE".
Result<std::string> shaderWithDefines(std::string_view name, const std::vector<std::string>& defines);

}  // namespace volfocus::render
