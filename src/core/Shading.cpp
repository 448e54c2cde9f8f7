#include "core/Shading.h"

#include "core/Format.h"
#include "core/Half.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

Result<void> validateLighting(const Lighting& l) {
    const double terms[] = {l.ambient, l.diffuse, l.specular};
    for (double t : terms) {
        if (!(t >= 0.0 && t <= 4.0)) {
            return Error{format("The lighting has ambient {}, diffuse {} and specular {}; each must lie in [0, 4].",
                                l.ambient, l.diffuse, l.specular)};
        }
    }
    if (!(l.specularPower >= 1.0 && l.specularPower <= 256.0)) {
        return Error{format("The specular power is {}; it must lie in [1, 256].", l.specularPower)};
    }
    if (!(l.gateStartHuPerMm >= 0.0 && l.gateFullHuPerMm > l.gateStartHuPerMm)) {
        return Error{format("The shading gate runs from {} to {} HU/mm; it needs 0 <= start < full.",
                            l.gateStartHuPerMm, l.gateFullHuPerMm)};
    }
    return success();
}

double shadingWeight(const Lighting& l, double g) {
    const double t = std::clamp((g - l.gateStartHuPerMm) / (l.gateFullHuPerMm - l.gateStartHuPerMm), 0.0, 1.0);
    return t * t * (3.0 - 2.0 * t);
}

glm::dvec3 shade(const Lighting& l, glm::dvec3 rgb, glm::dvec3 gradientLps, glm::dvec3 toViewer,
                 double originalGradientHuPerMm) {
    const double length = glm::length(gradientLps);
    const double w = shadingWeight(l, originalGradientHuPerMm);
    if (!(length > 0.0) || w == 0.0) return rgb;
    const double nv = std::abs(glm::dot(gradientLps / length, toViewer));
    const glm::dvec3 lit = (l.ambient + l.diffuse * nv) * rgb + glm::dvec3(l.specular * std::pow(nv, l.specularPower));
    return glm::mix(rgb, lit, w);
}

glm::dvec3 displayedGradient(const glm::dmat3& lpsToTextureLinear, const glm::dmat3& jacobian,
                             glm::dvec3 originalGradientTexture) {
    return glm::transpose(lpsToTextureLinear) * (glm::transpose(jacobian) * originalGradientTexture);
}

bool gradientTextureFits(glm::ivec3 voxels) {
    const auto count =
        static_cast<std::size_t>(voxels.x) * static_cast<std::size_t>(voxels.y) * static_cast<std::size_t>(voxels.z);
    return count * 3 * sizeof(std::uint16_t) <= kGradientTextureBudgetBytes;
}

std::vector<std::uint16_t> packGradients(const Volume& volume) {
    const glm::ivec3 n = volume.dimensions();
    // Half a difference of two int16 voxels takes 2^17 - 1 values: their
    // halves from a table, not converted per component (half the time).
    constexpr int kLargest = 65535;
    std::vector<std::uint16_t> halfOf(2 * kLargest + 1);
    for (int d = -kLargest; d <= kLargest; ++d) halfOf[d + kLargest] = floatToHalf(0.5f * static_cast<float>(d));
    const std::uint16_t* half = halfOf.data() + kLargest;
    const std::span<const std::int16_t> v = volume.voxels();
    const std::size_t row = static_cast<std::size_t>(n.x);
    const std::size_t slice = row * static_cast<std::size_t>(n.y);
    std::vector<std::uint16_t> out(volume.geometry().voxelCount() * 3);
    std::uint16_t* o = out.data();
    for (int k = 0; k < n.z; ++k) {
        const std::size_t k0 = std::max(k - 1, 0) * slice, k1 = std::min(k + 1, n.z - 1) * slice;
        for (int j = 0; j < n.y; ++j, o += 3 * row) {
            const std::size_t j0 = std::max(j - 1, 0) * row, j1 = std::min(j + 1, n.y - 1) * row;
            const std::size_t here = k * slice + j * row;
            const std::int16_t* x = v.data() + here;
            const std::int16_t* y0 = v.data() + k * slice + j0;
            const std::int16_t* y1 = v.data() + k * slice + j1;
            const std::int16_t* z0 = v.data() + k0 + j * row;
            const std::int16_t* z1 = v.data() + k1 + j * row;
            for (std::size_t i = 0; i < row; ++i) {
                const std::size_t i0 = i > 0 ? i - 1 : 0, i1 = std::min(i + 1, row - 1);
                o[3 * i] = half[x[i1] - x[i0]];
                o[3 * i + 1] = half[y1[i] - y0[i]];
                o[3 * i + 2] = half[z1[i] - z0[i]];
            }
        }
    }
    return out;
}

}  // namespace volfocus
