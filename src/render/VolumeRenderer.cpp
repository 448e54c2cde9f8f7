#include "render/VolumeRenderer.h"

#include "core/Format.h"
#include "core/RayModel.h"
#include "render/ShaderProgram.h"

#include <glm/gtc/type_ptr.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus::render {

long long samplesPerImage(const Image& counts) {
    long long total = 0;
    if (counts.channels != 4) return 0;
    for (std::size_t i = 0; i + 4 <= counts.pixels.size(); i += 4) {
        total += counts.pixels[i] + 256LL * counts.pixels[i + 1] + 65536LL * counts.pixels[i + 2];
    }
    return total;
}

long long fetchesPerImage(const Image& counts) { return samplesPerImage(counts); }

CropBox displayedBox(const CropBox& original, const std::optional<FocusContext>& effects) {
    if (!effects || effects->params.mapping.kind == MappingKind::None) return original;
    const CropBox& domain = effects->domain;
    // In the domain's coordinates, clamped to it: outside it nothing moves.
    const glm::dvec3 lo = glm::clamp(toBox(domain, original.min), 0.0, 1.0);
    const glm::dvec3 hi = glm::clamp(toBox(domain, original.max), 0.0, 1.0);
    CropBox box;
    for (int a = 0; a < 3; ++a) {
        const AxisMapping& m = effects->axes[a];
        box.min[a] = std::min(original.min[a], fromBox(domain, glm::dvec3(forwardMap(m, lo[a])))[a]);
        box.max[a] = std::max(original.max[a], fromBox(domain, glm::dvec3(forwardMap(m, hi[a])))[a]);
    }
    return box;
}

EffectSupport effectSupport(const EffectLut& lut) {
    EffectSupport support;
    const int n = lut.size;
    if (n < 2) return support;
    const double texel = 1.0 / (n - 1);
    // Texel i sits at i / (n - 1); beyond the first and last the filter
    // clamps to the edge, so an interval reaching an end reaches past it.
    auto below = [&](int i) { return i - 2 <= 0 ? -1.0 : (i - 2) * texel; };
    auto above = [&](int i) { return i + 2 >= n - 1 ? 2.0 : (i + 2) * texel; };
    bool anyOffset = false;
    bool anyHighlight[3] = {false, false, false};
    for (int a = 0; a < 3; ++a) {
        const auto& row = lut.texels[a];
        int m0 = n, m1 = -1, h0 = n, h1 = -1;
        // The longest run of texels with attenuation exactly 1.
        int run0 = 0, best0 = 0, best1 = -1;
        for (int i = 0; i < n; ++i) {
            const glm::vec4 t = row[static_cast<std::size_t>(i)];
            if (t.x != 0.0f) anyOffset = true;
            if (t.x != 0.0f || t.y != 0.0f) m0 = std::min(m0, i), m1 = std::max(m1, i);
            if (t.w != 0.0f) h0 = std::min(h0, i), h1 = std::max(h1, i);
            if (t.z != 1.0f) {
                run0 = i + 1;
            } else if (i - run0 > best1 - best0) {
                best0 = run0;
                best1 = i;
            }
        }
        anyHighlight[a] = h1 >= 0;
        if (m1 >= 0) {
            support.mapping.min[a] = below(m0);
            support.mapping.max[a] = above(m1);
        }
        if (h1 >= 0) {
            support.highlight.min[a] = below(h0);
            support.highlight.max[a] = above(h1);
        }
        if (best1 >= 0) {
            support.unattenuated.min[a] = best0 == 0 ? -1.0 : (best0 + 2) * texel;
            support.unattenuated.max[a] = best1 == n - 1 ? 2.0 : (best1 - 2) * texel;
        }
    }
    if (!anyOffset) support.mapping = {};
    if (!(anyHighlight[0] && anyHighlight[1] && anyHighlight[2])) support.highlight = {};
    return support;
}

std::optional<CropBox> visibleCropBox(const CropBox& crop, const EmptySpaceMap& emptySpace,
                                      const std::optional<FocusContext>& effects) {
    if (!emptySpace.occupiedVoxels) return std::nullopt;
    const glm::dvec3 n(emptySpace.voxels);
    const CropBox occupied{glm::dvec3(emptySpace.occupiedVoxels->first) / n,
                           glm::dvec3(emptySpace.occupiedVoxels->second) / n};
    const CropBox shown = displayedBox(occupied, effects);
    CropBox visible = crop;
    visible.min = glm::max(visible.min, shown.min);
    visible.max = glm::min(visible.max, shown.max);
    if (glm::any(glm::greaterThanEqual(visible.min, visible.max))) return std::nullopt;
    return visible;
}

Result<VolumeRenderer> VolumeRenderer::create() {
    VolumeRenderer r;
    r.vertexArray_ = makeVertexArray();
    return r;
}

namespace {
GLint at(GLuint program, const char* name) { return glGetUniformLocation(program, name); }

Result<void> validateRaycast(const VolumeRenderParams& params) {
    const RaycastSettings& rs = params.raycast;
    VOLFOCUS_TRY(validateCrop(rs.crop));
    if (!(rs.stepVoxels > 0.0) || !std::isfinite(rs.stepVoxels)) {
        return Error{format("The ray step is {} voxels; it must be a positive number.", rs.stepVoxels)};
    }
    if (params.lighting) {
        VOLFOCUS_TRY(validateLighting(*params.lighting));
    }
    return success();
}

// The textures the scene reads besides the volume: the body mask, the
// transfer function, the classification and the effect LUTs.
Result<void> updateSceneTextures(GpuVolume& gpu, const VolumeRenderParams& params) {
    VOLFOCUS_TRY(gpu.setBodyMask(params.bodyMask));
    VOLFOCUS_TRY(gpu.setTransferFunction(params.transfer));
    VOLFOCUS_TRY(gpu.setClassification(params.transfer, params.preset, params.colourMap));
    return gpu.setEffects(params.effects);
}

// How the shader evaluates the effects: by their LUTs or by their formulas
// (direct), and where the LUTs can read anything but the identity.
struct EffectPlan {
    // Off: effects that are the identity everywhere draw the plain image,
    // and the plain ray caster draws it without reading the LUTs.
    bool effects = false;
    bool direct = false;
    // Off: without highlighting anywhere the tint of eq. 5.5 is the identity.
    bool highlight = false;
    EffectSupport support;
};

EffectPlan planEffects(const GpuVolume& gpu, const VolumeRenderParams& params, const GpuRaycastOptions& options) {
    EffectPlan plan;
    plan.direct = options.directEffects && params.effects.has_value();
    if (!options.effectSupportSkipping) plan.support.mapping = {glm::dvec3(-1.0), glm::dvec3(2.0)};
    else if (gpu.hasEffects()) plan.support = effectSupport(gpu.effectLut());
    plan.effects = gpu.hasEffects() && !plan.support.none();
    plan.highlight = plan.effects && (!options.effectSupportSkipping || !plan.support.highlight.empty());
    return plan;
}

// The rays' origins and directions: the eye and the image plane spanned
// over the target.
void setCameraUniforms(GLuint p, const Camera& camera, const RenderTarget& target) {
    const CameraFrame frame = cameraFrame(camera);
    const glm::dvec2 half = imagePlaneHalfExtent(camera, target.width(), target.height());
    glUniform2f(at(p, "uViewport"), static_cast<float>(target.width()), static_cast<float>(target.height()));
    glUniform1i(at(p, "uPerspective"), camera.projection == Projection::Perspective ? 1 : 0);
    setUniform(p, "uEye", frame.eye);
    setUniform(p, "uForward", frame.forward);
    setUniform(p, "uRight", frame.right * half.x);
    setUniform(p, "uUp", frame.up * half.y);
}

// Where the rays sample and how finely: the volume's transforms, the crop
// and visible boxes, the step and its grid, the refinement and the early
// termination.
void setSamplingUniforms(GLuint p, const VolumeGeometry& g, const RaycastSettings& rs, const CropBox& visible) {
    const glm::mat4 toTexture(lpsToTexture(g));
    const glm::mat3 toMm(glm::dmat3(textureToLps(g)));
    glUniformMatrix4fv(at(p, "uLpsToTexture"), 1, GL_FALSE, glm::value_ptr(toTexture));
    glUniformMatrix3fv(at(p, "uTextureToMm"), 1, GL_FALSE, glm::value_ptr(toMm));
    setUniform(p, "uCropMin", rs.crop.min);
    setUniform(p, "uCropMax", rs.crop.max);
    setUniform(p, "uVisibleMin", visible.min);
    setUniform(p, "uVisibleMax", visible.max);
    glUniform1f(at(p, "uStepMm"), static_cast<float>(stepMm(g, rs.stepVoxels)));
    glUniform1f(at(p, "uOpacityUnitMm"), static_cast<float>(opacityUnitMm(g)));
    glUniform1f(at(p, "uEarlyTermination"), static_cast<float>(rs.earlyTerminationAlpha));
    glUniform1i(at(p, "uAdaptiveStep"), rs.adaptiveStep ? 1 : 0);
    glUniform1i(at(p, "uGridUnits"), kAdaptiveSubdivision);
    glUniform1i(at(p, "uJitter"), rs.jitter ? 1 : 0);
    glUniform1f(at(p, "uRefineOpacity"), static_cast<float>(rs.refineOpacity));
    glUniform1i(at(p, "uRefinePieces"), std::clamp(rs.refinePieces, 1, 16));
}

// The effects' formulas, for the shader that evaluates them per sample.
void setDirectEffectUniforms(GLuint p, const FocusContext& c) {
    int kind = 0;
    switch (c.params.mapping.kind) {
    case MappingKind::None: kind = 0; break;
    case MappingKind::Bifocal: kind = 1; break;
    case MappingKind::Fisheye: kind = 2; break;
    case MappingKind::VolumeLens: kind = 3; break;
    }
    glUniform1i(at(p, "uMappingKind"), kind);
    float focus[12], displayed[12], lens[6];
    for (int a = 0; a < 3; ++a) {
        const AxisMapping& m = c.axes[a];
        const double f[4] = {m.centre, m.focusMin, m.focusMax, m.distortion};
        const double d[4] = {m.displayedMin, m.displayedMax, m.magnificationMinus, m.magnificationPlus};
        for (int i = 0; i < 4; ++i) {
            focus[a * 4 + i] = static_cast<float>(f[i]);
            displayed[a * 4 + i] = static_cast<float>(d[i]);
        }
        lens[a * 2] = static_cast<float>(m.lensMin);
        lens[a * 2 + 1] = static_cast<float>(m.lensMax);
    }
    glUniform4fv(at(p, "uAxisFocus"), 3, focus);
    glUniform4fv(at(p, "uAxisDisplayed"), 3, displayed);
    glUniform2fv(at(p, "uAxisLens"), 3, lens);
    const AttenuationParams& att = c.params.attenuation;
    glUniform1i(at(p, "uAttenuationMode"),
                att.mode == AttenuationMode::Off ? 0 : (att.mode == AttenuationMode::Distance ? 1 : 2));
    glUniform1i(at(p, "uAttenuationPower"), static_cast<int>(att.function));
    glUniform1f(at(p, "uViewpointPower"), static_cast<float>(att.viewpointPower));
    glUniform1f(at(p, "uRegionFraction"), static_cast<float>(att.regionFraction));
    setUniform(p, "uGaze", c.gaze);
    const HighlightParams& h = c.params.highlight;
    glUniform1i(at(p, "uHighlightMode"), !h.enabled ? 0 : (h.restrictToFocus ? 2 : 1));
    glUniform1i(at(p, "uHighlightPower"), static_cast<int>(h.function));
}

// The uniforms of the effects: where the LUTs need fetching, and the
// formulas when the shader evaluates them directly.
void setEffectUniforms(GLuint p, const std::optional<FocusContext>& effects, const EffectPlan& plan,
                       const CropBox& domain) {
    // The support boxes are in the effects' domain; the shader tests volume coordinates.
    setUniform(p, "uMappingMin", fromBox(domain, plan.support.mapping.min));
    setUniform(p, "uMappingMax", fromBox(domain, plan.support.mapping.max));
    setUniform(p, "uHighlightMin", fromBox(domain, plan.support.highlight.min));
    setUniform(p, "uHighlightMax", fromBox(domain, plan.support.highlight.max));
    setUniform(p, "uUnattenuatedMin", fromBox(domain, plan.support.unattenuated.min));
    setUniform(p, "uUnattenuatedMax", fromBox(domain, plan.support.unattenuated.max));
    if (plan.direct) setDirectEffectUniforms(p, *effects);
}

void setShadingUniforms(GLuint p, const Lighting& l) {
    glUniform4f(at(p, "uLighting"), static_cast<float>(l.ambient), static_cast<float>(l.diffuse),
                static_cast<float>(l.specular), static_cast<float>(l.specularPower));
    glUniform2f(at(p, "uShadingGate"), static_cast<float>(l.gateStartHuPerMm), static_cast<float>(l.gateFullHuPerMm));
}

// d original_a / d displayed_b in volume coordinates: the domain's bound
// scaled by size_a / size_b.
glm::dmat3 leapSpeedInVolume(const glm::dmat3& boundInDomain, const CropBox& domain) {
    glm::dmat3 speed(1.0);
    for (int b = 0; b < 3; ++b)
        for (int a = 0; a < 3; ++a) speed[b][a] = boundInDomain[b][a] * domain.size()[a] / domain.size()[b];
    return speed;
}

// The leaps over empty space: the block grids and how fast the mapping can
// carry a ray's original point through them.
void setLeapUniforms(GLuint p, const GpuVolume& gpu, const EffectPlan& plan, const CropBox& domain, bool leaping,
                     bool displayedBlockGrid) {
    const EmptySpaceMap& emptySpace = gpu.emptySpace();
    glUniform1i(at(p, "uLeap"), leaping ? 1 : 0);
    glUniform3i(at(p, "uBlocks"), emptySpace.blocks.x, emptySpace.blocks.y, emptySpace.blocks.z);
    setUniform(p, "uBlockVoxels", glm::dvec3(emptySpace.blockVoxels));
    const BlockRanges& sub = gpu.emptySpaceRanges().subBlocks;
    glUniform3i(at(p, "uSubBlocks"), sub.blocks.x, sub.blocks.y, sub.blocks.z);
    setUniform(p, "uSubBlockVoxels", glm::dvec3(sub.blockVoxels));
    setUniform(p, "uVoxels", glm::dvec3(emptySpace.voxels));
    const glm::mat3 speed(plan.effects ? leapSpeedInVolume(gpu.originalSpeedBound(), domain) : glm::dmat3(1.0));
    glUniformMatrix3fv(at(p, "uLeapSpeed"), 1, GL_FALSE, glm::value_ptr(speed));
    const bool diagonal = speed[0][1] == 0.0f && speed[0][2] == 0.0f && speed[1][0] == 0.0f && speed[1][2] == 0.0f &&
                          speed[2][0] == 0.0f && speed[2][1] == 0.0f;
    glUniform1i(at(p, "uLeapAhead"), diagonal ? 1 : 0);
    const bool grid = plan.effects && displayedBlockGrid && gpu.hasLeapGrid();
    glUniform1i(at(p, "uLeapGrid"), grid ? 1 : 0);
}

}  // namespace

namespace {
// The scissor test on for a piece of the picture while it lives.
class PieceScissor {
public:
    explicit PieceScissor(std::optional<RefinePiece> piece) : on_(piece.has_value()) {
        if (!on_) return;
        glEnable(GL_SCISSOR_TEST);
        glScissor(piece->x, piece->y, piece->width, piece->height);
    }
    ~PieceScissor() {
        if (on_) glDisable(GL_SCISSOR_TEST);
    }
    PieceScissor(const PieceScissor&) = delete;
    PieceScissor& operator=(const PieceScissor&) = delete;

private:
    bool on_;
};
}  // namespace

Result<void> VolumeRenderer::render(GpuVolume& gpu, const VolumeRenderParams& params, const RenderTarget& target,
                                    const GpuRaycastOptions& options, std::optional<RefinePiece> piece) {
    VOLFOCUS_TRY(validateRaycast(params));
    if (options.countSamples && options.countFetches) {
        return Error{format("The options count the samples and the {} fetches in one pass; a pass's colour holds one "
                            "count, so render one pass for each.",
                            toString(*options.countFetches))};
    }
    VOLFOCUS_TRY(updateSceneTextures(gpu, params));
    const bool mip = params.raycast.mode == CompositeMode::Mip;
    const bool shading = params.lighting && !mip && !options.limitShader;
    // A MIP shows transparent tissue too: no clip to the occupied box, but
    // leaps over blocks that cannot outshine what the ray has seen.
    const bool skipping = options.emptySpaceSkipping && !mip && !options.limitShader;
    const bool leaping = options.emptySpaceSkipping && options.blockLeaping && !options.limitShader;
    const std::optional<CropBox> visible =
        skipping ? visibleCropBox(params.raycast.crop, gpu.emptySpace(), params.effects) : params.raycast.crop;

    target.bind();
    const PieceScissor scissor(piece);
    glDisable(GL_BLEND);
    glDisable(GL_DEPTH_TEST);
    glClearColor(0.0f, 0.0f, 0.0f, 0.0f);
    glClear(GL_COLOR_BUFFER_BIT);
    if (!visible) return success();

    const EffectPlan plan = planEffects(gpu, params, options);
    VOLFOCUS_TRY(const GLuint p,
                 programs_.get(raycastDefines({.effects = plan.effects,
                                               .direct = plan.direct,
                                               .highlight = plan.highlight,
                                               .mip = mip,
                                               .halfVolume = gpu.encoding() == VolumeEncoding::Half16,
                                               .limit = options.limitShader,
                                               .countSamples = options.countSamples,
                                               .countFetches = options.countFetches,
                                               .shading = shading,
                                               .gradientTexture = shading && gpu.hasGradientTexture()})));
    glUseProgram(p);
    gpu.bind(p, params.effects);
    setCameraUniforms(p, params.camera, target);
    setSamplingUniforms(p, gpu.volume().geometry(), params.raycast, *visible);
    const CropBox domain = params.effects ? params.effects->domain : CropBox{};
    setEffectUniforms(p, params.effects, plan, domain);
    if (shading) setShadingUniforms(p, *params.lighting);
    setLeapUniforms(p, gpu, plan, domain, leaping, options.displayedBlockGrid);

    glBindVertexArray(vertexArray_.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    if (const char* e = takeGlError()) return Error{format("Drawing the volume raised {}.", e)};
    return success();
}

}  // namespace volfocus::render
