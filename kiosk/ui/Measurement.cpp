#include "kiosk/ui/Measurement.h"

#include "core/Format.h"

namespace volfocus::ui {

const char* toString(MeasurementKind kind) {
    constexpr const char* names[] = {"distance", "dome", "neck"};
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

}  // namespace volfocus::ui
