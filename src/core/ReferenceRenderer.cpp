#include "core/ReferenceRenderer.h"

#include "core/Format.h"
#include "core/Highlighting.h"
#include "core/LutFile.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace volfocus {

double opacityUnitMm(const VolumeGeometry& g) {
    return std::min({g.spacingMm.x, g.spacingMm.y, g.spacingMm.z});
}

double stepMm(const VolumeGeometry& g, double stepVoxels) { return stepVoxels * opacityUnitMm(g); }

double rayStartJitter(int x, int y) {
    // 0.06711056 * 2^24 and 0.00583715 * 2^24: m / 2^24 = fract(a x + b y).
    const std::uint32_t m =
        (static_cast<std::uint32_t>(x) * 1125906u + static_cast<std::uint32_t>(y) * 97930u) & 0xFFFFFFu;
    // 13564 / 2^8 = 52.984: the product's low 32 bits, shifted by 8, are
    // fract(52.984 m / 2^24) in 24 bits.
    return static_cast<double>((m * 13564u) >> 8) / 16777216.0;
}

double sampleTrilinear(const Volume& volume, glm::dvec3 t) {
    const glm::ivec3 n = volume.dimensions();
    int i0[3], i1[3];
    double f[3];
    for (int a = 0; a < 3; ++a) {
        const double p = std::clamp(t[a] * n[a] - 0.5, 0.0, static_cast<double>(n[a] - 1));
        const double base = std::floor(p);
        i0[a] = static_cast<int>(base);
        i1[a] = std::min(i0[a] + 1, n[a] - 1);
        f[a] = p - base;
    }
    double result = 0.0;
    for (int corner = 0; corner < 8; ++corner) {
        const bool hx = corner & 1, hy = corner & 2, hz = corner & 4;
        const double w = (hx ? f[0] : 1.0 - f[0]) * (hy ? f[1] : 1.0 - f[1]) * (hz ? f[2] : 1.0 - f[2]);
        if (w == 0.0) continue;
        result += w * volume.at(hx ? i1[0] : i0[0], hy ? i1[1] : i0[1], hz ? i1[2] : i0[2]);
    }
    return result;
}

glm::dvec3 centralGradient(const Volume& volume, glm::dvec3 t) {
    const glm::dvec3 n(volume.dimensions());
    glm::dvec3 g(0.0);
    for (int a = 0; a < 3; ++a) {
        glm::dvec3 step(0.0);
        step[a] = 1.0 / n[a];
        g[a] = (sampleTrilinear(volume, t + step) - sampleTrilinear(volume, t - step)) * 0.5 * n[a];
    }
    return g;
}

namespace {

struct Effect {
    glm::dvec3 original{0.0};
    double attenuation = 1.0;
    double highlight = 0.0;
};

Effect effectAt(const std::optional<FocusContext>& effects, glm::dvec3 displayed) {
    if (!effects) return {displayed, 1.0, 0.0};
    const EffectSample<double> s = evaluateEffectsInVolume(*effects, displayed);
    return {s.original, s.attenuation, s.highlight};
}

// Slab test of the ray against the box: the parameter interval inside it.
bool clipRay(glm::dvec3 origin, glm::dvec3 direction, glm::dvec3 lo, glm::dvec3 hi, double& tEnter,
             double& tExit) {
    tEnter = 0.0;
    tExit = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
        if (direction[a] == 0.0) {
            if (origin[a] < lo[a] || origin[a] > hi[a]) return false;
            continue;
        }
        double t0 = (lo[a] - origin[a]) / direction[a];
        double t1 = (hi[a] - origin[a]) / direction[a];
        if (t0 > t1) std::swap(t0, t1);
        tEnter = std::max(tEnter, t0);
        tExit = std::min(tExit, t1);
    }
    return tExit > tEnter;
}

int adaptiveUnits(double stretch) {
    int units = kAdaptiveSubdivision;
    // 1% slack: rounding must not halve the step of an unmapped ray.
    while (units > 1 && stretch > 1.01 * (kAdaptiveSubdivision / units)) units /= 2;
    return units;
}

Result<void> validateCrop(const CropBox& crop) {
    for (int a = 0; a < 3; ++a) {
        if (!(crop.min[a] >= 0.0 && crop.max[a] <= 1.0 && crop.min[a] < crop.max[a])) {
            return Error{format("The crop box runs from {} to {} along axis {}; it needs 0 <= min < max <= 1.",
                                crop.min[a], crop.max[a], a)};
        }
    }
    return success();
}

} // namespace

Result<RgbaImage> renderReferenceVolume(const Volume& volume, const VolumeRenderParams& params, int width,
                                        int height, ReferenceQuality quality) {
    if (width < 1 || height < 1) {
        return Error{format("A reference image of {} x {} pixels cannot be rendered.", width, height)};
    }
    if (auto v = validateTransferFunction(params.transfer); !v) return v.error();
    if (auto v = validateCrop(params.raycast.crop); !v) return v.error();
    if (params.preset) {
        if (auto v = validateRenderPreset(*params.preset); !v) return v.error();
    }
    if (params.bodyMask && params.bodyMask->dimensions != volume.dimensions()) {
        const glm::ivec3 m = params.bodyMask->dimensions, v = volume.dimensions();
        return Error{format("A body mask of {} x {} x {} voxels cannot hide parts of a {} x {} x {} volume.", m.x,
                            m.y, m.z, v.x, v.y, v.z)};
    }
    if (params.lighting) {
        if (auto v = validateLighting(*params.lighting); !v) return v.error();
    }
    if (!(quality.stepVoxels > 0.0)) {
        return Error{format("The reference step is {} voxels; it must be positive.", quality.stepVoxels)};
    }
    const VolumeGeometry& g = volume.geometry();
    const glm::dmat4 toTexture = lpsToTexture(g);
    const glm::dmat3 toMm(textureToLps(g));
    const glm::dmat3 toTextureLinear(toTexture);
    const bool shaded = params.lighting && params.raycast.mode == CompositeMode::Composite;
    // The value range a colour map spans, as the slices take it.
    const HuRange range = volume.huRange();
    const double huMax = range.max > range.min ? range.max : range.min + 1.0;
    const auto classification = [&](double hu) {
        return classifyVolume(params.transfer, params.preset, params.colourMap, range.min, huMax, hu);
    };
    // A sample outside the body shows nothing: the cell of its voxel, as the
    // ray caster finds it (floor(t * voxels / cellVoxels)).
    const glm::dvec3 voxels(g.dimensions);
    const auto outsideBody = [&](glm::dvec3 t) {
        if (!params.bodyMask) return false;
        const BodyMask& mask = *params.bodyMask;
        const glm::ivec3 cell = glm::clamp(glm::ivec3(glm::floor(t * voxels / glm::dvec3(mask.cellVoxels))),
                                           glm::ivec3(0), mask.cells - 1);
        return !mask.insideVoxel(cell * mask.cellVoxels);
    };
    const double unit = opacityUnitMm(g);
    const double step = stepMm(g, quality.stepVoxels);
    const bool mip = params.raycast.mode == CompositeMode::Mip;
    const glm::dvec3 highlightColour =
        params.effects ? params.effects->params.highlight.colour : glm::dvec3(0.0);

    RgbaImage image{width, height, std::vector<glm::dvec4>(static_cast<std::size_t>(width) *
                                                           static_cast<std::size_t>(height))};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const Ray ray = pixelRay(params.camera, width, height, {x + 0.5, y + 0.5});
            const glm::dvec3 o = glm::dvec3(toTexture * glm::dvec4(ray.origin, 1.0));
            const glm::dvec3 d = glm::dmat3(toTexture) * ray.direction;
            double tEnter = 0.0, tExit = 0.0;
            glm::dvec4 out(0.0);
            if (!clipRay(o, d, params.raycast.crop.min, params.raycast.crop.max, tEnter, tExit)) {
                image.at(x, y) = out;
                continue;
            }
            glm::dvec3 colour(0.0);
            double alpha = 0.0;
            double brightest = 0.0;
            // Positions on a grid of step / kAdaptiveSubdivision from the entry,
            // kept as integers so that two renderers with equal steps take
            // equal samples whenever they choose equal levels.
            const double jitter = params.raycast.jitter ? rayStartJitter(x, height - 1 - y) : 0.0;
            const double unitLength = step / kAdaptiveSubdivision;
            const double tGrid = tEnter - jitter * step;
            // The entry lies in unit n of the grid (jitter is a 24-bit
            // fraction, so jitter * 16 is exact in float as in double).
            long long n = static_cast<long long>(std::floor(jitter * kAdaptiveSubdivision));
            int units = kAdaptiveSubdivision;
            long long nFull = n;  // the end of the current full step
            double tFull = tEnter;
            double t = tEnter;
            // The ray's points lie in the crop box; rounding may put its ends
            // a hair outside, where the effects are the identity (a jump of
            // the whole displacement: one sample 18 mm long on phantom-tilt).
            const CropBox& crop = params.raycast.crop;
            const auto displayedOnRay = [&](double at) { return glm::clamp(o + d * at, crop.min, crop.max); };
            const auto effectOnRay = [&](double at) { return effectAt(params.effects, displayedOnRay(at)); };
            const glm::dvec3 toViewer = -glm::normalize(ray.direction);
            // The colour of a piece sampled at `original`, displayed at ray
            // parameter `at`: tinted (eq. 5.5), then lit.
            const auto pieceColour = [&](glm::dvec3 rgb, double highlight, glm::dvec3 original, double at) {
                const glm::dvec3 c = colourise(rgb, highlightColour, highlight);
                if (!shaded) return c;
                const glm::dvec3 gradient = centralGradient(volume, original);
                const glm::dmat3 jacobian =
                    params.effects ? mappingJacobianInVolume(*params.effects, displayedOnRay(at)) : glm::dmat3(1.0);
                const double originalHuPerMm = glm::length(glm::transpose(toTextureLinear) * gradient);
                return shade(*params.lighting, c, displayedGradient(toTextureLinear, jacobian, gradient), toViewer,
                             originalHuPerMm);
            };
            Effect e0 = effectOnRay(t);
            Effect eFull = e0;
            while (t < tExit) {
                if (n >= nFull) {
                    // A full step starts: its level comes from its own chord,
                    // so the samples depend on where they are and not on the
                    // ray's history, and a renderer that leaps over empty
                    // full steps still takes the samples of one that does not.
                    nFull = (n / kAdaptiveSubdivision + 1) * kAdaptiveSubdivision;
                    tFull = std::min(tGrid + static_cast<double>(nFull) * unitLength, tExit);
                    eFull = effectOnRay(tFull);
                    if (quality.adaptiveStep) {
                        const double chord = glm::length(toMm * (eFull.original - e0.original));
                        units = adaptiveUnits(tFull > t ? chord / (tFull - t) : 1.0);
                    }
                }
                const long long n1 = std::min((n / units + 1) * units, nFull);
                const double t1 = n1 == nFull ? tFull : std::min(tGrid + static_cast<double>(n1) * unitLength, tExit);
                const Effect e1 = n1 == nFull ? eFull : effectOnRay(t1);
                const glm::dvec3 m = 0.5 * (e0.original + e1.original);
                const double length = glm::length(toMm * (e1.original - e0.original));
                const double att = 0.5 * (e0.attenuation + e1.attenuation);
                const double hu = sampleTrilinear(volume, m);
                const bool hiddenMid = outsideBody(m);
                if (mip) {
                    if (!hiddenMid) brightest = std::max(brightest, rampValue(params.transfer.colour, hu) * att);
                } else {
                    const glm::dvec4 rgba = hiddenMid ? glm::dvec4(0.0) : classification(hu);
                    const double aMid = 1.0 - std::pow(1.0 - rgba.a * att, length / unit);
                    const int pieces = aMid > quality.refineOpacity ? std::max(1, quality.refinePieces) : 1;
                    for (int j = 0; j < pieces && alpha < 1.0; ++j) {
                        const double f = (j + 0.5) / pieces;
                        // The middle piece of an odd count is centred on m.
                        const bool atMid = 2 * j + 1 == pieces;
                        const double huJ =
                            atMid ? hu : sampleTrilinear(volume, glm::mix(e0.original, e1.original, f));
                        const glm::dvec3 atJ = glm::mix(e0.original, e1.original, f);
                        const glm::dvec4 rgbaJ = atMid ? rgba : (outsideBody(atJ) ? glm::dvec4(0.0) : classification(huJ));
                        const double a = rgbaJ.a * glm::mix(e0.attenuation, e1.attenuation, f);
                        const double aSeg = 1.0 - std::pow(1.0 - a, length / (pieces * unit));
                        if (aSeg <= 0.0) continue;
                        const glm::dvec3 c =
                            pieceColour(glm::dvec3(rgbaJ), glm::mix(e0.highlight, e1.highlight, f),
                                        atMid ? m : glm::mix(e0.original, e1.original, f), glm::mix(t, t1, f));
                        colour += (1.0 - alpha) * aSeg * c;
                        alpha += (1.0 - alpha) * aSeg;
                    }
                    if (alpha >= 1.0) break;
                }
                e0 = e1;
                t = t1;
                n = n1;
            }
            out = mip ? glm::dvec4(glm::dvec3(brightest), 1.0) : glm::dvec4(colour, alpha);
            image.at(x, y) = out;
        }
    }
    return image;
}

Result<RgbaImage> renderReferenceSlice(const Volume& volume, const SliceRenderParams& params, int width,
                                       int height) {
    if (width < 1 || height < 1) {
        return Error{format("A reference slice of {} x {} pixels cannot be rendered.", width, height)};
    }
    if (auto v = validateTransferFunction(params.transfer); !v) return v.error();
    const glm::dmat4 toTexture = lpsToTexture(volume.geometry());
    const glm::dvec3 highlightColour =
        params.effects ? params.effects->params.highlight.colour : glm::dvec3(0.0);
    // The value range the colour map spans (a constant volume: one HU wide).
    const HuRange range = volume.huRange();
    const double huMax = range.max > range.min ? range.max : range.min + 1.0;
    RgbaImage image{width, height, std::vector<glm::dvec4>(static_cast<std::size_t>(width) *
                                                           static_cast<std::size_t>(height))};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const glm::dvec3 p = slicePoint(params.view, width, height, {x + 0.5, y + 0.5});
            const glm::dvec3 t = glm::dvec3(toTexture * glm::dvec4(p, 1.0));
            if (glm::any(glm::lessThan(t, glm::dvec3(0.0))) || glm::any(glm::greaterThan(t, glm::dvec3(1.0)))) {
                image.at(x, y) = glm::dvec4(0.0, 0.0, 0.0, 1.0);
                continue;
            }
            const Effect e = effectAt(params.effects, t);
            const double hu = sampleTrilinear(volume, e.original);
            glm::dvec3 colour(rampValue(params.transfer.colour, hu));
            if (!params.colourMap.empty()) {
                const glm::dvec4 m = colourMapAt(params.colourMap, range.min, huMax, hu);
                colour = glm::mix(colour, glm::dvec3(m), m.a);
            }
            image.at(x, y) = glm::dvec4(colourise(colour, highlightColour, e.highlight), 1.0);
        }
    }
    return image;
}

} // namespace volfocus
