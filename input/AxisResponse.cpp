#include "input/AxisResponse.h"

#include <algorithm>
#include <cmath>

namespace volfocus::input {

namespace {
double shapeMagnitude(double magnitude, const AxisResponse& response) {
    const double deadZone = std::clamp(response.deadZone, 0.0, 0.95);
    if (!std::isfinite(magnitude) || magnitude <= deadZone) return 0.0;
    const double t = std::min((magnitude - deadZone) / (1.0 - deadZone), 1.0);
    return std::pow(t, std::max(response.exponent, 0.1));
}
}  // namespace

double shapeAxis(double value, const AxisResponse& response) {
    if (!std::isfinite(value)) return 0.0;
    return std::copysign(shapeMagnitude(std::abs(value), response), value);
}

glm::dvec2 shapeStick(glm::dvec2 value, const AxisResponse& response) {
    if (!std::isfinite(value.x) || !std::isfinite(value.y)) return glm::dvec2(0.0);
    const double length = std::hypot(value.x, value.y);
    const double shaped = shapeMagnitude(length, response);
    if (shaped == 0.0) return glm::dvec2(0.0);
    return value * (shaped / length);
}

double normalizeSdlAxis(int value) { return std::clamp(static_cast<double>(value) / 32767.0, -1.0, 1.0); }

}  // namespace volfocus::input
