#pragma once
// The hard cases of DESIGN.md as parameter grids shared by the property
// tests: every combination is built and checked, not a few chosen points.

#include "core/AxisMapping.h"

#include <string>
#include <vector>

namespace volfocus::test {

struct MappingCase {
    std::string name;
    MappingParams params;
    AxisFocus focus;
};

inline std::vector<double> focusCentres() {
    // edges, a fraction of a voxel inside them (0.3 voxel of 512 and of 3),
    // and interior points
    return {0.0, 0.3 / 512, 0.1, 0.25, 0.5, 0.93, 1.0 - 0.3 / 512, 1.0, 0.3 / 3, 1.0 - 0.3 / 3};
}

// zero-size, small, a magnified region touching / passing the edge, whole volume
inline std::vector<double> focusHalfSizes() { return {0.0, 0.004, 0.05, 0.2, 0.35, 0.5, 1.0, 2.0}; }

inline std::vector<double> magnifications() { return {1.0, 1.0001, 2.5, 10.0, 50.0}; }
inline std::vector<double> distortions() { return {0.0, 0.001, 1.5, 20.0}; }
inline std::vector<double> lensTransitions() { return {0.05, 0.25, 1.0}; }

inline std::vector<MappingCase> mappingGrid() {
    std::vector<MappingCase> cases;
    auto add = [&](MappingParams p, const std::string& what) {
        for (double c : focusCentres()) {
            for (double h : focusHalfSizes()) {
                cases.push_back({std::string(toString(p.kind)) + " " + what + " centre " + std::to_string(c) +
                                     " half " + std::to_string(h),
                                 p,
                                 {c, h}});
            }
        }
    };
    add({MappingKind::None, 1.0, 0.0, 0.25}, "");
    for (double m : magnifications()) {
        add({MappingKind::Bifocal, m, 0.0, 0.25}, "mag " + std::to_string(m));
        for (double t : lensTransitions()) {
            add({MappingKind::VolumeLens, m, 0.0, t}, "mag " + std::to_string(m) + " trans " + std::to_string(t));
        }
    }
    for (double d : distortions()) {
        add({MappingKind::Fisheye, 1.0, d, 0.25}, "d " + std::to_string(d));
    }
    return cases;
}

// A bound on the slope of the inverse: how strongly context may be squeezed.
inline double inverseSlopeBound(const MappingParams& p) {
    switch (p.kind) {
    case MappingKind::None: return 1.0;
    case MappingKind::Bifocal: return 1.0 / kMinContextScale;
    case MappingKind::Fisheye: return 1.0 + p.distortion;
    // max |dw/dlambda| of w = (1 - lambda^2)^2 is 8 / (3 sqrt 3) < 1.54
    case MappingKind::VolumeLens: return 1.0 + 1.54 * (1.0 + p.lensTransition) / p.lensTransition;
    }
    return 1.0;
}

}  // namespace volfocus::test
