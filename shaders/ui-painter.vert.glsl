#version 300 es
// The kiosk's 2D UI (bars, buttons, outlines, text) in window pixels,
// (0, 0) at the top-left corner; a batch of quads, colour per vertex.
precision highp float;

uniform vec2 uViewport;
// Locations fixed here, so the kiosk's vertex layout needs no lookup.
layout(location = 0) in vec2 aPosition;
layout(location = 1) in vec3 aTexCoord;  // z: 1 for a textured quad, 0 for a flat one
layout(location = 2) in vec4 aColour;
out vec3 vTexCoord;
out vec4 vColour;

void main() {
    vec2 ndc = aPosition / uViewport * 2.0 - 1.0;
    gl_Position = vec4(ndc.x, -ndc.y, 0.0, 1.0);
    vTexCoord = aTexCoord;
    vColour = aColour;
}
