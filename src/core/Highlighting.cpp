#include "core/Highlighting.h"

#include "core/Format.h"

#include <glm/common.hpp>

#include <algorithm>
#include <cmath>

namespace volfocus {

Result<void> validateHighlightParams(const HighlightParams& p) {
    const int f = static_cast<int>(p.function);
    if (f < 1 || f > 3) {
        return Error{format("The highlight function {} is not linear (1), quadratic (2) or cubic (3).", f)};
    }
    for (int c = 0; c < 3; ++c) {
        if (!std::isfinite(p.colour[c]) || p.colour[c] < 0.0 || p.colour[c] > 1.0) {
            return Error{format("The highlight colour ({}, {}, {}) must have components between 0 and 1.", p.colour.r,
                                p.colour.g, p.colour.b)};
        }
    }
    return success();
}

template <typename Real>
Real highlight(const HighlightParams& p, Real centre, Real focusMin, Real focusMax, Real x) {
    if (!p.enabled) {
        return Real(0);
    }
    if (p.restrictToFocus) {
        return (x >= focusMin && x <= focusMax && focusMax > focusMin) ? Real(1) : Real(0);
    }
    const Real base = std::max(Real(1) - Real(2) * std::abs(centre - x), Real(0));
    Real r = base;
    for (int i = 1; i < static_cast<int>(p.function); ++i) r *= base;
    return r;
}

glm::dvec3 colourise(glm::dvec3 v, glm::dvec3 h, double amount) {
    return glm::max(v - (glm::dvec3(1.0) - h) * std::clamp(amount, 0.0, 1.0), glm::dvec3(0.0));
}

template float highlight<float>(const HighlightParams&, float, float, float, float);
template double highlight<double>(const HighlightParams&, double, double, double, double);

}  // namespace volfocus
