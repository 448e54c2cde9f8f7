#include "core/EffectLut.h"

#include "core/Format.h"
#include "core/Half.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

const char* toString(LutFormat format) {
    switch (format) {
    case LutFormat::Float32: return "float32";
    case LutFormat::Float16: return "float16";
    case LutFormat::Unorm8: return "unorm8";
    }
    return "unknown";
}

namespace {

double texelPosition(int size, int i) { return static_cast<double>(i) / (size - 1); }

// The effect is evaluated in double and rounded once to the storage format.
glm::vec4 exactTexel(const FocusContext& context, int axis, double x) {
    const EffectTexel<double> t = evaluateAxis(context, axis, x);
    return glm::vec4(glm::dvec4(t.offset, t.mask, t.attenuation, t.highlight));
}

void applyFormat(EffectLut& lut, int axis, int firstChannel, int lastChannel) {
    auto& row = lut.texels[axis];
    for (int c = firstChannel; c <= lastChannel; ++c) {
        if (lut.format == LutFormat::Float16) {
            for (auto& t : row) t[c] = roundToHalf(t[c]);
        } else if (lut.format == LutFormat::Unorm8) {
            float lo = row[0][c], hi = row[0][c];
            for (const auto& t : row) {
                lo = std::min(lo, t[c]);
                hi = std::max(hi, t[c]);
            }
            const float scale = hi > lo ? hi - lo : 1.0f;
            lut.scale[axis][c] = scale;
            lut.bias[axis][c] = lo;
            for (auto& t : row) {
                const float byte = std::round((t[c] - lo) / scale * 255.0f);
                t[c] = byte / 255.0f * scale + lo;
            }
        }
    }
}

}  // namespace

Result<EffectLut> buildEffectLut(const FocusContext& context, int size, LutFormat lutFormat) {
    if (size < 2 || size > kMaxEffectLutSize) {
        return Error{format("An effect LUT of {} texels was asked for; it needs 2 to {}.", size, kMaxEffectLutSize)};
    }
    EffectLut lut;
    lut.size = size;
    lut.format = lutFormat;
    for (int a = 0; a < 3; ++a) {
        auto& row = lut.texels[a];
        auto& slopes = lut.slopes[a];
        row.resize(static_cast<std::size_t>(size));
        slopes.resize(static_cast<std::size_t>(size));
        for (int i = 0; i < size; ++i) {
            row[static_cast<std::size_t>(i)] = exactTexel(context, a, texelPosition(size, i));
            slopes[static_cast<std::size_t>(i)] = glm::vec2(axisSlopes(context, a, texelPosition(size, i)));
        }
        applyFormat(lut, a, 0, 3);
    }
    return lut;
}

void refreshAttenuation(EffectLut& lut, const FocusContext& context) {
    for (int a = 0; a < 3; ++a) {
        auto& row = lut.texels[a];
        for (int i = 0; i < lut.size; ++i) {
            const EffectTexel<double> t = evaluateAxis(context, a, texelPosition(lut.size, i));
            row[static_cast<std::size_t>(i)][2] = static_cast<float>(t.attenuation);
        }
        applyFormat(lut, a, 2, 2);
    }
}

double lutTextureCoordinate(int size, double displayed) { return (displayed * (size - 1) + 0.5) / size; }

glm::dvec4 sampleLut(const EffectLut& lut, int axis, double u, int subtexelBits) {
    const auto& row = lut.texels[axis];
    u = u > 0.0 ? std::min(u, 1.0) : 0.0;  // CLAMP_TO_EDGE; NaN reads texel 0
    const double t = u * lut.size - 0.5;
    const double base = std::floor(t);
    double frac = t - base;
    if (subtexelBits > 0) {
        const double steps = std::ldexp(1.0, subtexelBits);
        frac = std::round(frac * steps) / steps;
    }
    const int last = lut.size - 1;
    const int i0 = std::clamp(static_cast<int>(base), 0, last);
    const int i1 = std::clamp(static_cast<int>(base) + 1, 0, last);
    const glm::dvec4 v0(row[static_cast<std::size_t>(i0)]);
    const glm::dvec4 v1(row[static_cast<std::size_t>(i1)]);
    return v0 + (v1 - v0) * frac;
}

EffectSample<double> evaluateFromLut(const EffectLut& lut, glm::dvec3 displayed, int subtexelBits) {
    EffectTexel<double> t[3];
    for (int a = 0; a < 3; ++a) {
        const glm::dvec4 v = sampleLut(lut, a, lutTextureCoordinate(lut.size, displayed[a]), subtexelBits);
        t[a] = {v.x, v.y, v.z, v.w};
    }
    return combineAxes(t, displayed);
}

glm::dmat3 originalSpeedBound(const EffectLut& lut) {
    glm::dmat3 bound(1.0);
    if (lut.size < 2) return bound;
    const double perX = lut.size - 1.0;  // texels per unit of x'
    double offsetMax[3] = {0.0, 0.0, 0.0};
    double maskSlope[3] = {0.0, 0.0, 0.0};
    for (int a = 0; a < 3; ++a) {
        const auto& row = lut.texels[a];
        for (std::size_t i = 0; i < row.size(); ++i) {
            offsetMax[a] = std::max(offsetMax[a], std::abs(double(row[i].x)));
            if (i == 0) continue;
            // The formulas' own slopes: what a shader evaluating them moves
            // by, where the chords are what the filter does. Between texels
            // a slope can rise above both ends'; a parabola through three
            // texels' slopes rises at most half their second difference
            // above the middle one.
            if (i + 1 < row.size()) {
                const auto& s = lut.slopes[a];
                auto rise = [](double before, double at, double after) {
                    return at + 0.5 * std::abs(after - 2.0 * at + before);
                };
                auto diagonal = [](glm::vec2 slope) { return std::abs(1.0 - double(slope.x)); };
                auto mask = [](glm::vec2 slope) { return std::abs(double(slope.y)); };
                bound[a][a] = std::max(bound[a][a], rise(diagonal(s[i - 1]), diagonal(s[i]), diagonal(s[i + 1])));
                maskSlope[a] = std::max(maskSlope[a], rise(mask(s[i - 1]), mask(s[i]), mask(s[i + 1])));
            }
            const double offsetSlope = (double(row[i].x) - double(row[i - 1].x)) * perX;
            bound[a][a] = std::max(bound[a][a], std::abs(1.0 - offsetSlope));
            maskSlope[a] = std::max(maskSlope[a], std::abs(double(row[i].y) - double(row[i - 1].y)) * perX);
        }
    }
    for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) {
            if (b != a) bound[b][a] = offsetMax[a] * maskSlope[b];
        }
    }
    // The parabola is a model of the slope, not a bound on it
    // (EffectLutTest checks the product at 64 points a texel).
    return bound * kSpeedBoundMargin;
}

}  // namespace volfocus
