#pragma once
// How the ray caster turns the samples along a ray into a pixel.

namespace volfocus {

enum class CompositeMode {
    Composite,  // front to back, eq. 2.3
    Mip,        // maximum intensity projection, 2.6.3
};

inline const char* toString(CompositeMode mode) { return mode == CompositeMode::Mip ? "mip" : "composite"; }

}  // namespace volfocus
