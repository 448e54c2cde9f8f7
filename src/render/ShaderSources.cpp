#include "render/ShaderSources.h"

#include "core/Format.h"

namespace volfocus::render {

Result<std::string_view> findShader(std::string_view name) {
    for (const ShaderSource& s : embeddedShaders()) {
        if (s.name == name) return s.text;
    }
    return Error{format("No shader named {} is embedded; shaders/ holds {} files.", name, embeddedShaders().size())};
}

Result<std::string> shaderWithDefines(std::string_view name, const std::vector<std::string>& defines) {
    auto text = findShader(name);
    if (!text) return text.error();
    const std::string_view source = *text;
    // GLSL ES requires #version on the first line; the defines go right after it.
    const auto firstLineEnd = source.find('\n');
    if (source.substr(0, 8) != "#version" || firstLineEnd == std::string_view::npos) {
        return Error{format("The shader {} does not start with a #version line.", name)};
    }
    std::string out(source.substr(0, firstLineEnd + 1));
    for (const std::string& d : defines) out += "#define " + d + "\n";
    // Keep line numbers in compiler messages equal to the file's.
    out += format("#line 2\n");
    out += source.substr(firstLineEnd + 1);
    return out;
}

}  // namespace volfocus::render
