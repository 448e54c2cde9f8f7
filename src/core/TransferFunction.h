#pragma once
// The transfer function of the colour map editor (7.2.5): a colour ramp and
// an opacity ramp over Hounsfield units, each set by window centre and width,
// turned into an RGBA lookup table.
//
// Width is the full width of the ramp, as in DICOM's Window Width (0028,1051)
// and on every scanner console; the thesis' w is the half-width (c - w to
// c + w), so thesis values convert as width = 2 w.

#include "core/Result.h"
#include "core/Volume.h"

#include <glm/vec4.hpp>

#include <vector>

namespace volfocus {

struct WindowRamp {
    double centre = 0.0;  // HU mapped to half grey / half opacity
    double width = 1.0;   // HU from the ramp's start to its end, >= 1

    bool operator==(const WindowRamp&) const = default;
};

struct TransferFunction {
    WindowRamp colour{300.0, 800.0};
    WindowRamp opacity{250.0, 500.0};

    bool operator==(const TransferFunction&) const = default;
};

Result<void> validateTransferFunction(const TransferFunction& tf);

// DICOM's linear VOI function (PS3.3 C.11.2.1.2.1), 0 to 1:
// 0 below c - 0.5 - (w - 1) / 2, 1 above c - 0.5 + (w - 1) / 2, linear between.
double rampValue(const WindowRamp& ramp, double hu);

// entries[i] is the colour of HU huMin + i * (huMax - huMin) / (N - 1):
// grey levels from the colour ramp, alpha from the opacity ramp.
struct ColourLut {
    double huMin = 0.0;
    double huMax = 0.0;
    std::vector<glm::vec4> entries;
};

Result<ColourLut> buildColourLut(const TransferFunction& tf, double huMin, double huMax, int size);

}  // namespace volfocus
