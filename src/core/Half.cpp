#include "core/Half.h"

#include <cstring>

namespace volfocus {

uint16_t floatToHalf(float value) {
    uint32_t f;
    std::memcpy(&f, &value, sizeof f);
    const uint32_t sign = (f >> 16) & 0x8000u;
    const uint32_t absF = f & 0x7fffffffu;
    if (absF >= 0x7f800000u) {  // infinity or NaN
        return static_cast<uint16_t>(sign | 0x7c00u | (absF > 0x7f800000u ? 0x200u : 0u));
    }
    if (absF >= 0x477ff000u) {  // rounds to at least 65520: overflow
        return static_cast<uint16_t>(sign | 0x7c00u);
    }
    if (absF < 0x38800000u) {  // below the smallest normal half: subnormal or zero
        if (absF < 0x33000000u) {
            return static_cast<uint16_t>(sign);
        }
        const uint32_t exponent = absF >> 23;
        const uint32_t mantissa = (absF & 0x7fffffu) | 0x800000u;
        const uint32_t shift = 126u - exponent;  // h = mantissa * 2^(exponent - 126)
        const uint32_t rounded = mantissa >> shift;
        const uint32_t remainder = mantissa & ((1u << shift) - 1u);
        const uint32_t halfway = 1u << (shift - 1u);
        uint32_t h = rounded;
        if (remainder > halfway || (remainder == halfway && (rounded & 1u))) ++h;
        return static_cast<uint16_t>(sign | h);
    }
    const uint32_t rebased = absF - 0x38000000u;  // exponent bias 127 -> 15
    uint32_t h = rebased >> 13;
    const uint32_t remainder = rebased & 0x1fffu;
    if (remainder > 0x1000u || (remainder == 0x1000u && (h & 1u))) ++h;
    return static_cast<uint16_t>(sign | h);
}

float halfToFloat(uint16_t half) {
    const uint32_t sign = (static_cast<uint32_t>(half) & 0x8000u) << 16;
    const uint32_t exponent = (half >> 10) & 0x1fu;
    uint32_t mantissa = half & 0x3ffu;
    uint32_t f;
    if (exponent == 0) {
        if (mantissa == 0) {
            f = sign;
        } else {  // subnormal: normalise
            int e = -1;
            do {
                ++e;
                mantissa <<= 1;
            } while ((mantissa & 0x400u) == 0);
            f = sign | (static_cast<uint32_t>(127 - 15 - e) << 23) | ((mantissa & 0x3ffu) << 13);
        }
    } else if (exponent == 31) {
        f = sign | 0x7f800000u | (mantissa << 13);
    } else {
        f = sign | ((exponent + 112u) << 23) | (mantissa << 13);
    }
    float out;
    std::memcpy(&out, &f, sizeof out);
    return out;
}

}  // namespace volfocus
