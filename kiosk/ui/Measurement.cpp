#include "kiosk/ui/Measurement.h"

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

}  // namespace volfocus::ui
