#include "render/ShaderProgram.h"

#include "core/Format.h"
#include "render/ShaderSources.h"

namespace volfocus::render {

namespace {
std::string shaderLog(GLuint shader) {
    GLint length = 0;
    glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetShaderInfoLog(shader, length, nullptr, log.data());
    return log.c_str();
}

std::string programLog(GLuint program) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::string log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    return log.c_str();
}

// The shader's name of the kind: a name, not a number, so that a kind the
// shader lacks fails to compile instead of counting another.
const char* fetchKindMacro(FetchKind kind) {
    switch (kind) {
    case FetchKind::Volume: return "VF_FETCH_VOLUME";
    case FetchKind::Gradient: return "VF_FETCH_GRADIENT";
    case FetchKind::EffectLut: return "VF_FETCH_EFFECT_LUT";
    case FetchKind::Jacobian: return "VF_FETCH_JACOBIAN";
    case FetchKind::Transfer: return "VF_FETCH_TRANSFER";
    case FetchKind::BodyMask: return "VF_FETCH_BODY_MASK";
    case FetchKind::LeapGrid: return "VF_FETCH_LEAP_GRID";
    }
    return "VF_FETCH_UNKNOWN";
}
}  // namespace

Result<Shader> compileShader(GLenum stage, const std::string& name, const std::string& source) {
    Shader shader(glCreateShader(stage));
    if (!shader) return Error{format("glCreateShader failed for {}.", name)};
    const char* text = source.c_str();
    glShaderSource(shader.id(), 1, &text, nullptr);
    glCompileShader(shader.id());
    GLint ok = GL_FALSE;
    glGetShaderiv(shader.id(), GL_COMPILE_STATUS, &ok);
    if (ok != GL_TRUE) {
        return Error{format("The shader {} does not compile: {}", name, shaderLog(shader.id()))};
    }
    return shader;
}

Result<Program> buildProgram(const std::string& vertexName, const std::string& fragmentName,
                             const std::vector<std::string>& defines) {
    VOLFOCUS_TRY(auto vertexSource, shaderWithDefines(vertexName, defines));
    VOLFOCUS_TRY(auto fragmentSource, shaderWithDefines(fragmentName, defines));
    VOLFOCUS_TRY(auto vertex, compileShader(GL_VERTEX_SHADER, vertexName, vertexSource));
    VOLFOCUS_TRY(auto fragment, compileShader(GL_FRAGMENT_SHADER, fragmentName, fragmentSource));
    Program program(glCreateProgram());
    glAttachShader(program.id(), vertex.id());
    glAttachShader(program.id(), fragment.id());
    glLinkProgram(program.id());
    GLint ok = GL_FALSE;
    glGetProgramiv(program.id(), GL_LINK_STATUS, &ok);
    if (ok != GL_TRUE) {
        return Error{
            format("The program {} + {} does not link: {}", vertexName, fragmentName, programLog(program.id()))};
    }
    return program;
}

void setUniform(GLuint program, const char* name, glm::dvec3 v) {
    glUniform3f(glGetUniformLocation(program, name), static_cast<float>(v.x), static_cast<float>(v.y),
                static_cast<float>(v.z));
}

Result<GLuint> ProgramCache::get(const std::vector<std::string>& defines) {
    if (auto it = programs_.find(defines); it != programs_.end()) return it->second.id();
    VOLFOCUS_TRY(auto p, buildProgram(vertexName_, fragmentName_, defines));
    const GLuint id = p.id();
    programs_.emplace(defines, std::move(p));
    return id;
}

std::string_view toString(FetchKind kind) {
    switch (kind) {
    case FetchKind::Volume: return "volume";
    case FetchKind::Gradient: return "gradient";
    case FetchKind::EffectLut: return "effect-lut";
    case FetchKind::Jacobian: return "jacobian";
    case FetchKind::Transfer: return "transfer";
    case FetchKind::BodyMask: return "body-mask";
    case FetchKind::LeapGrid: return "leap-grid";
    }
    return "?";
}

std::vector<std::string> raycastDefines(const RaycastVariant& v) {
    std::vector<std::string> d;
    if (v.effects) d.emplace_back(v.direct ? "VF_EFFECTS_DIRECT 1" : "VF_EFFECTS 1");
    if (v.effects && v.highlight) d.emplace_back("VF_HIGHLIGHT 1");
    if (v.mip) d.emplace_back("VF_MIP 1");
    if (v.halfVolume) d.emplace_back("VF_VOLUME_HALF 1");
    if (v.limit) d.emplace_back("VF_LIMIT 1");
    if (v.countSamples) d.emplace_back("VF_COUNT_SAMPLES 1");
    if (v.countFetches) d.emplace_back(std::string("VF_COUNT_FETCHES ") + fetchKindMacro(*v.countFetches));
    if (v.shading) d.emplace_back("VF_SHADING 1");
    if (v.shading && v.gradientTexture) d.emplace_back("VF_GRADIENT_TEXTURE 1");
    return d;
}

std::vector<std::string> sliceDefines(bool effects, bool halfVolume, bool colourMap) {
    std::vector<std::string> d;
    if (effects) d.emplace_back("VF_EFFECTS 1");
    if (halfVolume) d.emplace_back("VF_VOLUME_HALF 1");
    if (colourMap) d.emplace_back("VF_COLOUR_MAP 1");
    return d;
}

std::vector<ShaderVariant> allShaderVariants() {
    std::vector<ShaderVariant> v;
    for (int bits = 0; bits < 512; ++bits) {
        if ((bits & 256) && !(bits & 128)) continue;  // the gradient texture is read for shading only
        if ((bits & 48) && !(bits & 1)) continue;     // direct and no-highlight need effects
        if ((bits & 128) && (bits & 10)) continue;    // a MIP and the limit shader are never lit
        const RaycastVariant r{.effects = (bits & 1) != 0,
                               .direct = (bits & 16) != 0,
                               .highlight = !(bits & 32),
                               .mip = (bits & 2) != 0,
                               .halfVolume = (bits & 4) != 0,
                               .limit = (bits & 8) != 0,
                               .countSamples = (bits & 64) != 0,
                               .shading = (bits & 128) != 0,
                               .gradientTexture = (bits & 256) != 0};
        v.push_back({"fullscreen.vert.glsl", "raycast.frag.glsl", raycastDefines(r)});
        // Each kind's fetches are counted in a pass of their own, never with the samples.
        if (r.countSamples) continue;
        for (const FetchKind kind : kFetchKinds) {
            RaycastVariant counted = r;
            counted.countFetches = kind;
            v.push_back({"fullscreen.vert.glsl", "raycast.frag.glsl", raycastDefines(counted)});
        }
    }
    for (int bits = 0; bits < 8; ++bits) {
        v.push_back({"fullscreen.vert.glsl", "slice.frag.glsl", sliceDefines(bits & 1, bits & 2, bits & 4)});
    }
    v.push_back({"view-markers.vert.glsl", "view-markers.frag.glsl", {}});
    v.push_back({"ui-painter.vert.glsl", "ui-painter.frag.glsl", {}});  // kiosk/UiPainter.cpp
    return v;
}

}  // namespace volfocus::render
