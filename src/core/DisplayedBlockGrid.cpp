#include "core/DisplayedBlockGrid.h"

#include <algorithm>
#include <cmath>

namespace volfocus {

namespace {

// A GPU rounds the filter weight between two texels (commonly to 8 bits):
// the displayed point where the filtered G crosses a value moves by up to
// that fraction of a texel.
constexpr double kWeightMarginTexels = 1.0 / 64.0;

// In the domain's [0, 1] along one axis, texel i at i / (n - 1) holds
// g[i] = original(i / (n - 1)), non-decreasing. The largest displayed x
// whose filtered G stays <= o, and the smallest whose G stays >= o. Between
// two texels G is their linear interpolation, except that a filter of 8-bit
// texels may round it to a neighbouring byte (llvmpipe does): there only
// the texels themselves are bounds (`interpolated` false).
double upTo(const std::vector<double>& g, double o, bool interpolated) {
    const int n = static_cast<int>(g.size());
    const double texel = 1.0 / (n - 1);
    // g[0] = 0 and g[n - 1] = 1: the domain's faces stay put.
    if (o >= g[n - 1]) return 1.0;
    if (o < g[0]) return 0.0;
    const int k = static_cast<int>(std::upper_bound(g.begin(), g.end(), o) - g.begin()) - 1;  // g[k] <= o < g[k + 1]
    if (!interpolated) return k * texel;
    const double f = (o - g[k]) / (g[k + 1] - g[k]);
    return std::max(k * texel, (k + f - kWeightMarginTexels) * texel);
}

double downTo(const std::vector<double>& g, double o, bool interpolated) {
    const int n = static_cast<int>(g.size());
    const double texel = 1.0 / (n - 1);
    if (o <= g[0]) return 0.0;
    if (o > g[n - 1]) return 1.0;
    const int k = static_cast<int>(std::lower_bound(g.begin(), g.end(), o) - g.begin());  // g[k - 1] < o <= g[k]
    if (!interpolated) return k * texel;
    const double f = (o - g[k - 1]) / (g[k] - g[k - 1]);
    return std::min(k * texel, (k - 1 + f + kWeightMarginTexels) * texel);
}

// Stored as floats, rounded toward the inside of the bound.
float floatBelow(double v) {
    const float f = static_cast<float>(v);
    return double(f) > v ? std::nextafter(f, -INFINITY) : f;
}

float floatAbove(double v) {
    const float f = static_cast<float>(v);
    return double(f) < v ? std::nextafter(f, INFINITY) : f;
}

}  // namespace

std::optional<DisplayedBlockGrid> displayedBlockGrid(const FocusContext& effects, const EffectLut& lut,
                                                     glm::ivec3 voxels, glm::ivec3 boundaryVoxels, double slackVoxels) {
    const int n = lut.size;
    if (n < 2 || effects.params.mapping.kind == MappingKind::VolumeLens) return std::nullopt;
    const CropBox& domain = effects.domain;
    const bool interpolated = lut.format != LutFormat::Unorm8;
    DisplayedBlockGrid grid;
    grid.boundaryVoxels = boundaryVoxels;
    for (int a = 0; a < 3; ++a) {
        // 6.8: original = x' - offset x' mask_b mask_c, with masks 1.
        std::vector<double> g(static_cast<std::size_t>(n));
        for (int i = 0; i < n; ++i) {
            const glm::vec4& t = lut.texels[a][static_cast<std::size_t>(i)];
            if (t.y != 1.0f) return std::nullopt;
            g[static_cast<std::size_t>(i)] = double(i) / (n - 1) - double(t.x);
            if (i > 0 && g[static_cast<std::size_t>(i)] < g[static_cast<std::size_t>(i - 1)]) return std::nullopt;
        }
        const double lo = domain.min[a];
        const double size = domain.max[a] - domain.min[a];
        grid.boundaries[a] = (voxels[a] + boundaryVoxels[a] - 1) / boundaryVoxels[a] + 1;
        grid.bounds[a].resize(static_cast<std::size_t>(grid.boundaries[a]));
        const double margin = kFormulaMarginVoxels / voxels[a] / size;
        const AxisMapping& formulas = effects.axes[a];
        for (int k = 0; k < grid.boundaries[a]; ++k) {
            const double above = (k * boundaryVoxels[a] + slackVoxels) / voxels[a];
            const double below = (k * boundaryVoxels[a] - slackVoxels) / voxels[a];
            // Outside the domain the mapping is the identity.
            const bool upInside = above > lo && above < lo + size;
            const bool downInside = below > lo && below < lo + size;
            // G is strictly increasing: G(x') <= o exactly where x' <= forwardMap(o).
            const double oUp = (above - lo) / size;
            const double oDown = (below - lo) / size;
            const double up =
                upInside ? lo + size * std::min(upTo(g, oUp, interpolated), forwardMap(formulas, oUp - margin)) : above;
            const double down =
                downInside ? lo + size * std::max(downTo(g, oDown, interpolated), forwardMap(formulas, oDown + margin))
                           : below;
            grid.bounds[a][static_cast<std::size_t>(k)] = glm::vec2(floatBelow(up), floatAbove(down));
        }
    }
    return grid;
}

}  // namespace volfocus
