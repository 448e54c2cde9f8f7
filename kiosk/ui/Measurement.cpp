#include "kiosk/ui/Measurement.h"

#include "core/Format.h"

namespace volfocus::ui {

const char* toString(MeasurementKind kind) {
    constexpr const char* names[] = {"distance", "dome", "neck", "height"};
    return names[static_cast<int>(kind)];
}

std::optional<std::size_t> domeOfNeck(const std::vector<Measurement>& measurements, std::size_t neck) {
    if (neck == 0 || neck >= measurements.size() || measurements[neck].kind != MeasurementKind::NeckWidth)
        return std::nullopt;
    if (measurements[neck - 1].kind != MeasurementKind::DomeWidth) return std::nullopt;
    return neck - 1;
}

Result<DomeNeckRatio> domeNeckRatioOf(const std::vector<Measurement>& measurements, std::size_t neck,
                                      const VolumeGeometry& geometry) {
    const auto dome = domeOfNeck(measurements, neck);
    if (!dome) return Error{volfocus::format("Measurement {} is no neck placed after a dome.", neck + 1)};
    auto width = [&](const Measurement& m) { return widthBetween(geometry, m.fromLps, m.toLps); };
    return domeNeckRatio(width(measurements[*dome]), width(measurements[neck]));
}

std::optional<std::size_t> neckOfHeight(const std::vector<Measurement>& measurements, std::size_t height) {
    if (height == 0 || height >= measurements.size() || measurements[height].kind != MeasurementKind::DomeHeight)
        return std::nullopt;
    if (measurements[height - 1].kind != MeasurementKind::NeckWidth) return std::nullopt;
    return height - 1;
}

Result<AspectRatio> aspectRatioOf(const std::vector<Measurement>& measurements, std::size_t height,
                                  const VolumeGeometry& geometry) {
    const auto neck = neckOfHeight(measurements, height);
    if (!neck) return Error{volfocus::format("Measurement {} is no height placed after a neck.", height + 1)};
    const Measurement& n = measurements[*neck];
    const Measurement& h = measurements[height];
    return aspectRatio(widthBetween(geometry, h.fromLps, h.toLps), widthBetween(geometry, n.fromLps, n.toLps));
}

}  // namespace volfocus::ui
