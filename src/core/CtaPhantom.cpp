#include "core/CtaPhantom.h"

#include "core/Assert.h"
#include "core/Format.h"

#include <glm/common.hpp>
#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>
#include <vector>

namespace volfocus {

namespace {

// All anatomy below is in patient LPS millimetres (x to the patient's left,
// y to posterior, z to superior) with the circle of Willis at the origin.

// The head: an ellipsoid of skin, and the skull as layers beneath it.
constexpr glm::dvec3 kHeadCentre{0.0, 5.0, 10.0};
constexpr glm::dvec3 kHeadRadii{74.0, 92.0, 88.0};
constexpr double kScalpMm = 5.0;
constexpr double kOuterTableMm = 2.0;
constexpr double kDiploeMm = 3.0;
constexpr double kInnerTableMm = 2.0;

// The floor of the anterior and middle cranial fossae; the posterior fossa
// (y beyond kFloorPosteriorY) reaches down past the volume.
constexpr double kFloorTop = -16.0;
constexpr double kFloorBottom = -24.0;
constexpr double kFloorPosteriorY = 8.0;

constexpr glm::dvec3 kSinusCentre{0.0, -12.0, -32.0};
constexpr glm::dvec3 kSinusRadii{14.0, 10.0, 7.0};

// The left anterior clinoid process, the bone next to the aneurysm.
constexpr glm::dvec3 kClinoidCentre{25.0, -9.0, -14.0};
constexpr glm::dvec3 kClinoidRadii{5.0, 7.0, 3.5};

// The volume's lowest edge; it cuts through the skull base like a CTA of the
// circle of Willis does.
constexpr double kVolumeBottomZ = -40.0;

// A tapered tube from a (radius ra) to b (radius rb) filled with contrast.
struct Vessel {
    glm::dvec3 a;
    glm::dvec3 b;
    double ra;
    double rb;
    double hu;
};

// The left internal carotid artery bifurcates into the ophthalmic artery
// here, just above the clinoid process; the aneurysm sits on that
// bifurcation.
constexpr glm::dvec3 kOphthalmicOrigin{20.0, -2.5, -10.0};
constexpr double kIcaRadius = 2.2;
constexpr double kAneurysmRadius = 2.5;  // a 5 mm dome

glm::dvec3 aneurysmCentre() {
    // Budding anterior, lateral and up from the bifurcation, overlapping the
    // carotid wall so that it has a neck, its dome 1.5 mm above the clinoid.
    const glm::dvec3 direction = glm::normalize(glm::dvec3(0.45, -0.6, 0.45));
    return kOphthalmicOrigin + (kIcaRadius + 1.6) * direction;
}

std::vector<Vessel> arteries() {
    std::vector<Vessel> v;
    for (const double s : {-1.0, 1.0}) {
        const glm::dvec3 terminus{s * 18.5, -5.0, 0.0};
        const glm::dvec3 ophthalmic{s * kOphthalmicOrigin.x, kOphthalmicOrigin.y, kOphthalmicOrigin.z};
        // Internal carotid: cervical, through the carotid canal in the skull
        // base, then clinoid and supraclinoid segments up to the terminus.
        v.push_back({{s * 20.0, 5.0, -60.0}, {s * 21.0, 0.0, -22.0}, 2.4, 2.4, 420.0});
        v.push_back({{s * 21.0, 0.0, -22.0}, ophthalmic, 2.4, kIcaRadius, 420.0});
        v.push_back({ophthalmic, terminus, kIcaRadius, 2.0, 410.0});
        v.push_back({ophthalmic, {s * 16.0, -35.0, -11.0}, 0.8, 0.6, 330.0});
        // Anterior cerebral (A1, then A2 curving over the corpus callosum).
        const glm::dvec3 acom{s * 3.0, -22.0, 3.0};
        v.push_back({terminus, acom, 1.3, 1.2, 370.0});
        v.push_back({acom, {s * 3.0, -38.0, 30.0}, 1.2, 1.1, 360.0});
        v.push_back({{s * 3.0, -38.0, 30.0}, {s * 3.0, -20.0, 60.0}, 1.1, 0.9, 340.0});
        // Middle cerebral: M1 to the sylvian fissure, two M2 branches.
        const glm::dvec3 m1End{s * 42.0, -8.0, 3.0};
        v.push_back({terminus, m1End, 1.6, 1.5, 390.0});
        v.push_back({m1End, {s * 55.0, -12.0, 25.0}, 1.1, 1.0, 350.0});
        v.push_back({{s * 55.0, -12.0, 25.0}, {s * 58.0, 0.0, 45.0}, 1.0, 0.8, 330.0});
        v.push_back({m1End, {s * 58.0, 6.0, 10.0}, 1.0, 0.9, 340.0});
        // Posterior communicating and posterior cerebral.
        const glm::dvec3 p1End{s * 10.0, 12.0, -3.0};
        v.push_back({{s * 18.5, -4.0, -1.5}, p1End, 0.9, 0.9, 330.0});
        v.push_back({{0.0, 13.0, -4.0}, p1End, 1.3, 1.3, 380.0});
        v.push_back({p1End, {s * 28.0, 35.0, 2.0}, 1.2, 1.1, 360.0});
        v.push_back({{s * 28.0, 35.0, 2.0}, {s * 30.0, 60.0, 10.0}, 1.1, 0.9, 340.0});
        // Vertebral arteries joining into the basilar.
        v.push_back({{s * 8.0, 30.0, -60.0}, {0.0, 18.0, -22.0}, 1.5, 1.5, 400.0});
    }
    v.push_back({{-3.0, -22.0, 3.0}, {3.0, -22.0, 3.0}, 1.0, 1.0, 350.0});  // ACom
    v.push_back({{0.0, 18.0, -22.0}, {0.0, 13.0, -4.0}, 1.8, 1.8, 400.0});  // basilar
    return v;
}

// Fraction of a voxel inside a structure whose signed distance (negative
// inside) at the voxel centre is d, for a boundary that crosses the voxel
// over the width w: the first-order partial-volume model.
double coverage(double d, double w) { return std::clamp(0.5 - d / w, 0.0, 1.0); }

// Width of a voxel measured along the unit normal n of a boundary.
double widthAlong(glm::dvec3 n, glm::dvec3 spacing) {
    return std::abs(n.x) * spacing.x + std::abs(n.y) * spacing.y + std::abs(n.z) * spacing.z;
}

struct Distance {
    double d;      // signed, mm, negative inside
    glm::dvec3 n;  // unit outward normal
};

// First-order distance to an ellipsoid surface: f / |grad f| for
// f = |p / r| - 1, exact on the surface, smooth everywhere else.
Distance ellipsoidDistance(glm::dvec3 p, glm::dvec3 centre, glm::dvec3 radii) {
    const glm::dvec3 q = p - centre;
    const double k0 = glm::length(q / radii);
    const glm::dvec3 g = q / (radii * radii);
    const double k1 = glm::length(g);
    if (k1 == 0.0) {
        return {-std::min({radii.x, radii.y, radii.z}), {0.0, 0.0, 1.0}};
    }
    return {k0 * (k0 - 1.0) / k1, g / k1};
}

// Whether p can lie in the partial-volume band of an ellipsoid's surface or
// inside it. Beyond, the first-order distance above is at least (k0 - 1)
// r_min for k0 = |q / r| > 1 (since |q / r^2| <= k0 / r_min), and a voxel's
// width along any normal at most |spacing|_1; the band is taken twice that
// wide, so a voxel refused here has coverage 0 and skipping it changes no bit.
double ellipsoidMargin(glm::dvec3 radii, glm::dvec3 spacing) {
    return (spacing.x + spacing.y + spacing.z) / std::min({radii.x, radii.y, radii.z});
}
bool nearEllipsoid(glm::dvec3 p, glm::dvec3 centre, glm::dvec3 radii, glm::dvec3 spacing) {
    const glm::dvec3 reach = radii * (1.0 + ellipsoidMargin(radii, spacing));
    const glm::dvec3 q = glm::abs(p - centre);
    return q.x < reach.x && q.y < reach.y && q.z < reach.z;
}

// The skull's contents below the inner table: brain, skull base, sinus and
// the clinoid process.
double intracranial(glm::dvec3 p, glm::dvec3 spacing) {
    using H = CtaPhantomHu;
    // The floor as a slab bounded posteriorly; the largest face distance is
    // a box distance inside and a good approximation outside.
    const std::array<double, 3> faces{p.z - kFloorTop, kFloorBottom - p.z, p.y - kFloorPosteriorY};
    const auto face = static_cast<std::size_t>(std::max_element(faces.begin(), faces.end()) - faces.begin());
    const double floorWidth = face == 2 ? spacing.y : spacing.z;
    // Beneath the floor the soft tissue of the face and neck.
    const double below = coverage(p.z - kFloorBottom, spacing.z) * coverage(p.y - kFloorPosteriorY, spacing.y);
    double value = H::brain + (H::softTissue - H::brain) * below;
    value += (H::skullBase - value) * coverage(faces[face], floorWidth);

    if (nearEllipsoid(p, kSinusCentre, kSinusRadii, spacing)) {
        const Distance sinus = ellipsoidDistance(p, kSinusCentre, kSinusRadii);
        value += (H::sinusAir - value) * coverage(sinus.d, widthAlong(sinus.n, spacing));
    }
    if (nearEllipsoid(p, kClinoidCentre, kClinoidRadii, spacing)) {
        const Distance clinoid = ellipsoidDistance(p, kClinoidCentre, kClinoidRadii);
        value += (H::skullBase - value) * coverage(clinoid.d, widthAlong(clinoid.n, spacing));
    }
    return value;
}

// Scalp, outer table, diploe, inner table and the contents, each layer a
// step in the distance below the skin, over what lies outside the head (air,
// or the neck and the head holder on the couch).
double head(glm::dvec3 p, glm::dvec3 spacing, double outside) {
    using H = CtaPhantomHu;
    const Distance skin = ellipsoidDistance(p, kHeadCentre, kHeadRadii);
    const double w = widthAlong(skin.n, spacing);
    double depth = 0.0;
    double value = outside;
    const auto layer = [&](double thickness, double hu) {
        value += (hu - value) * coverage(skin.d + depth, w);
        depth += thickness;
    };
    layer(kScalpMm, H::softTissue);
    layer(kOuterTableMm, H::corticalBone);
    layer(kDiploeMm, H::diploe);
    layer(kInnerTableMm, H::corticalBone);
    const double inside = coverage(skin.d + depth, w);
    if (inside > 0.0) {
        value += (intracranial(p, spacing) - value) * inside;
    }
    return value;
}

// onCouch: what a supine patient's head CT holds besides the head. The
// patient lies on the back, so the couch and the holder are posterior (+y).

// The neck: an upright elliptic cylinder from the volume's inferior edge up
// to the skull base. Below the skull base the cranium's ellipsoid narrows,
// so the neck wraps it in soft tissue (up to 13 mm deep behind it at the
// edge, the nape lying in the holder), and the edge cuts through tissue
// wider than the cranium, as a scan's last slices do.
constexpr double kNeckCentreY = 10.0;
constexpr glm::dvec2 kNeckRadii{64.0, 84.0};
constexpr double kNeckTopZ = -20.0;
constexpr double kNeckFatMm = 6.0;

Distance neckDistance(glm::dvec3 p) {
    // The ellipse of the cross-section (an ellipsoid at z = 0 in its own
    // frame), capped flat at the top.
    const Distance side =
        ellipsoidDistance({p.x, p.y, 0.0}, {0.0, kNeckCentreY, 0.0}, {kNeckRadii.x, kNeckRadii.y, 1.0});
    const double cap = p.z - kNeckTopZ;
    return cap > side.d ? Distance{cap, {0.0, 0.0, 1.0}} : side;
}

// The holder cup: a foam pad between the back of the head (and the nape)
// and a thin plastic shell, open anterior of kHolderRimY (the head is laid
// into it from the front). The pad is thicker than the body mask's margin
// (5 mm, and up to a 2 mm cell), so the shell lies outside the mask.
constexpr double kHolderPadMm = 9.0;
constexpr double kHolderShellMm = 2.5;
constexpr double kHolderRimY = 20.0;

// The couch: curved across the patient (radius kCouchRadiusMm, rising to the
// sides), its top kCouchTopY behind the circle of Willis at the midline,
// 2 mm carbon-fibre skins around a foam core. The holder's shell ends at
// most 108.5 mm behind, so the couch clears it; the volume's posterior edge
// (115 mm) cuts through the core, as a 230 mm field of view does.
constexpr double kCouchTopY = 110.0;
constexpr double kCouchRadiusMm = 350.0;
constexpr double kCouchSkinMm = 2.0;
constexpr double kCouchThicknessMm = 40.0;

// The couch and the holder, what lies outside the patient.
double surroundings(glm::dvec3 p, glm::dvec3 spacing) {
    using H = CtaPhantomHu;
    double value = H::air;
    // Depth below the couch's top, measured along its normal (first order).
    const double slope = p.x / kCouchRadiusMm;
    const double norm = std::sqrt(1.0 + slope * slope);
    const double depth = (p.y - (kCouchTopY - 0.5 * p.x * slope)) / norm;
    const double couchWidth = widthAlong(glm::dvec3(slope, 1.0, 0.0) / norm, spacing);
    const auto couchLayer = [&](double from, double hu) { value += (hu - value) * coverage(from - depth, couchWidth); };
    couchLayer(0.0, H::couchSkin);
    couchLayer(kCouchSkinMm, H::couchCore);
    couchLayer(kCouchThicknessMm - kCouchSkinMm, H::couchSkin);
    couchLayer(kCouchThicknessMm, H::air);

    // The cup follows the body, head or neck, whichever is nearer.
    const double cup = coverage(kHolderRimY - p.y, spacing.y);
    if (cup == 0.0) return value;
    const Distance head = ellipsoidDistance(p, kHeadCentre, kHeadRadii);
    const Distance neck = neckDistance(p);
    const Distance body = head.d < neck.d ? head : neck;
    const double w = widthAlong(body.n, spacing);
    value += (H::holderShell - value) * cup * coverage(body.d - kHolderPadMm - kHolderShellMm, w);
    value += (H::holderFoam - value) * cup * coverage(body.d - kHolderPadMm, w);
    return value;
}

// The neck's fat under the skin and its muscle, over the surroundings.
double neck(glm::dvec3 p, glm::dvec3 spacing, double outside) {
    using H = CtaPhantomHu;
    // Above its cap by more than a voxel's widest extent (the distance is at
    // least the cap's), the neck's coverage is 0.
    if (p.z - kNeckTopZ >= spacing.x + spacing.y + spacing.z) return outside;
    const Distance skin = neckDistance(p);
    const double w = widthAlong(skin.n, spacing);
    double value = outside;
    value += (H::fat - value) * coverage(skin.d, w);
    value += (H::softTissue - value) * coverage(skin.d + kNeckFatMm, w);
    return value;
}

// A voxel's position in LPS.
struct Grid {
    glm::ivec3 n;
    glm::dvec3 spacing;
    glm::dvec3 origin;  // LPS of voxel 0's centre
    glm::dvec3 at(int i, int j, int k) const { return origin + glm::dvec3(i, j, k) * spacing; }
    std::size_t index(int i, int j, int k) const {
        return static_cast<std::size_t>(i) +
               static_cast<std::size_t>(n.x) *
                   (static_cast<std::size_t>(j) + static_cast<std::size_t>(n.y) * static_cast<std::size_t>(k));
    }
};

// The voxels [first, last] of row (j, k) that can be near the skin or inside
// it (nearEllipsoid's band, solved for x); head() gives the others what lies
// outside the head unchanged. Empty (first > last) where the row misses it.
std::pair<int, int> headColumns(const Grid& grid, int j, int k) {
    const glm::dvec3 p = grid.at(0, j, k);
    const double reach = 1.0 + ellipsoidMargin(kHeadRadii, grid.spacing);
    const double y = (p.y - kHeadCentre.y) / kHeadRadii.y;
    const double z = (p.z - kHeadCentre.z) / kHeadRadii.z;
    const double left = reach * reach - y * y - z * z;
    if (left <= 0.0) return {0, -1};
    const double half = kHeadRadii.x * std::sqrt(left);
    const double first = std::floor((kHeadCentre.x - half - grid.origin.x) / grid.spacing.x) - 1.0;
    const double last = std::ceil((kHeadCentre.x + half - grid.origin.x) / grid.spacing.x) + 1.0;
    return {static_cast<int>(std::clamp(first, 0.0, static_cast<double>(grid.n.x))),
            static_cast<int>(std::clamp(last, -1.0, static_cast<double>(grid.n.x - 1)))};
}

// Blends a structure with signed distance `distance(p)` into the voxels of
// the axis-aligned box [lo, hi] (LPS mm), visiting only those voxels.
template <typename DistanceFn>
void rasterize(std::vector<float>& hu, const Grid& grid, glm::dvec3 lo, glm::dvec3 hi, double value,
               DistanceFn distance) {
    glm::ivec3 first;
    glm::ivec3 last;
    for (int a = 0; a < 3; ++a) {
        const double f = std::floor((lo[a] - grid.origin[a]) / grid.spacing[a]) - 1.0;
        const double l = std::ceil((hi[a] - grid.origin[a]) / grid.spacing[a]) + 1.0;
        first[a] = static_cast<int>(std::clamp(f, 0.0, static_cast<double>(grid.n[a])));
        last[a] = static_cast<int>(std::clamp(l, -1.0, static_cast<double>(grid.n[a] - 1)));
    }
    for (int k = first.z; k <= last.z; ++k) {
        for (int j = first.y; j <= last.y; ++j) {
            for (int i = first.x; i <= last.x; ++i) {
                const Distance d = distance(grid.at(i, j, k));
                const double c = coverage(d.d, widthAlong(d.n, grid.spacing));
                if (c > 0.0) {
                    float& v = hu[grid.index(i, j, k)];
                    const auto old = static_cast<double>(v);
                    v = static_cast<float>(old + (value - old) * c);
                }
            }
        }
    }
}

Distance tubeDistance(glm::dvec3 p, const Vessel& vessel) {
    const glm::dvec3 axis = vessel.b - vessel.a;
    const double t = std::clamp(glm::dot(p - vessel.a, axis) / glm::dot(axis, axis), 0.0, 1.0);
    const glm::dvec3 nearest = vessel.a + t * axis;
    const glm::dvec3 off = p - nearest;
    const double r = vessel.ra + (vessel.rb - vessel.ra) * t;
    const double len = glm::length(off);
    const glm::dvec3 n = len > 0.0 ? off / len : glm::normalize(glm::dvec3(axis.y, -axis.x, axis.z));
    return {len - r, n};
}

// Where the dome's circle in the axial plane through its centre leaves the
// arteries (the sign changes of their distance around it, refined by
// bisection): the neck's two corners. Fixed geometry, so exactly two.
std::array<glm::dvec3, 2> axialNeck(glm::dvec3 centre) {
    const std::vector<Vessel> vessels = arteries();
    auto onCircle = [&](double angle) {
        return centre + kAneurysmRadius * glm::dvec3(std::cos(angle), std::sin(angle), 0.0);
    };
    auto insideBy = [&](double angle) {
        double d = std::numeric_limits<double>::infinity();
        for (const Vessel& v : vessels) d = std::min(d, tubeDistance(onCircle(angle), v).d);
        return d;
    };
    constexpr int kSteps = 720;
    std::array<glm::dvec3, 2> corners{};
    int found = 0;
    for (int s = 0; s < kSteps; ++s) {
        double lo = 2.0 * std::numbers::pi * s / kSteps, hi = 2.0 * std::numbers::pi * (s + 1) / kSteps;
        const bool loInside = insideBy(lo) < 0.0;
        if (loInside == (insideBy(hi) < 0.0)) continue;
        for (int i = 0; i < 60; ++i) {
            const double mid = 0.5 * (lo + hi);
            ((insideBy(mid) < 0.0) == loInside ? lo : hi) = mid;
        }
        if (found < 2) corners[static_cast<std::size_t>(found)] = onCircle(0.5 * (lo + hi));
        ++found;
    }
    VOLFOCUS_ASSERT(found == 2, "the dome's axial outline meets its parent artery at two corners");
    return corners;
}

// splitmix64: a counter-based generator, so every voxel's noise depends only
// on its index and the seed, in any order of evaluation.
std::uint64_t mix(std::uint64_t x) {
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

// Zero mean, unit variance, nearly Gaussian: the sum of four uniforms.
double unitNoise(std::uint64_t seed, std::size_t index) {
    const std::uint64_t h = mix(seed * 0xD1B54A32D192ED03ull ^ static_cast<std::uint64_t>(index));
    double sum = 0.0;
    for (int part = 0; part < 4; ++part) {
        sum += static_cast<double>((h >> (16 * part)) & 0xFFFFu) / 65536.0;
    }
    return (sum - 2.0) * std::sqrt(3.0);  // the sum has variance 4/12
}

}  // namespace

CtaPhantomParams ctaPhantomParams(CtaPhantomSize size) {
    CtaPhantomParams p;
    switch (size) {
    case CtaPhantomSize::Tiny: p.dimensions = {64, 64, 48}; break;
    case CtaPhantomSize::Small: p.dimensions = {128, 128, 96}; break;
    case CtaPhantomSize::Full: p.dimensions = {512, 512, 183}; break;
    case CtaPhantomSize::Noisy:
        p.dimensions = {512, 512, 183};
        p.onCouch = true;
        // A thin-slice CTA (0.45 x 0.45 x 0.7 mm, a standard kernel at a
        // CTA's dose) has 25 to 40 HU of noise in the brain. This noise is
        // white where a scanner's is correlated by its kernel; at equal
        // deviation white noise widens a block's value range at least as
        // much, so it errs on the hard side for empty-space skipping.
        p.noiseHu = 35.0;
        break;
    }
    return p;
}

Result<CtaPhantomSize> parseCtaPhantomSize(std::string_view name) {
    if (name == "tiny") return CtaPhantomSize::Tiny;
    if (name == "small") return CtaPhantomSize::Small;
    if (name == "full") return CtaPhantomSize::Full;
    if (name == "noisy") return CtaPhantomSize::Noisy;
    return Error{format("'{}' is not a phantom; use tiny, small, full or noisy.", name)};
}

Result<CtaPhantom> makeCtaPhantom(const CtaPhantomParams& params) {
    static constexpr const char* kAxis[] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
        if (params.dimensions[a] < 1 || params.dimensions[a] > kMaxVolumeDimension) {
            return Error{format("The phantom cannot have {} voxels along {}; it needs 1 to {}.", params.dimensions[a],
                                kAxis[a], kMaxVolumeDimension)};
        }
        if (!std::isfinite(params.extentMm[a]) || params.extentMm[a] <= 0.0) {
            return Error{
                format("The phantom's extent along {} is {} mm; it must be positive.", kAxis[a], params.extentMm[a])};
        }
    }
    if (!std::isfinite(params.noiseHu) || params.noiseHu < 0.0 || params.noiseHu > 500.0) {
        return Error{format("The phantom noise is {} HU; it must be 0 to 500 HU.", params.noiseHu)};
    }

    Grid grid;
    grid.n = params.dimensions;
    grid.spacing = params.extentMm / glm::dvec3(params.dimensions);
    const glm::dvec3 lowEdge{-0.5 * params.extentMm.x, -0.5 * params.extentMm.y, kVolumeBottomZ};
    grid.origin = lowEdge + 0.5 * grid.spacing;

    const glm::dvec3 centre = aneurysmCentre();
    for (int a = 0; a < 3; ++a) {
        const double lo = centre[a] - kAneurysmRadius;
        const double hi = centre[a] + kAneurysmRadius;
        if (lo < lowEdge[a] || hi > lowEdge[a] + params.extentMm[a]) {
            return Error{format("A phantom extent of {} x {} x {} mm does not contain the aneurysm at "
                                "{} mm along {}.",
                                params.extentMm.x, params.extentMm.y, params.extentMm.z, centre[a], kAxis[a])};
        }
    }

    const std::size_t count =
        static_cast<std::size_t>(grid.n.x) * static_cast<std::size_t>(grid.n.y) * static_cast<std::size_t>(grid.n.z);
    std::vector<float> hu(count);
    for (int k = 0; k < grid.n.z; ++k) {
        for (int j = 0; j < grid.n.y; ++j) {
            const auto [first, last] = headColumns(grid, j, k);
            for (int i = 0; i < grid.n.x; ++i) {
                const glm::dvec3 p = grid.at(i, j, k);
                const double outside =
                    params.onCouch ? neck(p, grid.spacing, surroundings(p, grid.spacing)) : CtaPhantomHu::air;
                const bool inHead = i >= first && i <= last;
                hu[grid.index(i, j, k)] = static_cast<float>(inHead ? head(p, grid.spacing, outside) : outside);
            }
        }
    }
    for (const Vessel& vessel : arteries()) {
        const double r = std::max(vessel.ra, vessel.rb);
        const glm::dvec3 lo = glm::min(vessel.a, vessel.b) - r;
        const glm::dvec3 hi = glm::max(vessel.a, vessel.b) + r;
        rasterize(hu, grid, lo, hi, vessel.hu, [&](glm::dvec3 p) { return tubeDistance(p, vessel); });
    }
    rasterize(hu, grid, centre - kAneurysmRadius, centre + kAneurysmRadius, CtaPhantomHu::aneurysm,
              [&](glm::dvec3 p) { return ellipsoidDistance(p, centre, glm::dvec3(kAneurysmRadius)); });

    std::vector<int16_t> voxels(count);
    for (std::size_t v = 0; v < count; ++v) {
        auto value = static_cast<double>(hu[v]);
        if (params.noiseHu > 0.0) value += params.noiseHu * unitNoise(params.seed, v);
        value = std::clamp(std::round(value), -1024.0, 3071.0);  // the 12-bit CT range
        voxels[v] = static_cast<int16_t>(value);
    }

    const VolumeGeometry geometry = makeAxisAlignedGeometry(grid.n, grid.spacing, grid.origin);
    VOLFOCUS_TRY(auto volume, Volume::create(geometry, std::move(voxels)));

    CtaPhantom phantom{std::move(volume), {}, centre, kAneurysmRadius, axialNeck(centre), {}};
    phantom.aneurysmCentreVoxel = (centre - grid.origin) / grid.spacing;
    phantom.defaultFocus = focusAroundVoxel(geometry, phantom.aneurysmCentreVoxel, 12.0);
    return phantom;
}

}  // namespace volfocus
