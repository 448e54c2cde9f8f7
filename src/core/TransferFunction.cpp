#include "core/TransferFunction.h"

#include "core/Format.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

namespace {
Result<void> validateRamp(const WindowRamp& r, const char* name) {
    if (!std::isfinite(r.centre) || !std::isfinite(r.width) || r.width < 1.0) {
        return Error{format("The {} ramp (centre {} HU, width {} HU) needs a finite centre and a width "
                            "of at least 1 HU.",
                            name, r.centre, r.width)};
    }
    return success();
}
}  // namespace

Result<void> validateTransferFunction(const TransferFunction& tf) {
    VOLFOCUS_TRY(validateRamp(tf.colour, "colour"));
    return validateRamp(tf.opacity, "opacity");
}

double rampValue(const WindowRamp& ramp, double hu) {
    const double w = std::max(ramp.width, 1.0);
    if (w <= 1.0) {
        return hu <= ramp.centre - 0.5 ? 0.0 : 1.0;
    }
    return std::clamp((hu - (ramp.centre - 0.5)) / (w - 1.0) + 0.5, 0.0, 1.0);
}

Result<ColourLut> buildColourLut(const TransferFunction& tf, double huMin, double huMax, int size) {
    VOLFOCUS_TRY(validateTransferFunction(tf));
    if (!std::isfinite(huMin) || !std::isfinite(huMax) || huMax <= huMin) {
        return Error{format("The colour LUT range {} to {} HU is empty.", huMin, huMax)};
    }
    if (size < 2 || size > 65536) {
        return Error{format("A colour LUT of {} entries was asked for; it needs 2 to 65536.", size)};
    }
    ColourLut lut{huMin, huMax, std::vector<glm::vec4>(static_cast<std::size_t>(size))};
    for (int i = 0; i < size; ++i) {
        const double hu = huMin + (huMax - huMin) * i / (size - 1);
        const auto grey = static_cast<float>(rampValue(tf.colour, hu));
        const auto alpha = static_cast<float>(rampValue(tf.opacity, hu));
        lut.entries[static_cast<std::size_t>(i)] = glm::vec4(grey, grey, grey, alpha);
    }
    return lut;
}

}  // namespace volfocus
