#pragma once
// A volume of one value and a transfer function of a known opacity per
// unit length: the cases whose compositing has a closed form (the
// ReferenceRenderer's and VolumePick's tests).
#include "core/TransferFunction.h"
#include "core/Volume.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace volfocus::test {

inline Volume uniformVolume(glm::ivec3 n, std::int16_t hu, glm::dvec3 spacing = glm::dvec3(1.0)) {
    auto v = Volume::create(makeAxisAlignedGeometry(n, spacing),
                            std::vector<std::int16_t>(static_cast<std::size_t>(n.x) * static_cast<std::size_t>(n.y) *
                                                          static_cast<std::size_t>(n.z),
                                                      hu));
    EXPECT_TRUE(v.ok());
    return std::move(*v);
}

// Opacity `a` per opacity unit at 300 HU: ramp value (300 - (c - 0.5)) / (w - 1) + 0.5.
inline TransferFunction transferWithOpacity(double a) {
    const double w = 1001.0;
    return {{300.0, 200.0}, {300.5 - (a - 0.5) * (w - 1.0), w}};
}

}  // namespace volfocus::test
