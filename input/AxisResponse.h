#pragma once
// How a deflection becomes a rate. A joystick in a sterile bag and a 3D mouse
// never rest exactly at zero, so a dead zone removes the rest jitter, and the
// rest of the travel is rescaled to start at 0 (no jump at the dead zone's
// edge). Rate control: the deflection sets a speed, not a position, and the
// curve gives fine control near the centre and full speed at the stop.

#include <glm/vec2.hpp>

namespace volfocus::input {

struct AxisResponse {
    double deadZone = 0.15;  // fraction of full deflection ignored around rest
    double exponent = 2.0;   // 1 linear; 2 gives quarter speed at half deflection
};

// One axis: 0 inside the dead zone, then sign(v) * ((|v| - dz) / (1 - dz))^exponent,
// clamped to [-1, 1]. Non-finite input reads as rest.
double shapeAxis(double value, const AxisResponse& response);

// Two axes of one stick with a radial dead zone, so that a diagonal push is
// not cut into a cross; the direction is kept and the length shaped as above.
glm::dvec2 shapeStick(glm::dvec2 value, const AxisResponse& response);

// A signed 16-bit SDL axis value to [-1, 1] (-32768 and 32767 both reach the stop).
double normalizeSdlAxis(int value);

}  // namespace volfocus::input
