#version 300 es
// 2D overlays of the kiosk (bars, buttons, outlines, text) in window pixels,
// (0, 0) at the top-left corner.
precision highp float;

uniform vec2 uViewport;
in vec2 aPosition;
in vec2 aTexCoord;
out vec2 vTexCoord;

void main() {
    vec2 ndc = aPosition / uViewport * 2.0 - 1.0;
    gl_Position = vec4(ndc.x, -ndc.y, 0.0, 1.0);
    vTexCoord = aTexCoord;
}
