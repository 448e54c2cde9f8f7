#include "core/ReferenceRenderer.h"

#include "core/Format.h"
#include "core/Highlighting.h"
#include "core/LutFile.h"

#include <glm/geometric.hpp>
#include <glm/mat3x3.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

namespace volfocus {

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

Result<void> validateReferenceScene(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                                    const ReferenceQuality& quality) {
    if (width < 1 || height < 1) {
        return Error{format("A reference image of {} x {} pixels cannot be rendered.", width, height)};
    }
    if (auto v = validateTransferFunction(params.transfer); !v) return v;
    if (auto v = validateCrop(params.raycast.crop); !v) return v;
    if (params.preset) {
        if (auto v = validateRenderPreset(*params.preset); !v) return v;
    }
    if (params.bodyMask && params.bodyMask->dimensions != volume.dimensions()) {
        const glm::ivec3 m = params.bodyMask->dimensions, v = volume.dimensions();
        return Error{format("A body mask of {} x {} x {} voxels cannot hide parts of a {} x {} x {} volume.", m.x, m.y,
                            m.z, v.x, v.y, v.z)};
    }
    if (params.lighting) {
        if (auto v = validateLighting(*params.lighting); !v) return v;
    }
    if (!(quality.stepVoxels > 0.0)) {
        return Error{format("The reference step is {} voxels; it must be positive.", quality.stepVoxels)};
    }
    return success();
}

// What every ray of one image shares: the volume's transforms, the step,
// the classification and the composite mode.
struct ReferenceScene {
    ReferenceScene(const Volume& v, const VolumeRenderParams& p, ReferenceQuality q)
        : volume(v), params(p), quality(q), toTexture(lpsToTexture(volume.geometry())),
          toMm(textureToLps(volume.geometry())), toTextureLinear(toTexture),
          shaded(params.lighting && params.raycast.mode == CompositeMode::Composite),
          mip(params.raycast.mode == CompositeMode::Mip), range(volume.huRange()),
          huMax(range.max > range.min ? range.max : range.min + 1.0), voxels(volume.geometry().dimensions),
          unit(opacityUnitMm(volume.geometry())), step(stepMm(volume.geometry(), quality.stepVoxels)),
          highlightColour(params.effects ? params.effects->params.highlight.colour : glm::dvec3(0.0)) {}

    glm::dvec4 classification(double hu) const {
        return classifyVolume(params.transfer, params.preset, params.colourMap, range.min, huMax, hu);
    }

    // A sample outside the body shows nothing: the cell of its voxel, as the
    // ray caster finds it (floor(t * voxels / cellVoxels)).
    bool outsideBody(glm::dvec3 t) const {
        if (!params.bodyMask) return false;
        const BodyMask& mask = *params.bodyMask;
        const glm::ivec3 cell =
            glm::clamp(glm::ivec3(glm::floor(t * voxels / glm::dvec3(mask.cellVoxels))), glm::ivec3(0), mask.cells - 1);
        return !mask.insideVoxel(cell * mask.cellVoxels);
    }

    const Volume& volume;
    const VolumeRenderParams& params;
    ReferenceQuality quality;
    glm::dmat4 toTexture;
    glm::dmat3 toMm;
    glm::dmat3 toTextureLinear;
    bool shaded;
    bool mip;
    // The value range a colour map spans, as the slices take it.
    HuRange range;
    double huMax;
    glm::dvec3 voxels;
    double unit;
    double step;
    glm::dvec3 highlightColour;
};

// The ray through a pixel, in displayed texture coordinates, where it
// crosses the crop box.
struct PixelRay {
    glm::dvec3 origin{0.0};
    glm::dvec3 direction{0.0};
    glm::dvec3 toViewer{0.0};  // LPS, for the shading
    RayInterval inCrop;
    CropBox crop;

    // The ray's points lie in the crop box; rounding may put its ends a hair
    // outside, where the effects are the identity (a jump of the whole
    // displacement: one sample 18 mm long on phantom-tilt).
    glm::dvec3 displayedAt(double t) const { return glm::clamp(origin + direction * t, crop.min, crop.max); }
};

std::optional<PixelRay> rayThroughPoint(const ReferenceScene& scene, glm::dvec2 point, int width, int height) {
    const Ray ray = pixelRay(scene.params.camera, width, height, point);
    const glm::dvec3 o = glm::dvec3(scene.toTexture * glm::dvec4(ray.origin, 1.0));
    const glm::dvec3 d = glm::dmat3(scene.toTexture) * ray.direction;
    const CropBox& crop = scene.params.raycast.crop;
    const std::optional<RayInterval> inCrop = clipRayToBox(o, d, crop);
    if (!inCrop) return std::nullopt;
    return PixelRay{o, d, -glm::normalize(ray.direction), *inCrop, crop};
}

std::optional<PixelRay> rayThroughPixel(const ReferenceScene& scene, int x, int y, int width, int height) {
    return rayThroughPoint(scene, {x + 0.5, y + 0.5}, width, height);
}

// A segment of the ray between parameters t0 and t1, with the effects at its ends.
struct Segment {
    double t0 = 0.0, t1 = 0.0;
    Effect e0, e1;
};

// What a ray has gathered so far: composited front to back (eq. 2.3) over
// black, or for a MIP the brightest sample.
struct RayColour {
    glm::dvec3 colour{0.0};
    double alpha = 0.0;
    double brightest = 0.0;
    // A pick's walk (walkReferenceRay) gathers no colour and stops at the
    // ray parameter where the accumulated opacity first reaches pickLevel
    // (a MIP: where its brightest sample lies).
    bool picking = false;
    double pickLevel = 1.0;
    std::optional<double> pickedAt;
    double brightestAt = 0.0;
};

// The colour of a piece sampled at `original`, displayed at ray parameter
// `at`: tinted (eq. 5.5), then lit.
glm::dvec3 pieceColour(const ReferenceScene& s, const PixelRay& ray, glm::dvec3 rgb, double highlight,
                       glm::dvec3 original, double at) {
    const glm::dvec3 c = colourise(rgb, s.highlightColour, highlight);
    if (!s.shaded) return c;
    const glm::dvec3 gradient = centralGradient(s.volume, original);
    const glm::dmat3 jacobian =
        s.params.effects ? mappingJacobianInVolume(*s.params.effects, ray.displayedAt(at)) : glm::dmat3(1.0);
    const double originalHuPerMm = glm::length(glm::transpose(s.toTextureLinear) * gradient);
    return shade(*s.params.lighting, c, displayedGradient(s.toTextureLinear, jacobian, gradient), ray.toViewer,
                 originalHuPerMm);
}

// A segment is sampled at the midpoint of its original ends; an opaque one
// is refined into pieces, each with the opacity of its share of the length.
void sampleSegment(const ReferenceScene& s, const PixelRay& ray, const Segment& segment, RayColour& gathered) {
    const Effect& e0 = segment.e0;
    const Effect& e1 = segment.e1;
    const glm::dvec3 m = 0.5 * (e0.original + e1.original);
    const double length = glm::length(s.toMm * (e1.original - e0.original));
    const double att = 0.5 * (e0.attenuation + e1.attenuation);
    const double hu = sampleTrilinear(s.volume, m);
    const bool hiddenMid = s.outsideBody(m);
    if (s.mip) {
        const double grey = hiddenMid ? 0.0 : rampValue(s.params.transfer.colour, hu) * att;
        if (grey > gathered.brightest) {
            gathered.brightest = grey;
            gathered.brightestAt = 0.5 * (segment.t0 + segment.t1);
        }
        return;
    }
    const glm::dvec4 rgba = hiddenMid ? glm::dvec4(0.0) : s.classification(hu);
    const double aMid = 1.0 - std::pow(1.0 - rgba.a * att, length / s.unit);
    const int pieces = aMid > s.quality.refineOpacity ? std::max(1, s.quality.refinePieces) : 1;
    for (int j = 0; j < pieces && gathered.alpha < 1.0; ++j) {
        const double f = (j + 0.5) / pieces;
        // The middle piece of an odd count is centred on m.
        const bool atMid = 2 * j + 1 == pieces;
        const double huJ = atMid ? hu : sampleTrilinear(s.volume, glm::mix(e0.original, e1.original, f));
        const glm::dvec3 atJ = glm::mix(e0.original, e1.original, f);
        const glm::dvec4 rgbaJ = atMid ? rgba : (s.outsideBody(atJ) ? glm::dvec4(0.0) : s.classification(huJ));
        const double a = rgbaJ.a * glm::mix(e0.attenuation, e1.attenuation, f);
        const double aSeg = 1.0 - std::pow(1.0 - a, length / (pieces * s.unit));
        if (aSeg <= 0.0) continue;
        if (gathered.picking) {
            const double reached = gathered.alpha + (1.0 - gathered.alpha) * aSeg;
            if (reached >= gathered.pickLevel) {
                // Within the piece the opacity gathers as through uniform
                // tissue: 1 - (1 - a)^(u length / (pieces unit)) after a
                // share u of it, solved for the u that reaches the level.
                const double left = (1.0 - gathered.pickLevel) / (1.0 - gathered.alpha);
                const double u = aSeg >= 1.0 ? 0.0 : std::clamp(std::log(left) / std::log(1.0 - aSeg), 0.0, 1.0);
                gathered.pickedAt = glm::mix(segment.t0, segment.t1, (j + u) / pieces);
                gathered.alpha = gathered.pickLevel;
                return;
            }
            gathered.alpha = reached;
            continue;
        }
        const glm::dvec3 c =
            pieceColour(s, ray, glm::dvec3(rgbaJ), glm::mix(e0.highlight, e1.highlight, f),
                        atMid ? m : glm::mix(e0.original, e1.original, f), glm::mix(segment.t0, segment.t1, f));
        gathered.colour += (1.0 - gathered.alpha) * aSeg * c;
        gathered.alpha += (1.0 - gathered.alpha) * aSeg;
    }
}

// The ray's segments front to back: their ends lie on a grid of
// step / kAdaptiveSubdivision that starts `jitter` of a step before the
// entry, kept as integers so that two renderers with equal steps take equal
// samples whenever they choose equal levels.
RayColour walkRay(const ReferenceScene& s, const PixelRay& ray, double jitter, RayColour gathered) {
    const auto effectOnRay = [&](double at) { return effectAt(s.params.effects, ray.displayedAt(at)); };
    const double tEnter = ray.inCrop.enter, tExit = ray.inCrop.exit;
    const double unitLength = s.step / kAdaptiveSubdivision;
    const double tGrid = tEnter - jitter * s.step;
    // The entry lies in unit n of the grid (jitter is a 24-bit fraction, so
    // jitter * 16 is exact in float as in double).
    long long n = static_cast<long long>(std::floor(jitter * kAdaptiveSubdivision));
    int units = kAdaptiveSubdivision;
    long long nFull = n;  // the end of the current full step
    double tFull = tEnter;
    double t = tEnter;
    Effect e0 = effectOnRay(t);
    Effect eFull = e0;
    while (t < tExit) {
        if (n >= nFull) {
            // A full step starts: its level comes from its own chord, so the
            // samples depend on where they are and not on the ray's history,
            // and a renderer that leaps over empty full steps still takes the
            // samples of one that does not.
            nFull = (n / kAdaptiveSubdivision + 1) * kAdaptiveSubdivision;
            tFull = std::min(tGrid + static_cast<double>(nFull) * unitLength, tExit);
            eFull = effectOnRay(tFull);
            if (s.quality.adaptiveStep) {
                const double chord = glm::length(s.toMm * (eFull.original - e0.original));
                units = adaptiveSegmentUnits(tFull > t ? chord / (tFull - t) : 1.0);
            }
        }
        const long long n1 = std::min((n / units + 1) * units, nFull);
        const double t1 = n1 == nFull ? tFull : std::min(tGrid + static_cast<double>(n1) * unitLength, tExit);
        const Effect e1 = n1 == nFull ? eFull : effectOnRay(t1);
        sampleSegment(s, ray, {t, t1, e0, e1}, gathered);
        if (gathered.alpha >= 1.0 || gathered.pickedAt) break;
        e0 = e1;
        t = t1;
        n = n1;
    }
    return gathered;
}

glm::dvec4 castRay(const ReferenceScene& s, const PixelRay& ray, double jitter) {
    const RayColour gathered = walkRay(s, ray, jitter, {});
    return s.mip ? glm::dvec4(glm::dvec3(gathered.brightest), 1.0) : glm::dvec4(gathered.colour, gathered.alpha);
}

}  // namespace

Result<RgbaImage> renderReferenceVolume(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                                        ReferenceQuality quality) {
    if (auto v = validateReferenceScene(volume, params, width, height, quality); !v) return v.error();
    const ReferenceScene scene(volume, params, quality);
    RgbaImage image{width, height,
                    std::vector<glm::dvec4>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height))};
    for (int y = 0; y < height; ++y) {
        for (int x = 0; x < width; ++x) {
            const std::optional<PixelRay> ray = rayThroughPixel(scene, x, y, width, height);
            const double jitter = params.raycast.jitter ? rayStartJitter(x, height - 1 - y) : 0.0;
            image.at(x, y) = ray ? castRay(scene, *ray, jitter) : glm::dvec4(0.0);
        }
    }
    return image;
}

Result<ReferenceRayStop> walkReferenceRay(const Volume& volume, const VolumeRenderParams& params, int width, int height,
                                          glm::dvec2 point, double level, ReferenceQuality quality) {
    if (auto v = validateReferenceScene(volume, params, width, height, quality); !v) return v.error();
    if (!(level > 0.0 && level < 1.0)) {
        return Error{format("An accumulated opacity of {} cannot stop a ray; it must lie between 0 and 1.", level)};
    }
    const ReferenceScene scene(volume, params, quality);
    const std::optional<PixelRay> ray = rayThroughPoint(scene, point, width, height);
    ReferenceRayStop stop;
    if (!ray) return stop;
    stop.crossesCrop = true;
    // The jitter of the pixel the point lies in, as renderReferenceVolume gives it.
    const int x = std::clamp(static_cast<int>(std::floor(point.x)), 0, width - 1);
    const int y = std::clamp(static_cast<int>(std::floor(point.y)), 0, height - 1);
    const double jitter = params.raycast.jitter ? rayStartJitter(x, height - 1 - y) : 0.0;
    RayColour walk;
    walk.picking = true;
    walk.pickLevel = level;
    walk = walkRay(scene, *ray, jitter, walk);
    const std::optional<double> at =
        scene.mip ? (walk.brightest > 0.0 ? std::optional(walk.brightestAt) : std::nullopt) : walk.pickedAt;
    stop.opacity = scene.mip ? walk.brightest : walk.alpha;
    if (!at) return stop;
    stop.reached = true;
    stop.displayed = ray->displayedAt(*at);
    stop.original = effectAt(params.effects, stop.displayed).original;
    return stop;
}

Result<RgbaImage> renderReferenceSlice(const Volume& volume, const SliceRenderParams& params, int width, int height) {
    if (width < 1 || height < 1) {
        return Error{format("A reference slice of {} x {} pixels cannot be rendered.", width, height)};
    }
    if (auto v = validateTransferFunction(params.transfer); !v) return v.error();
    const glm::dmat4 toTexture = lpsToTexture(volume.geometry());
    const glm::dvec3 highlightColour = params.effects ? params.effects->params.highlight.colour : glm::dvec3(0.0);
    // The value range the colour map spans (a constant volume: one HU wide).
    const HuRange range = volume.huRange();
    const double huMax = range.max > range.min ? range.max : range.min + 1.0;
    RgbaImage image{width, height,
                    std::vector<glm::dvec4>(static_cast<std::size_t>(width) * static_cast<std::size_t>(height))};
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

}  // namespace volfocus
