#include "core/CaseDefaults.h"

#include <cmath>

namespace volfocus {

const RenderPreset& startingPreset(std::string_view storedPreset, std::string_view modality, HuRange values) {
    if (const RenderPreset* stored = findPreset(storedPreset)) return *stored;
    return defaultPreset(modality, values.min, values.max);
}

std::optional<VoxelBox> bodyBox(const std::optional<BodyMask>& mask) {
    if (!mask || !mask->bodyFound) return std::nullopt;
    return VoxelBox{mask->boundsMin, mask->boundsMax};
}

Camera framedCamera(const VolumeGeometry& geometry, const std::optional<VoxelBox>& body, const Framing& framing) {
    const Camera start = frameVolume(geometry, framing.projection);
    if (!(framing.aspect > 0.0) || !std::isfinite(framing.aspect)) return start;
    const auto [lo, hi] = body.value_or(VoxelBox{glm::ivec3(0), geometry.dimensions - 1});
    return frameBox(start, voxelBoxCornersLps(geometry, lo, hi), framing.aspect, framing.marginFraction);
}

}  // namespace volfocus
