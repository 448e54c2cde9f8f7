#pragma once
// IEEE 754 binary16, to measure what a half-float texture stores.

#include <cstdint>

namespace volfocus {

// Round to nearest, ties to even; overflow gives infinity, NaN stays NaN.
uint16_t floatToHalf(float value);
float halfToFloat(uint16_t half);

inline float roundToHalf(float value) { return halfToFloat(floatToHalf(value)); }

}  // namespace volfocus
