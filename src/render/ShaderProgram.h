#pragma once
// Compiling and linking the embedded shaders into programs, with the
// compiler's log in the error.

#include "core/Result.h"
#include "render/GlObjects.h"

#include <glm/vec3.hpp>

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace volfocus::render {

Result<Shader> compileShader(GLenum stage, const std::string& name, const std::string& source);

// A vec3 uniform of the program in use, from doubles; a name the program
// lacks (a variant that leaves it out) is ignored, as GL ignores location -1.
void setUniform(GLuint program, const char* name, glm::dvec3 value);

// Both shaders come from shaders/ by file name, with the same defines.
Result<Program> buildProgram(const std::string& vertexName, const std::string& fragmentName,
                             const std::vector<std::string>& defines);

// The programs of one vertex and fragment shader pair, built at their first
// use per set of defines and kept while the renderer lives.
class ProgramCache {
public:
    ProgramCache(std::string vertexName, std::string fragmentName)
        : vertexName_(std::move(vertexName)), fragmentName_(std::move(fragmentName)) {}
    Result<GLuint> get(const std::vector<std::string>& defines);

private:
    std::string vertexName_;
    std::string fragmentName_;
    std::map<std::vector<std::string>, Program> programs_;
};

// What a texture fetch of the 3D view is for (shaders/raycast.frag.glsl,
// VF_FETCH_*): the work of a picture counted per kind, which carries from
// llvmpipe to any GPU (DESIGN.md, "Rendering").
enum class FetchKind {
    Volume,     // a sample's own voxel read
    Gradient,   // shading's gradient: 6 neighbours' voxels, or 1 gradient texel
    EffectLut,  // the effect LUTs' texels (mapping, attenuation, highlight), 3 each time they are read
    Jacobian,   // the slope texels the mapping's Jacobian reads, 3 a shaded sample
    Transfer,   // the colour and opacity LUT (classification)
    BodyMask,   // the body mask's cell
    LeapGrid,   // empty space skipping's maps: the leap codes, block maxima, displayed grid
};
inline constexpr FetchKind kFetchKinds[] = {FetchKind::Volume,   FetchKind::Gradient, FetchKind::EffectLut,
                                            FetchKind::Jacobian, FetchKind::Transfer, FetchKind::BodyMask,
                                            FetchKind::LeapGrid};
// "volume", "gradient", "effect-lut", "jacobian", "transfer", "body-mask", "leap-grid".
std::string_view toString(FetchKind kind);

// The variants the renderers compile, named by their defines; the shader
// validation test runs glslangValidator on every one of them.
struct RaycastVariant {
    bool effects = false;   // read the effect LUTs (VF_EFFECTS)
    bool direct = false;    // with effects: evaluate their formulas instead
    bool highlight = true;  // with effects: tint by eq. 5.5; without it the
                            // highlight channel is known to be 0
    bool mip = false;
    bool halfVolume = false;    // the R16F fallback volume
    bool limit = false;         // the benchmark's fetch-only shader
    bool countSamples = false;  // the image holds the samples per ray (tests, bench)
    // The image holds the fetches of this kind per ray; not with countSamples
    // (each writes the colour).
    std::optional<FetchKind> countFetches = std::nullopt;
    bool shading = false;          // composite only: light each sample (core/Shading.h)
    bool gradientTexture = false;  // with shading: gradients from packGradients' texture
};
std::vector<std::string> raycastDefines(const RaycastVariant& variant);
std::vector<std::string> sliceDefines(bool effects, bool halfVolume, bool colourMap = false);

struct ShaderVariant {
    std::string vertex;
    std::string fragment;
    std::vector<std::string> defines;
};

std::vector<ShaderVariant> allShaderVariants();

}  // namespace volfocus::render
