#include "render/ShaderSources.h"

#include "core/Format.h"

namespace volfocus::render {

Result<std::string_view> findShader(std::string_view name) {
    for (const ShaderSource& s : embeddedShaders()) {
        if (s.name == name) return s.text;
    }
    return Error{format("No shader named {} is embedded; shaders/ holds {} files.", name, embeddedShaders().size())};
}

namespace {

// `body`, which begins at line `line` of the shader `name`, with each line
// `#include "FILE"` replaced by the embedded FILE (GLSL ES has no #include).
// An included text is source string 1 from its line 1 on, and the body goes
// on at its own line after it: compiler messages name the file's lines.
Result<std::string> withIncludes(std::string_view name, std::string_view body, int line) {
    constexpr std::string_view kInclude = "#include \"";
    std::string out;
    for (std::size_t start = 0; start < body.size(); ++line) {
        const std::size_t newline = body.find('\n', start);
        const std::size_t end = newline == std::string_view::npos ? body.size() : newline + 1;
        const std::string_view text = body.substr(start, end - start);  // with its '\n'
        start = end;
        const std::string_view statement = text.substr(0, text.find('\n'));
        if (!statement.starts_with(kInclude) || !statement.ends_with('"')) {
            out += text;
            continue;
        }
        const std::string_view file = statement.substr(kInclude.size(), statement.size() - kInclude.size() - 1);
        const Result<std::string_view> included = findShader(file);
        if (!included) {
            return Error{format("The shader {} includes {} at line {}, and no shader of that name is embedded.", name,
                                file, line)};
        }
        out += "#line 1 1\n";
        out += *included;
        if (!included->ends_with('\n')) out += '\n';
        out += format("#line {} 0\n", line + 1);
    }
    return out;
}

}  // namespace

Result<std::string> shaderWithDefines(std::string_view name, const std::vector<std::string>& defines) {
    VOLFOCUS_TRY(const std::string_view source, findShader(name));
    // GLSL ES requires #version on the first line; the defines go right after it.
    const auto firstLineEnd = source.find('\n');
    if (source.substr(0, 8) != "#version" || firstLineEnd == std::string_view::npos) {
        return Error{format("The shader {} does not start with a #version line.", name)};
    }
    std::string out(source.substr(0, firstLineEnd + 1));
    for (const std::string& d : defines) out += "#define " + d + "\n";
    // Keep line numbers in compiler messages equal to the file's.
    out += format("#line 2\n");
    VOLFOCUS_TRY(const std::string body, withIncludes(name, source.substr(firstLineEnd + 1), 2));
    return out + body;
}

}  // namespace volfocus::render
