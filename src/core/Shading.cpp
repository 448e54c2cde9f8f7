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

std::vector<std::uint16_t> packGradients(const Volume& volume) {
    const glm::ivec3 n = volume.dimensions();
    std::vector<std::uint16_t> out(volume.geometry().voxelCount() * 3);
    std::size_t o = 0;
    for (int k = 0; k < n.z; ++k) {
        const int k0 = std::max(k - 1, 0), k1 = std::min(k + 1, n.z - 1);
        for (int j = 0; j < n.y; ++j) {
            const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, n.y - 1);
            for (int i = 0; i < n.x; ++i, o += 3) {
                const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, n.x - 1);
                out[o] = floatToHalf(0.5f * static_cast<float>(volume.at(i1, j, k) - volume.at(i0, j, k)));
                out[o + 1] = floatToHalf(0.5f * static_cast<float>(volume.at(i, j1, k) - volume.at(i, j0, k)));
                out[o + 2] = floatToHalf(0.5f * static_cast<float>(volume.at(i, j, k1) - volume.at(i, j, k0)));
            }
        }
    }
    return out;
}

}  // namespace volfocus
