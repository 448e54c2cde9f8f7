#include "core/AxisMapping.h"

#include "core/Format.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

const char* toString(MappingKind kind) {
    switch (kind) {
    case MappingKind::None: return "none";
    case MappingKind::Bifocal: return "bifocal";
    case MappingKind::Fisheye: return "fisheye";
    case MappingKind::VolumeLens: return "lens";
    }
    return "unknown";
}

bool AxisMapping::magnificationClamped(double requested) const {
    return (kind == MappingKind::Bifocal || kind == MappingKind::VolumeLens) &&
           std::min(magnificationMinus, magnificationPlus) < requested;
}

namespace {

constexpr double kMaxMagnification = 1000.0;
constexpr double kMaxDistortion = 1000.0;
constexpr double kMaxLensTransition = 10.0;

// Largest magnification >= 1 (and at most the one requested) for which a
// focus half `half` at distance `room` from the volume edge leaves
// `reserved` of that room free:  room - m * half >= reserved.
// Eq. 5.3.1.1 has no such bound: its scale factor Delta'/Delta goes to zero
// and then negative once mag * s passes the edge.
double fittingMagnification(double requested, double room, double half, double reserved) {
    if (half <= 0.0) {
        return requested;  // nothing to magnify on this side
    }
    const double limit = (room - reserved) / half;
    return std::clamp(requested, 1.0, std::max(1.0, limit));
}

// Linear interpolation through monotonic knots (d[i] -> o[i]); segments of
// zero displayed length are skipped, so a focus touching the edge (which
// makes eq. 5.3.1.1 divide 0 by 0) is just a missing segment.
template <typename Real>
Real piecewiseLinear(const double (&d)[5], const double (&o)[5], Real x) {
    for (int i = 0; i < 4; ++i) {
        const Real d0 = static_cast<Real>(d[i]);
        const Real d1 = static_cast<Real>(d[i + 1]);
        if (x <= d1 && d1 > d0) {
            const Real o0 = static_cast<Real>(o[i]);
            const Real o1 = static_cast<Real>(o[i + 1]);
            const Real t = std::clamp((x - d0) / (d1 - d0), Real(0), Real(1));
            return o0 + t * (o1 - o0);
        }
    }
    return static_cast<Real>(o[4]);
}

void bifocalKnots(const AxisMapping& m, double (&d)[5], double (&o)[5]) {
    const double c = m.centre;
    // The knots as (displayed, original) pairs.
    // clang-format off
    d[0] = 0.0;             o[0] = 0.0;
    d[1] = m.displayedMin;  o[1] = m.focusMin;
    d[2] = c;               o[2] = c;
    d[3] = m.displayedMax;  o[3] = m.focusMax;
    d[4] = 1.0;             o[4] = 1.0;
    // clang-format on
}

// Eq. of 5.3.1.2, rewritten so that the fixed points are exact:
// x_f - x_f (x_f - x') / (x_f + d x') = x_f x' (1 + d) / (x_f + d x').
// The thesis form cancels to 0/0 at x' = 0 when x_f = 0 (and at 1 for x_f = 1);
// there the branch is empty and the identity is returned.
template <typename Real>
Real fisheyeInverse(Real xf, Real d, Real x) {
    if (x <= xf) {
        const Real den = xf + d * x;
        return den > Real(0) ? xf * x * (Real(1) + d) / den : x;
    }
    const Real u = Real(1) - x;
    const Real uf = Real(1) - xf;
    const Real den = uf + d * u;
    return den > Real(0) ? Real(1) - uf * u * (Real(1) + d) / den : x;
}

// Solving the above for x': x' = x_f x / (x_f (1 + d) - d x), positive for
// x <= x_f and d >= 0.
double fisheyeForward(double xf, double d, double x) {
    if (x <= xf) {
        const double den = xf * (1.0 + d) - d * x;
        return den > 0.0 ? xf * x / den : x;
    }
    const double u = 1.0 - x;
    const double uf = 1.0 - xf;
    const double den = uf * (1.0 + d) - d * u;
    return den > 0.0 ? 1.0 - uf * u / den : x;
}

// Volume lens (5.3.1.3). The magnified region is the focus region itself:
// [x_f - m s, x_f + m s] shows the original [x_f - s, x_f + s] uniformly
// magnified, as in the bifocal mapping, so the structure the user boxed is
// never squeezed. The thesis lays the transition zone inside that region
// (Delta_T = trans * Delta_L), which compresses the rim of the boxed
// structure; here the ring lies outside it, from m s to m s (1 + trans).
// Across the ring a weight w(lambda) blends magnified and identity,
// x = x' - w (x' - x_mag). The thesis' blend is w = 1 - lambda^2, whose slope
// jumps by 2 (1 - 1/m) / trans at the lens edge: a crease in the image, and
// an error of about that jump times a quarter texel in a LUT. Squaring it,
// w = (1 - lambda^2)^2, keeps the thesis' shape near the magnified region and
// meets the identity with zero slope. Any w falling from 1 to 0 keeps the
// inverse monotonic, since x_mag has slope 1/m > 0.
template <typename Real>
Real lensWeight(const AxisMapping& m, Real x) {
    const Real c = static_cast<Real>(m.centre);
    const bool low = x < c;
    const Real inner = static_cast<Real>(low ? m.displayedMin : m.displayedMax);
    const Real outer = static_cast<Real>(low ? m.lensMin : m.lensMax);
    const Real fromInner = low ? inner - x : x - inner;
    if (fromInner <= Real(0)) {
        return Real(1);
    }
    const Real ring = low ? inner - outer : outer - inner;
    if (fromInner >= ring) {
        return Real(0);
    }
    const Real lambda = fromInner / ring;
    const Real w = Real(1) - lambda * lambda;
    return w * w;
}

template <typename Real>
Real lensMagnifiedOffset(const AxisMapping& m, Real x) {
    const Real c = static_cast<Real>(m.centre);
    const Real mag = static_cast<Real>(x < c ? m.magnificationMinus : m.magnificationPlus);
    return (x - c) * (Real(1) - Real(1) / mag);  // x' - (x_f + (x' - x_f) / mag)
}

}  // namespace

Result<void> validateMappingParams(const MappingParams& p) {
    if (!std::isfinite(p.magnification) || p.magnification < 1.0 || p.magnification > kMaxMagnification) {
        return Error{
            format("The magnification is {}; it must be between 1 and {}.", p.magnification, kMaxMagnification)};
    }
    if (!std::isfinite(p.distortion) || p.distortion < 0.0 || p.distortion > kMaxDistortion) {
        return Error{
            format("The fisheye distortion factor is {}; it must be between 0 and {}.", p.distortion, kMaxDistortion)};
    }
    if (!std::isfinite(p.lensTransition) || p.lensTransition <= 0.0 || p.lensTransition > kMaxLensTransition) {
        return Error{format("The lens transition is {}; it must be more than 0 and at most {}.", p.lensTransition,
                            kMaxLensTransition)};
    }
    return success();
}

Result<AxisMapping> makeAxisMapping(const MappingParams& params, AxisFocus focus) {
    if (auto valid = validateMappingParams(params); !valid) {
        return valid.error();
    }
    if (!std::isfinite(focus.centre) || focus.centre < 0.0 || focus.centre > 1.0 || !std::isfinite(focus.halfSize) ||
        focus.halfSize < 0.0) {
        return Error{format("The normalized focus (centre {}, half-size {}) must have its centre in "
                            "[0, 1] and a half-size of 0 or more.",
                            focus.centre, focus.halfSize)};
    }
    AxisMapping m;
    m.kind = params.kind;
    m.centre = focus.centre;
    m.focusMin = std::max(0.0, focus.centre - focus.halfSize);
    m.focusMax = std::min(1.0, focus.centre + focus.halfSize);
    const double halfMinus = m.centre - m.focusMin;
    const double halfPlus = m.focusMax - m.centre;
    const double roomMinus = m.centre;
    const double roomPlus = 1.0 - m.centre;

    switch (params.kind) {
    case MappingKind::None: break;
    case MappingKind::Bifocal:
        // The context beside the focus keeps kMinContextScale of its length.
        m.magnificationMinus =
            fittingMagnification(params.magnification, roomMinus, halfMinus, kMinContextScale * m.focusMin);
        m.magnificationPlus =
            fittingMagnification(params.magnification, roomPlus, halfPlus, kMinContextScale * (1.0 - m.focusMax));
        break;
    case MappingKind::Fisheye: m.distortion = params.distortion; break;
    case MappingKind::VolumeLens: {
        // The whole lens, ring included, must fit inside the volume so that
        // the faces stay fixed: m s (1 + trans) <= room.
        const double ring = 1.0 + params.lensTransition;
        m.magnificationMinus = fittingMagnification(params.magnification, roomMinus, halfMinus * ring, 0.0);
        m.magnificationPlus = fittingMagnification(params.magnification, roomPlus, halfPlus * ring, 0.0);
        m.lensMin = m.centre - m.magnificationMinus * halfMinus * ring;
        m.lensMax = m.centre + m.magnificationPlus * halfPlus * ring;
        break;
    }
    }
    if (params.kind == MappingKind::Bifocal || params.kind == MappingKind::VolumeLens) {
        m.displayedMin = std::max(0.0, m.centre - m.magnificationMinus * halfMinus);
        m.displayedMax = std::min(1.0, m.centre + m.magnificationPlus * halfPlus);
    } else {
        m.displayedMin = std::min(forwardMap(m, m.focusMin), m.centre);
        m.displayedMax = std::max(forwardMap(m, m.focusMax), m.centre);
    }
    return m;
}

template <typename Real>
Real inverseMap(const AxisMapping& m, Real x) {
    // The faces of the volume are fixed points of every mapping (5.3.1); a
    // lens ring reaching an edge must not move them by a rounding error.
    if (!(x > Real(0))) return Real(0);
    if (!(x < Real(1))) return Real(1);
    Real result = x;
    switch (m.kind) {
    case MappingKind::None: break;
    case MappingKind::Bifocal: {
        double d[5], o[5];
        bifocalKnots(m, d, o);
        result = piecewiseLinear(d, o, x);
        break;
    }
    case MappingKind::Fisheye:
        result = fisheyeInverse(static_cast<Real>(m.centre), static_cast<Real>(m.distortion), x);
        break;
    case MappingKind::VolumeLens: result = x - mappingOffset(m, x); break;
    }
    return std::clamp(result, Real(0), Real(1));
}

double forwardMap(const AxisMapping& m, double x) {
    x = std::clamp(x, 0.0, 1.0);
    switch (m.kind) {
    case MappingKind::None: return x;
    case MappingKind::Bifocal: {
        double d[5], o[5];
        bifocalKnots(m, d, o);
        return std::clamp(piecewiseLinear(o, d, x), 0.0, 1.0);
    }
    case MappingKind::Fisheye: return std::clamp(fisheyeForward(m.centre, m.distortion, x), 0.0, 1.0);
    case MappingKind::VolumeLens: {
        const double c = m.centre;
        const bool low = x < c;
        const double inner = low ? m.focusMin : m.focusMax;  // original edges of the region
        const double outer = low ? m.lensMin : m.lensMax;    // and of the lens
        const double mag = low ? m.magnificationMinus : m.magnificationPlus;
        if (low ? x >= inner : x <= inner) {
            return std::clamp(c + (x - c) * mag, 0.0, 1.0);
        }
        if (low ? x <= outer : x >= outer) {
            return x;
        }
        // In the ring the inverse is continuous and strictly increasing;
        // bisection between its displayed edges is exact to double precision
        // and this is never on a per-sample path.
        double lo = std::max(0.0, low ? outer : m.displayedMax);
        double hi = std::min(1.0, low ? m.displayedMin : outer);
        for (int i = 0; i < 64 && hi - lo > 0.0; ++i) {
            const double mid = 0.5 * (lo + hi);
            (inverseMap(m, mid) < x ? lo : hi) = mid;
        }
        return std::abs(inverseMap(m, lo) - x) <= std::abs(inverseMap(m, hi) - x) ? lo : hi;
    }
    }
    return x;
}

template <typename Real>
Real mappingMask(const AxisMapping& m, Real x) {
    return m.kind == MappingKind::VolumeLens ? lensWeight(m, x) : Real(1);
}

template <typename Real>
Real mappingOffset(const AxisMapping& m, Real x) {
    if (!(x > Real(0) && x < Real(1))) {
        return Real(0);  // the faces stay fixed, see inverseMap
    }
    if (m.kind == MappingKind::VolumeLens) {
        return lensWeight(m, x) * lensMagnifiedOffset(m, x);
    }
    return x - inverseMap(m, x);
}

template float inverseMap<float>(const AxisMapping&, float);
template double inverseMap<double>(const AxisMapping&, double);
template float mappingMask<float>(const AxisMapping&, float);
template double mappingMask<double>(const AxisMapping&, double);
template float mappingOffset<float>(const AxisMapping&, float);
template double mappingOffset<double>(const AxisMapping&, double);

}  // namespace volfocus
