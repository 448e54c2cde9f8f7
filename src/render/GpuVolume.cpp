#include "render/GpuVolume.h"

#include "core/Format.h"
#include "core/Half.h"
#include "core/LutFile.h"
#include "render/ShaderProgram.h"

#include <GLES3/gl3ext.h>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <limits>
#include <utility>
#include <vector>

#ifndef GL_R16_SNORM_EXT
#define GL_R16_SNORM_EXT 0x8F98
#endif

namespace volfocus::render {

const char* toString(VolumeEncoding encoding) { return encoding == VolumeEncoding::Snorm16 ? "snorm16" : "half16"; }

VolumeEncoding bestVolumeEncoding(const GlInfo& info) {
    return info.hasExtension("GL_EXT_texture_norm16") ? VolumeEncoding::Snorm16 : VolumeEncoding::Half16;
}

LutFormat supportedLutFormat(const GlInfo& info, LutFormat wanted) {
    if (wanted == LutFormat::Float32 && !info.hasExtension("GL_OES_texture_float_linear")) {
        return LutFormat::Float16;
    }
    return wanted;
}

namespace {

// A texture of one texel a voxel, filtered as trilinear samples of the
// volume are (the reference's sampleTrilinear).
void voxelTextureParameters() {
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_3D, GL_TEXTURE_WRAP_R, GL_CLAMP_TO_EDGE);
}

// One texel per block, cell or boundary, read by texelFetch: integer and
// 32-bit float textures are complete only with nearest filtering.
void nearestParameters(GLenum target = GL_TEXTURE_3D) {
    glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
    glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

void lutParameters() {
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
}

// Uploads RGBA texels to an N x 1 texture in the given format; float data
// goes up as float (GL converts to half for RGBA16F).
void uploadRgba(GLuint texture, LutFormat format, const std::vector<glm::vec4>& texels, const glm::vec4& scale,
                const glm::vec4& bias) {
    const auto n = static_cast<GLsizei>(texels.size());
    glBindTexture(GL_TEXTURE_2D, texture);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    if (format == LutFormat::Unorm8) {
        std::vector<std::uint8_t> bytes(texels.size() * 4);
        for (std::size_t i = 0; i < texels.size(); ++i) {
            for (int c = 0; c < 4; ++c) {
                const float v = (texels[i][c] - bias[c]) / scale[c] * 255.0f;
                bytes[i * 4 + static_cast<std::size_t>(c)] =
                    static_cast<std::uint8_t>(std::clamp(std::lround(v), 0L, 255L));
            }
        }
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, n, 1, 0, GL_RGBA, GL_UNSIGNED_BYTE, bytes.data());
    } else {
        const GLint internal = format == LutFormat::Float32 ? GL_RGBA32F : GL_RGBA16F;
        glTexImage2D(GL_TEXTURE_2D, 0, internal, n, 1, 0, GL_RGBA, GL_FLOAT, texels.data());
    }
    lutParameters();
}

// The largest HU that the colour LUT, filtered as the GPU filters it, maps
// to opacity exactly 0: a sample lands between texels i and i + 1, so one
// below the last texel of the leading transparent run keeps both of them in
// it; less the rounding of the volume texture (R16F: 1 HU in 1024).
double transparentUpToHu(const ColourLut& lut) {
    const auto& e = lut.entries;
    std::size_t run = 0;
    while (run < e.size() && e[run].a == 0.0f) ++run;
    if (run == e.size()) return std::numeric_limits<double>::infinity();
    if (run < 2) return -std::numeric_limits<double>::infinity();
    const double hu =
        lut.huMin + (lut.huMax - lut.huMin) * static_cast<double>(run - 2) / static_cast<double>(e.size() - 1);
    return hu - 1.0 - std::abs(hu) / 1024.0;
}

// Everything of a FocusContext but the gaze, which a camera turn changes.
bool sameExceptGaze(const FocusContext& a, const FocusContext& b) {
    return a.params == b.params && std::equal(std::begin(a.axes), std::end(a.axes), std::begin(b.axes));
}

}  // namespace

Result<GpuVolume> GpuVolume::create(const GlInfo& info, const Volume& volume, GpuVolumeOptions options) {
    return create(info, volume, computeEmptySpaceRanges(volume), options);
}

Result<GpuVolume> GpuVolume::create(const GlInfo& info, const Volume& volume, EmptySpaceRanges ranges,
                                    GpuVolumeOptions options) {
    const glm::ivec3 n = volume.dimensions();
    const glm::ivec3 blockVoxels = emptySpaceBlockVoxels(volume.spacingMm());
    if (ranges.blocks.voxels != n || ranges.subBlocks.voxels != n || ranges.blocks.blockVoxels != blockVoxels ||
        ranges.subBlocks.blockVoxels != subBlockVoxels(blockVoxels)) {
        const glm::ivec3 v = ranges.blocks.voxels;
        const glm::ivec3 b = ranges.blocks.blockVoxels;
        return Error{format("The empty space ranges given are of a volume of {} x {} x {} voxels in blocks of "
                            "{} x {} x {}; this volume has {} x {} x {} voxels in blocks of {} x {} x {}.",
                            v.x, v.y, v.z, b.x, b.y, b.z, n.x, n.y, n.z, blockVoxels.x, blockVoxels.y, blockVoxels.z)};
    }
    GpuVolume g;
    g.volume_ = volume;
    g.encoding_ = options.encoding.value_or(bestVolumeEncoding(info));
    if (g.encoding_ == VolumeEncoding::Snorm16 && !info.hasExtension("GL_EXT_texture_norm16")) {
        return Error{"The 16-bit volume texture needs GL_EXT_texture_norm16, which this GL lacks."};
    }
    g.floatLinear_ = info.hasExtension("GL_OES_texture_float_linear");
    if (options.effectFormat == LutFormat::Float32 && !g.floatLinear_) {
        return Error{"Float32 effect LUTs need GL_OES_texture_float_linear, which this GL lacks; use float16."};
    }
    if (options.effectLutSize < 2 || options.effectLutSize > kMaxEffectLutSize) {
        return Error{format("An effect LUT of {} texels was asked for; it needs 2 to {}.", options.effectLutSize,
                            kMaxEffectLutSize)};
    }
    g.effectFormat_ = options.effectFormat;
    g.effectLutSize_ = options.effectLutSize;

    GLint max3d = 0;
    glGetIntegerv(GL_MAX_3D_TEXTURE_SIZE, &max3d);
    if (n.x > max3d || n.y > max3d || n.z > max3d) {
        return Error{format("The volume of {} x {} x {} voxels exceeds this GL's 3D texture limit of {}.", n.x, n.y,
                            n.z, max3d)};
    }
    g.volumeTexture_ = makeTexture();
    glBindTexture(GL_TEXTURE_3D, g.volumeTexture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    const auto voxels = volume.voxels();
    if (g.encoding_ == VolumeEncoding::Snorm16) {
        glTexImage3D(GL_TEXTURE_3D, 0, GL_R16_SNORM_EXT, n.x, n.y, n.z, 0, GL_RED, GL_SHORT, voxels.data());
    } else {
        std::vector<std::uint16_t> halves(voxels.size());
        for (std::size_t i = 0; i < voxels.size(); ++i) halves[i] = floatToHalf(static_cast<float>(voxels[i]));
        glTexImage3D(GL_TEXTURE_3D, 0, GL_R16F, n.x, n.y, n.z, 0, GL_RED, GL_HALF_FLOAT, halves.data());
    }
    voxelTextureParameters();
    if (const char* e = takeGlError()) {
        return Error{
            format("Uploading the {} x {} x {} volume as {} raised {}.", n.x, n.y, n.z, toString(g.encoding_), e)};
    }
    const HuRange range = volume.huRange();
    g.huMin_ = range.min;
    g.huMax_ = range.max > range.min ? range.max : range.min + 1.0;
    g.colourLut_ = makeTexture();
    g.volumeLut_ = makeTexture();
    g.colourMap_ = makeTexture();
    for (auto& t : g.effectTextures_) t = makeTexture();
    for (auto& t : g.slopeTextures_) t = makeTexture();
    g.ranges_ = std::move(ranges);
    g.emptySpaceTexture_ = makeTexture();
    g.blockMaxTexture_ = makeTexture();
    g.bodyTexture_ = makeTexture();
    g.gradientTexture_ = makeTexture();
    g.leapGridTexture_ = makeTexture();
    if (options.precomputedGradients) {
        VOLFOCUS_TRY(g.startGradients(packGradients(volume)));
        VOLFOCUS_TRY(g.continueGradients(std::numeric_limits<std::size_t>::max()));
    }
    VOLFOCUS_TRY(g.uploadBlockMax());
    return g;
}

Result<void> GpuVolume::startGradients(std::vector<std::uint16_t> packed) {
    const glm::ivec3 n = volume_->dimensions();
    if (packed.size() != volume_->geometry().voxelCount() * 3) {
        return Error{format("The gradients hold {} values; the {} x {} x {} volume needs 3 a voxel.", packed.size(),
                            n.x, n.y, n.z)};
    }
    hasGradients_ = false;
    gradientSlicesDone_ = 0;
    glBindTexture(GL_TEXTURE_3D, gradientTexture_.id());
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RGB16F, n.x, n.y, n.z, 0, GL_RGB, GL_HALF_FLOAT, nullptr);
    voxelTextureParameters();
    // GL_OUT_OF_MEMORY: no texture, and the neighbours light as before.
    if (takeGlError()) return success();
    pendingGradients_ = std::move(packed);
    return success();
}

Result<bool> GpuVolume::continueGradients(std::size_t bytes) {
    if (pendingGradients_.empty()) return hasGradients_;
    const glm::ivec3 n = volume_->dimensions();
    const std::size_t sliceValues = static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) * 3;
    const auto fit =
        static_cast<int>(std::min<std::size_t>(bytes / (sliceValues * 2), std::numeric_limits<int>::max()));
    const int slices = std::clamp(fit, 1, n.z - gradientSlicesDone_);
    glBindTexture(GL_TEXTURE_3D, gradientTexture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
    glTexSubImage3D(GL_TEXTURE_3D, 0, 0, 0, gradientSlicesDone_, n.x, n.y, slices, GL_RGB, GL_HALF_FLOAT,
                    pendingGradients_.data() + static_cast<std::size_t>(gradientSlicesDone_) * sliceValues);
    if (const char* e = takeGlError()) {
        pendingGradients_ = {};
        return Error{format("Uploading slices {} to {} of the gradients of {} x {} x {} voxels raised {}.",
                            gradientSlicesDone_, gradientSlicesDone_ + slices - 1, n.x, n.y, n.z, e)};
    }
    gradientSlicesDone_ += slices;
    if (gradientSlicesDone_ < n.z) return false;
    pendingGradients_ = {};
    hasGradients_ = true;
    return true;
}

Result<void> GpuVolume::setTransferFunction(const TransferFunction& tf) {
    if (lastTransfer_ && *lastTransfer_ == tf) {
        return success();
    }
    VOLFOCUS_TRY(auto lut, buildColourLut(tf, huMin_, huMax_, kColourLutSize));
    uploadRgba(colourLut_.id(), floatLinear_ ? LutFormat::Float32 : LutFormat::Float16, lut.entries, glm::vec4(1.0f),
               glm::vec4(0.0f));
    if (const char* e = takeGlError()) return Error{format("Uploading the colour LUT raised {}.", e)};
    lastTransfer_ = tf;
    return success();
}

Result<void> GpuVolume::setClassification(const TransferFunction& tf, const RenderPreset* preset,
                                          const std::vector<glm::vec4>& colourMap) {
    Classification wanted{tf, preset, colourMap};
    if (lastClassification_ && *lastClassification_ == wanted) {
        return success();
    }
    VOLFOCUS_TRY(auto lut, buildVolumeColourLut(tf, preset, colourMap, huMin_, huMax_, kColourLutSize));
    uploadRgba(volumeLut_.id(), floatLinear_ ? LutFormat::Float32 : LutFormat::Float16, lut.entries, glm::vec4(1.0f),
               glm::vec4(0.0f));
    if (const char* e = takeGlError()) return Error{format("Uploading the 3D view's colour LUT raised {}.", e)};
    // The map depends on the opacity alone: a change of the colour window
    // leaves it as it is.
    const double transparentUpTo = transparentUpToHu(lut);
    if (!leapCodes_.empty() && emptySpace_.transparentUpToHu == transparentUpTo) {
        lastClassification_ = std::move(wanted);
        return success();
    }
    const EmptySpaceRanges& ranges = emptySpaceRanges();
    emptySpace_ = buildEmptySpaceMap(ranges.blocks, transparentUpTo);
    subBlockLeapCodes(emptySpace_, ranges.subBlocks, leapCodes_);
    const glm::ivec3 b = ranges.subBlocks.blocks;
    glBindTexture(GL_TEXTURE_3D, emptySpaceTexture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R8UI, b.x, b.y, b.z, 0, GL_RED_INTEGER, GL_UNSIGNED_BYTE, leapCodes_.data());
    nearestParameters();
    if (const char* e = takeGlError()) {
        leapCodes_.clear();  // not uploaded: the next call tries again
        return Error{format("Uploading the empty space map of {} x {} x {} sub-blocks raised {}.", b.x, b.y, b.z, e)};
    }
    lastClassification_ = std::move(wanted);
    return success();
}

Result<void> GpuVolume::uploadBlockMax() {
    const BlockRanges& blocks = emptySpaceRanges().blocks;
    const glm::ivec3 b = blocks.blocks;
    const bool marked = blocks.insideBody.size() == blocks.max.size();
    std::vector<std::int16_t> texels(2 * blocks.max.size());
    for (std::size_t i = 0; i < blocks.max.size(); ++i) {
        texels[2 * i] = blocks.max[i];
        texels[2 * i + 1] = marked ? blocks.insideBody[i] : 0;
    }
    glBindTexture(GL_TEXTURE_3D, blockMaxTexture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_RG16I, b.x, b.y, b.z, 0, GL_RG_INTEGER, GL_SHORT, texels.data());
    nearestParameters();
    if (const char* e = takeGlError()) {
        return Error{format("Uploading the largest HU of {} x {} x {} blocks raised {}.", b.x, b.y, b.z, e)};
    }
    return success();
}

Result<void> GpuVolume::setBodyMask(const BodyMask* mask) {
    if (mask == bodyMask_) return success();
    if (mask && mask->dimensions != volume_->dimensions()) {
        const glm::ivec3 m = mask->dimensions, v = volume_->dimensions();
        return Error{format("A body mask of {} x {} x {} voxels cannot hide parts of a {} x {} x {} volume.", m.x, m.y,
                            m.z, v.x, v.y, v.z)};
    }
    if (mask && mask != maskedFor_) {
        VOLFOCUS_TRY(uploadBodyMask(*mask, hideOutsideBody(ranges_, *mask)));
    }
    bodyMask_ = mask;
    // The map and the blocks' largest HU follow the ranges now in use.
    leapCodes_.clear();
    lastClassification_.reset();
    return uploadBlockMax();
}

Result<void> GpuVolume::prepareBodyMask(const BodyMask& mask, EmptySpaceRanges masked) {
    if (mask.dimensions != volume_->dimensions() || masked.blocks.blocks != ranges_.blocks.blocks ||
        masked.subBlocks.blocks != ranges_.subBlocks.blocks) {
        const glm::ivec3 m = mask.dimensions, v = volume_->dimensions();
        return Error{format("A body mask of {} x {} x {} voxels or its empty space ranges cannot hide parts of a "
                            "{} x {} x {} volume.",
                            m.x, m.y, m.z, v.x, v.y, v.z)};
    }
    return uploadBodyMask(mask, std::move(masked));
}

Result<void> GpuVolume::uploadBodyMask(const BodyMask& mask, EmptySpaceRanges masked) {
    maskedRanges_ = std::move(masked);
    const glm::ivec3 c = mask.cells;
    glBindTexture(GL_TEXTURE_3D, bodyTexture_.id());
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage3D(GL_TEXTURE_3D, 0, GL_R8, c.x, c.y, c.z, 0, GL_RED, GL_UNSIGNED_BYTE, mask.inside.data());
    nearestParameters();
    if (const char* e = takeGlError()) {
        maskedFor_ = nullptr;
        return Error{format("Uploading the body mask of {} x {} x {} cells raised {}.", c.x, c.y, c.z, e)};
    }
    maskedFor_ = &mask;
    return success();
}

Result<void> GpuVolume::setColourMap(const std::vector<glm::vec4>& entries) {
    if (entries.empty()) return Error{"A colour map needs at least one entry."};
    if (entries == lastColourMap_) return success();
    std::vector<glm::vec4> texels = entries;
    if (texels.size() == 1) texels.push_back(texels[0]);
    if (texels.size() > static_cast<std::size_t>(kMaxColourMapTexels)) {
        // Resampled at the texel positions, as the reference interpolates.
        texels.resize(static_cast<std::size_t>(kMaxColourMapTexels));
        for (int i = 0; i < kMaxColourMapTexels; ++i) {
            const double hu = huMin_ + (huMax_ - huMin_) * i / (kMaxColourMapTexels - 1);
            texels[static_cast<std::size_t>(i)] = glm::vec4(colourMapAt(entries, huMin_, huMax_, hu));
        }
    }
    uploadRgba(colourMap_.id(), floatLinear_ ? LutFormat::Float32 : LutFormat::Float16, texels, glm::vec4(1.0f),
               glm::vec4(0.0f));
    if (const char* e = takeGlError()) {
        return Error{format("Uploading the colour map of {} entries raised {}.", entries.size(), e)};
    }
    lastColourMap_ = entries;
    colourMapSize_ = static_cast<int>(texels.size());
    return success();
}

Result<void> GpuVolume::setEffects(const std::optional<FocusContext>& effects) {
    hasEffects_ = effects.has_value();
    if (!effects) return success();
    const bool sameStorage = effectLut_.size == effectLutSize_ && effectLut_.format == effectFormat_;
    if (sameStorage && lastEffects_ && sameExceptGaze(*lastEffects_, *effects)) {
        if (lastEffects_->gaze == effects->gaze) return success();
        // A camera turn: only viewpoint attenuation depends on the gaze.
        lastEffects_->gaze = effects->gaze;
        if (effects->params.attenuation.mode != AttenuationMode::Viewpoint) return success();
        refreshAttenuation(effectLut_, *effects);
        ++attenuationRefreshes_;
    } else {
        VOLFOCUS_TRY(auto lut, buildEffectLut(*effects, effectLutSize_, effectFormat_));
        effectLut_ = std::move(lut);
        // The mapping's channels only: a refreshed attenuation keeps it.
        originalSpeedBound_ = volfocus::originalSpeedBound(effectLut_);
        VOLFOCUS_TRY(uploadLeapGrid(*effects));
        lastEffects_ = effects;
        ++effectLutBuilds_;
        // RG16F filters everywhere in ES 3.0; 11 bits of slope are plenty
        // for a normal.
        for (int a = 0; a < 3; ++a) {
            glBindTexture(GL_TEXTURE_2D, slopeTextures_[a].id());
            glTexImage2D(GL_TEXTURE_2D, 0, GL_RG16F, effectLut_.size, 1, 0, GL_RG, GL_FLOAT,
                         effectLut_.slopes[a].data());
            lutParameters();
        }
    }
    for (int a = 0; a < 3; ++a) {
        uploadRgba(effectTextures_[a].id(), effectFormat_, effectLut_.texels[a], effectLut_.scale[a],
                   effectLut_.bias[a]);
    }
    if (const char* e = takeGlError()) return Error{format("Uploading the effect LUTs raised {}.", e)};
    return success();
}

Result<void> GpuVolume::uploadLeapGrid(const FocusContext& effects) {
    const glm::ivec3 subBlockVoxels = ranges_.subBlocks.blockVoxels;
    const auto grid = displayedBlockGrid(effects, effectLut_, volume_->dimensions(), subBlockVoxels, kLeapSlackVoxels);
    hasLeapGrid_ = grid.has_value();
    if (!grid) return success();
    const int width = std::max({grid->boundaries.x, grid->boundaries.y, grid->boundaries.z});
    std::vector<glm::vec2> texels(static_cast<std::size_t>(width) * 3);
    for (int a = 0; a < 3; ++a) std::copy(grid->bounds[a].begin(), grid->bounds[a].end(), texels.begin() + a * width);
    glBindTexture(GL_TEXTURE_2D, leapGridTexture_.id());
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RG32F, width, 3, 0, GL_RG, GL_FLOAT, texels.data());
    nearestParameters(GL_TEXTURE_2D);
    if (const char* e = takeGlError()) return Error{format("Uploading the displayed block grid raised {}.", e)};
    return success();
}

Result<void> GpuVolume::setEffectLutFormat(LutFormat format, int size) {
    if (format == LutFormat::Float32 && !floatLinear_) {
        return Error{"Float32 effect LUTs need GL_OES_texture_float_linear, which this GL lacks; use float16."};
    }
    if (size < 2 || size > kMaxEffectLutSize) {
        return Error{
            volfocus::format("An effect LUT of {} texels was asked for; it needs 2 to {}.", size, kMaxEffectLutSize)};
    }
    effectFormat_ = format;
    effectLutSize_ = size;
    return success();
}

void GpuVolume::bind(GLuint program, const std::optional<FocusContext>& effects) const {
    const auto at = [&](const char* name) { return glGetUniformLocation(program, name); };
    glUniform1i(at("uVolume"), kVolumeUnit);
    glUniform1i(at("uColourLut"), kColourLutUnit);
    glUniform1i(at("uVolumeLut"), kVolumeLutUnit);
    glUniform1i(at("uBody"), kBodyMaskUnit);
    glUniform1i(at("uGradient"), kGradientUnit);
    glUniform1i(at("uBodyMask"), bodyMask_ ? 1 : 0);
    if (bodyMask_) setUniform(program, "uBodyCellVoxels", glm::dvec3(bodyMask_->cellVoxels));
    glUniform1i(at("uEffectX"), kEffectUnit);
    glUniform1i(at("uEffectY"), kEffectUnit + 1);
    glUniform1i(at("uEffectZ"), kEffectUnit + 2);
    glUniform1i(at("uSlopeX"), kEffectSlopeUnit);
    glUniform1i(at("uSlopeY"), kEffectSlopeUnit + 1);
    glUniform1i(at("uSlopeZ"), kEffectSlopeUnit + 2);
    glUniform1i(at("uColourMap"), kColourMapUnit);
    glUniform1i(at("uEmptySpace"), kEmptySpaceUnit);
    glUniform1i(at("uBlockMax"), kBlockMaxUnit);
    glUniform1i(at("uLeapGridBounds"), kLeapGridUnit);
    const glm::vec2 lut = huToLut();
    glUniform2f(at("uHuToLut"), lut.x, lut.y);
    glUniform1f(at("uColourLutSize"), static_cast<float>(kColourLutSize));
    glUniform1f(at("uEffectLutSize"), static_cast<float>(effectLutSize_));
    glUniform4fv(at("uEffectScale"), 3, glm::value_ptr(effectLut_.scale[0]));
    glUniform4fv(at("uEffectBias"), 3, glm::value_ptr(effectLut_.bias[0]));
    // The LUTs span the effects' domain: the shaders read them at
    // (x - uEffectMin) / uEffectSize.
    const CropBox domain = effects ? effects->domain : CropBox{};
    setUniform(program, "uEffectMin", domain.min);
    setUniform(program, "uEffectSize", domain.size());
    setUniform(program, "uHighlightColour", effects ? effects->params.highlight.colour : glm::dvec3(0.0));

    glActiveTexture(GL_TEXTURE0 + kVolumeUnit);
    glBindTexture(GL_TEXTURE_3D, volumeTexture_.id());
    glActiveTexture(GL_TEXTURE0 + kColourLutUnit);
    glBindTexture(GL_TEXTURE_2D, colourLut_.id());
    glActiveTexture(GL_TEXTURE0 + kVolumeLutUnit);
    glBindTexture(GL_TEXTURE_2D, volumeLut_.id());
    glActiveTexture(GL_TEXTURE0 + kBodyMaskUnit);
    glBindTexture(GL_TEXTURE_3D, bodyTexture_.id());
    glActiveTexture(GL_TEXTURE0 + kGradientUnit);
    glBindTexture(GL_TEXTURE_3D, gradientTexture_.id());
    for (int a = 0; a < 3; ++a) {
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + kEffectUnit + a));
        glBindTexture(GL_TEXTURE_2D, effectTextures_[a].id());
        glActiveTexture(static_cast<GLenum>(GL_TEXTURE0 + kEffectSlopeUnit + a));
        glBindTexture(GL_TEXTURE_2D, slopeTextures_[a].id());
    }
    glActiveTexture(GL_TEXTURE0 + kColourMapUnit);
    glBindTexture(GL_TEXTURE_2D, colourMap_.id());
    glActiveTexture(GL_TEXTURE0 + kEmptySpaceUnit);
    glBindTexture(GL_TEXTURE_3D, emptySpaceTexture_.id());
    glActiveTexture(GL_TEXTURE0 + kBlockMaxUnit);
    glBindTexture(GL_TEXTURE_3D, blockMaxTexture_.id());
    glActiveTexture(GL_TEXTURE0 + kLeapGridUnit);
    glBindTexture(GL_TEXTURE_2D, leapGridTexture_.id());
    glActiveTexture(GL_TEXTURE0);
}

glm::vec2 GpuVolume::huToLut() const {
    const double scale = 1.0 / (huMax_ - huMin_);
    return {static_cast<float>(scale), static_cast<float>(-huMin_ * scale)};
}

}  // namespace volfocus::render
