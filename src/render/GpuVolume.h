#pragma once
// The textures a frame samples: the volume as a 3D texture (16-bit HU kept
// 16-bit), the grey colour LUT of the transfer function (slices, MIP), the
// 3D view's colour LUT (a preset's colours and opacities) and the three
// effect LUTs of 6.8, each an N x 1 RGBA 2D texture read at texel centres.

#include "core/DisplayedBlockGrid.h"
#include "core/EffectLut.h"
#include "core/EmptySpaceMap.h"
#include "core/FocusContext.h"
#include "core/RenderPreset.h"
#include "core/Result.h"
#include "core/TransferFunction.h"
#include "core/Volume.h"
#include "render/EglContext.h"
#include "render/GlObjects.h"

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace volfocus::render {

enum class VolumeEncoding {
    Snorm16,  // R16_SNORM, EXT_texture_norm16: HU / 32767, filterable
    Half16,   // ES 3.0 core fallback: R16F, filterable everywhere; HU from
              // -2048 to 2048 exact, to 4096 within 1 HU (the CT range).
              // Splitting HU into two RG8 bytes was measured and dropped:
              // llvmpipe rounds filtered 8-bit texels to 8 bits, which puts
              // up to 256 HU of error into the high byte.
};

const char* toString(VolumeEncoding encoding);

// Snorm16 where the GL has EXT_texture_norm16, Half16 otherwise.
VolumeEncoding bestVolumeEncoding(const GlInfo& info);
// Float32 LUTs filter only with OES_texture_float_linear; Float16 otherwise.
LutFormat supportedLutFormat(const GlInfo& info, LutFormat wanted);

inline constexpr int kColourLutSize = 4096;

// Texture units the shaders are bound to.
inline constexpr int kVolumeUnit = 0;
inline constexpr int kColourLutUnit = 1;
inline constexpr int kEffectUnit = 2;  // x, y, z on 2, 3, 4
inline constexpr int kColourMapUnit = 5;
inline constexpr int kEmptySpaceUnit = 6;
inline constexpr int kBlockMaxUnit = 7;
inline constexpr int kEffectSlopeUnit = 8;  // x, y, z on 8, 9, 10: EffectLut::slopes
inline constexpr int kVolumeLutUnit = 11;
inline constexpr int kBodyMaskUnit = 12;
inline constexpr int kGradientUnit = 13;
inline constexpr int kLeapGridUnit = 14;
// ES 3.0 guarantees 2048 texels of width; longer colour maps are resampled.
inline constexpr int kMaxColourMapTexels = 2048;

struct GpuVolumeOptions {
    std::optional<VolumeEncoding> encoding;  // default: bestVolumeEncoding
    LutFormat effectFormat = kDefaultEffectLutFormat;
    int effectLutSize = kDefaultEffectLutSize;
    // Lighting reads the gradients from an RGB16F 3D texture of
    // core/Shading.h's packGradients (6 bytes a voxel beside the volume's 2)
    // instead of 6 volume fetches per lit sample, packed and uploaded whole
    // at creation (the CLI, the benchmark, tests; the kiosk packs them on
    // its loading thread and uploads them a slab a frame, startGradients).
    bool precomputedGradients = false;
};

class GpuVolume {
public:
    static Result<GpuVolume> create(const GlInfo& info, const Volume& volume, GpuVolumeOptions options = {});
    // With the volume's computeEmptySpaceRanges done beforehand (120-235 ms
    // for 512 x 512 x 183 voxels), off the thread that owns the GL context;
    // ranges of another volume are an error.
    static Result<GpuVolume> create(const GlInfo& info, const Volume& volume, EmptySpaceRanges ranges,
                                    GpuVolumeOptions options = {});

    // Rebuild a LUT only when its inputs differ from the last upload.
    // The grey LUT of the window ramps, which the slices and a MIP read.
    Result<void> setTransferFunction(const TransferFunction& tf);
    // The 3D view's LUT of classifyVolume (core/RenderPreset.h), with the
    // empty space map of its opacity. `preset` outlives the GpuVolume.
    Result<void> setClassification(const TransferFunction& tf, const RenderPreset* preset,
                                   const std::vector<glm::vec4>& colourMap);
    Result<void> setEffects(const std::optional<FocusContext>& effects);

    // The slices' optional colour map (SliceRenderParams::colourMap), an
    // N x 1 RGBA texture over the same value range as the colour LUT
    // (huToLut); uploaded only when it changes. Not empty.
    Result<void> setColourMap(const std::vector<glm::vec4>& entries);
    int colourMapSize() const { return colourMapSize_; }

    // The body mask of the 3D view (VolumeRenderParams::bodyMask): an R8 3D
    // texture of its cells, and the empty space ranges with what it hides
    // taken out (hideOutsideBody), built once per mask; none shows all. The
    // empty space map follows at the next setClassification.
    Result<void> setBodyMask(const BodyMask* mask);
    // The same texture and ranges made beforehand for `mask`, whose
    // hideOutsideBody took 200 ms on the full phantom: off the thread that
    // owns the GL context, as the case loads. `mask` stays where it is.
    Result<void> prepareBodyMask(const BodyMask& mask, EmptySpaceRanges masked);
    bool bodyMaskOn() const { return bodyMask_ != nullptr; }
    bool hasGradientTexture() const { return hasGradients_; }
    // The gradient texture from packGradients' halves, uploaded by
    // continueGradients a slab of whole slices at a time, so that no frame
    // waits for all of it; lighting reads the neighbours until the last slab
    // is in. A texture the driver cannot allocate leaves them to it.
    Result<void> startGradients(std::vector<std::uint16_t> packed);
    // Uploads slices of at most `bytes` (at least one); true once the
    // texture is complete and lighting reads it.
    Result<bool> continueGradients(std::size_t bytes);
    bool gradientsPending() const { return !pendingGradients_.empty(); }

    // Changes the effect LUTs' storage; they are rebuilt at the next setEffects.
    Result<void> setEffectLutFormat(LutFormat format, int size);

    // Binds the textures to their units for `program` (in use) and sets
    // the uniforms both the ray caster and the slices read them with: the
    // samplers, the colour LUT's HU scale and size, the effect LUTs' size,
    // range scaling and domain (`effects`' crop box) and the highlight colour.
    void bind(GLuint program, const std::optional<FocusContext>& effects) const;

    const Volume& volume() const { return *volume_; }
    VolumeEncoding encoding() const { return encoding_; }
    LutFormat effectFormat() const { return effectFormat_; }
    int effectLutSize() const { return effectLutSize_; }
    const EffectLut& effectLut() const { return effectLut_; }
    // core/EffectLut.h's originalSpeedBound of effectLut(), kept with it.
    const glm::dmat3& originalSpeedBound() const { return originalSpeedBound_; }
    // core/DisplayedBlockGrid.h of the effects and effectLut() over the empty space map's
    // sub-blocks, as an RG32F texture (bounds per boundary, one row per
    // axis) on kLeapGridUnit; false for the volume lens, which has none.
    bool hasLeapGrid() const { return hasLeapGrid_; }
    // For the last transfer function, as the colour LUT filters it; bound
    // as an R8UI 3D texture of its subBlockLeapCodes (with the body mask's
    // kLeapCodeInsideBody while it is on) to kEmptySpaceUnit.
    const EmptySpaceMap& emptySpace() const { return emptySpace_; }
    // Computed at upload (less what the body mask hides while it is on). The
    // largest HU of every block and its BlockRanges::insideBody (0 without
    // the mask) as an RG16I 3D texture on kBlockMaxUnit, for MIP's skipping
    // and its mask reads.
    const EmptySpaceRanges& emptySpaceRanges() const { return bodyMask_ ? maskedRanges_ : ranges_; }
    bool hasEffects() const { return hasEffects_; }
    // How often the effect LUTs were built whole, and how often only their
    // attenuation channel was refreshed (a camera turn under viewpoint
    // attenuation): what the tests check "rebuilt only when changed" by.
    int effectLutBuilds() const { return effectLutBuilds_; }
    int attenuationRefreshes() const { return attenuationRefreshes_; }
    // hu -> colour LUT coordinate: u = hu * x + y
    glm::vec2 huToLut() const;

private:
    GpuVolume() = default;
    Result<void> uploadBlockMax();
    Result<void> uploadLeapGrid(const FocusContext& effects);
    Result<void> uploadBodyMask(const BodyMask& mask, EmptySpaceRanges masked);

    std::optional<Volume> volume_;
    VolumeEncoding encoding_ = VolumeEncoding::Snorm16;
    LutFormat effectFormat_ = LutFormat::Float32;
    bool floatLinear_ = false;
    int effectLutSize_ = 0;
    Texture volumeTexture_;
    Texture colourLut_;
    Texture volumeLut_;
    Texture effectTextures_[3];
    Texture slopeTextures_[3];
    Texture colourMap_;
    EmptySpaceRanges ranges_;
    const BodyMask* bodyMask_ = nullptr;
    const BodyMask* maskedFor_ = nullptr;  // the mask maskedRanges_ and bodyTexture_ hold
    EmptySpaceRanges maskedRanges_;
    Texture bodyTexture_;
    Texture gradientTexture_;
    bool hasGradients_ = false;
    std::vector<std::uint16_t> pendingGradients_;
    int gradientSlicesDone_ = 0;
    std::vector<std::uint8_t> leapCodes_;
    EmptySpaceMap emptySpace_;
    Texture emptySpaceTexture_;
    Texture blockMaxTexture_;
    Texture leapGridTexture_;
    bool hasLeapGrid_ = false;
    std::vector<glm::vec4> lastColourMap_;
    int colourMapSize_ = 0;
    std::optional<TransferFunction> lastTransfer_;
    struct Classification {
        TransferFunction transfer;
        const RenderPreset* preset = nullptr;
        std::vector<glm::vec4> colourMap;
        bool operator==(const Classification&) const = default;
    };
    std::optional<Classification> lastClassification_;
    double huMin_ = 0.0;
    double huMax_ = 1.0;
    EffectLut effectLut_;
    glm::dmat3 originalSpeedBound_{1.0};
    std::optional<FocusContext> lastEffects_;
    bool hasEffects_ = false;
    int effectLutBuilds_ = 0;
    int attenuationRefreshes_ = 0;
};

}  // namespace volfocus::render
